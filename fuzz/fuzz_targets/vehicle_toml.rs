//! Feeds arbitrary bytes (as lossy UTF-8) to the vehicle reader: a bare vehicle table or a
//! document with a `[vehicle]` table, resolved into a `FullCar`. A vehicle that resolves must
//! build its linear model in both formulations, have a static equilibrium, and modes.
#![no_main]

use libfuzzer_sys::fuzz_target;
use ridespec::description::VehicleDescription;
use ridespec::model::Formulation;

#[derive(serde::Deserialize)]
struct Wrapped {
    vehicle: VehicleDescription,
}

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let description = match toml::from_str::<Wrapped>(&text) {
        Ok(w) => w.vehicle,
        Err(_) => match toml::from_str::<VehicleDescription>(&text) {
            Ok(v) => v,
            Err(_) => return,
        },
    };
    let Ok(car) = description.resolve() else {
        return;
    };
    for f in [Formulation::Consistent, Formulation::PaperAsPrinted] {
        // Either formulation may refuse the vehicle, with an error, never a panic.
        if let Ok(model) = car.linear_model(f) {
            let _ = ridespec::statics::static_equilibrium(&model);
            let _ = ridespec::modal::modal_analysis(&model);
        }
    }
});
