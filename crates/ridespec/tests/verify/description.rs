//! Descriptions: a TOML text and a dict-like JSON value of the same study load into the same
//! description and resolve into the study built here by hand; resolution errors name the dotted
//! key of the value at fault.

use ridespec::description::{MeasuredProfile, StudyDescription, VehicleDescription};
use ridespec::frf::{GridSpec, Spacing};
use ridespec::model::FullCar;
use ridespec::road::{Coherence, Profile, RoadSpectrum, TrackPsd};
use ridespec::study::{Aggregation, Case, Study};
use serde_json::json;

const STUDY_TOML: &str = r#"
name = "two cases"
formulation = "paper-as-printed"
outputs = ["seat_acc_m_s2"]

[vehicle]
preset = "paper-ev"
body_mass_kg = 1500.0

[vehicle.battery]
mass_kg = 300.0

[[cases]]
name = "concentric"
e_m = 0.0
f_m = 0.0

[[cases]]
name = "front right"
e_m = 0.3
f_m = -0.2

[speeds]
from_mps = 5.0
to_mps = 25.0
step_mps = 5.0
report_mps = [10.0, 20.0]

[road]
gd_n0_m3 = 16e-6
waviness = 2.5
band_cpm = [0.02, 2.0]

[grid]
f_min_hz = 0.1
f_max_hz = 50.0
points = 64
spacing = "linear"

[index]
aggregation = "max"
"#;

/// The same study as a Python dict would arrive: nested maps, lists and numbers.
fn study_dict() -> serde_json::Value {
    json!({
        "name": "two cases",
        "formulation": "paper-as-printed",
        "outputs": ["seat_acc_m_s2"],
        "vehicle": {
            "preset": "paper-ev",
            "body_mass_kg": 1500.0,
            "battery": {"mass_kg": 300.0}
        },
        "cases": [
            {"name": "concentric", "e_m": 0.0, "f_m": 0.0},
            {"name": "front right", "e_m": 0.3, "f_m": -0.2}
        ],
        "speeds": {"from_mps": 5.0, "to_mps": 25.0, "step_mps": 5.0, "report_mps": [10.0, 20.0]},
        "road": {"gd_n0_m3": 16e-6, "waviness": 2.5, "band_cpm": [0.02, 2.0]},
        "grid": {"f_min_hz": 0.1, "f_max_hz": 50.0, "points": 64, "spacing": "linear"},
        "index": {"aggregation": "max"}
    })
}

/// The study both describe, built from the library's own values.
fn expected_study() -> Study {
    let mut vehicle = FullCar::paper_ev();
    vehicle.body_mass_kg = 1500.0;
    vehicle.battery.mass_kg = 300.0;
    vehicle.battery.e_m = 0.0;
    vehicle.battery.f_m = 0.0;
    let psd = TrackPsd::PowerLaw {
        gd_n0_m3: 16e-6,
        n0_cpm: 0.1,
        waviness: 2.5,
    };
    let road = RoadSpectrum::new(
        psd,
        Coherence::Isotropic {
            track_spacing_m: vehicle.track_width_m(),
            waviness: 2.5,
        },
        (0.02, 2.0),
    )
    .unwrap();
    let mut study = Study::paper();
    study.name = "two cases".into();
    study.vehicle = vehicle;
    study.cases = vec![
        Case {
            name: "concentric".into(),
            e_m: 0.0,
            f_m: 0.0,
        },
        Case {
            name: "front right".into(),
            e_m: 0.3,
            f_m: -0.2,
        },
    ];
    study.speeds_mps = vec![5.0, 10.0, 15.0, 20.0, 25.0];
    study.report_speeds_mps = vec![10.0, 20.0];
    study.road = road;
    study.grid = GridSpec {
        f_min_hz: 0.1,
        f_max_hz: 50.0,
        points: 64,
        spacing: Spacing::Linear,
    };
    study.formulation = ridespec::model::Formulation::PaperAsPrinted;
    study.aggregation = Aggregation::Max;
    study.outputs = Some(vec!["seat_acc_m_s2".into()]);
    study
}

#[test]
fn toml_and_dict_load_the_same_study() {
    let from_toml: StudyDescription = toml::from_str(STUDY_TOML).unwrap();
    let from_dict: StudyDescription = serde_json::from_value(study_dict()).unwrap();
    assert_eq!(from_toml, from_dict);
    assert_eq!(from_toml.profile_source().unwrap(), None);
    let (study, estimate) = from_dict.resolve("unnamed", None).unwrap();
    assert!(estimate.is_none());
    assert_eq!(study, expected_study());
    assert_eq!(from_toml.resolve("unnamed", None).unwrap().0, study);

    // What serialises loads back unchanged, and leaves out what was not given.
    let value = serde_json::to_value(&from_toml).unwrap();
    assert!(value["road"].get("iso8608_class").is_none());
    let back: StudyDescription = serde_json::from_value(value).unwrap();
    assert_eq!(back, from_toml);
}

#[test]
fn an_empty_description_is_the_paper_study() {
    let empty: StudyDescription = serde_json::from_value(json!({})).unwrap();
    let (study, _) = empty.resolve("paper", None).unwrap();
    assert_eq!(study, Study::paper());
}

#[test]
fn unknown_keys_are_refused() {
    for bad in [
        json!({"bogus": 1}),
        json!({"road": {"iso_class": "A"}}),
        json!({"vehicle": {"battery": {"mass": 300.0}}}),
        json!({"speeds": {"list": [10.0]}}),
    ] {
        assert!(
            serde_json::from_value::<StudyDescription>(bad.clone()).is_err(),
            "{bad} loaded"
        );
    }
}

/// The key of the first error resolving `desc` reports, and its reason.
fn error_of(desc: &StudyDescription) -> (String, String) {
    match desc.profile_source().and_then(|_| desc.resolve("s", None)) {
        Err(ridespec::Error::InvalidParameter { key, reason }) => (key, reason),
        other => panic!("expected an invalid parameter, got {other:?}"),
    }
}

#[test]
fn resolution_errors_name_the_dotted_key() {
    let cases = [
        (json!({"road": {"segment_m": 10.0}}), "road.segment_m"),
        (
            json!({"road": {"profile": "p.erd", "gd_n0_m3": 1e-6}}),
            "road.profile",
        ),
        (
            json!({"road": {"profile": "p.erd", "channels": "up-down"}}),
            "road.channels",
        ),
        (
            json!({"road": {"iso8608_class": "A", "gd_n0_m3": 1e-6}}),
            "road",
        ),
        (
            json!({"road": {"phi_omega0_m3": 1e-6, "omega0_rad_per_m": -1.0}}),
            "road.omega0_rad_per_m",
        ),
        (
            json!({"road": {"track_spacing_m": -1.0}}),
            "road.track_spacing_m",
        ),
        (json!({"road": {"coherence": "sideways"}}), "road.coherence"),
        (json!({"road": {"coherence": 1.5}}), "road.coherence"),
        (json!({"road": {"band_cpm": [2.0, 1.0]}}), "road.band_cpm"),
        (
            json!({"vehicle": {"preset": "paper-ev", "spring_n_per_m": [1.0, 1.0, -1.0, 1.0]}}),
            "vehicle.spring_n_per_m[2]",
        ),
        (
            json!({"vehicle": {"preset": "paper-ev", "spring_n_per_m": [0.0, 0.0, 0.0, 0.0]}}),
            "vehicle.spring_n_per_m",
        ),
        (
            json!({"vehicle": {"preset": "paper-sedan"}}),
            "vehicle.preset",
        ),
        (
            json!({"vehicle": {"body_mass_kg": 1000.0}}),
            "vehicle.roll_inertia_kg_m2",
        ),
        (
            json!({"speeds": {"from_mps": 0.0, "to_mps": 3.0}}),
            "speeds.from_mps",
        ),
        (
            json!({"speeds": {"list_mps": [1.0], "to_mps": 3.0}}),
            "speeds",
        ),
        (
            json!({"speeds": {"list_mps": [10.0], "report_mps": [20.0]}}),
            "speeds.report_mps[0]",
        ),
        (json!({"outputs": ["heave_m", "nope"]}), "outputs[1]"),
        // The vehicle is resolved before the road: its error comes first.
        (
            json!({"vehicle": {"preset": "x"}, "road": {"profile": "p.erd", "gd_n0_m3": 1.0}}),
            "vehicle.preset",
        ),
    ];
    for (value, key) in cases {
        let desc: StudyDescription = serde_json::from_value(value.clone()).unwrap();
        assert_eq!(error_of(&desc).0, key, "{value}");
    }

    // A value only TOML can write: a NaN battery offset in the third case.
    let nan_case = "[[cases]]\ne_m = 0.0\nf_m = 0.0\n[[cases]]\ne_m = 0.0\nf_m = 0.0\n\
                    [[cases]]\ne_m = nan\nf_m = 0.0\n";
    let desc: StudyDescription = toml::from_str(nan_case).unwrap();
    assert_eq!(error_of(&desc).0, "cases[2].e_m");

    // A bare vehicle's keys are the vehicle table's own.
    let bare: VehicleDescription = serde_json::from_value(
        json!({"preset": "paper-ev", "wheel_mass_kg": [45.0, 45.0, 0.0, 45.0]}),
    )
    .unwrap();
    assert_eq!(bare.resolve().unwrap_err().key(), Some("wheel_mass_kg[2]"));
}

/// A single-track profile: 4000 samples 0.1 m apart of a few sines.
fn single_track() -> Profile {
    let z = (0..4000)
        .map(|i| {
            let x = i as f64 * 0.1;
            1e-3 * (0.05 * x).sin() + 3e-4 * (0.9 * x).sin() + 1e-4 * (3.1 * x).cos()
        })
        .collect();
    Profile::single_track(0.1, z).unwrap()
}

#[test]
fn a_measured_road_takes_the_profile_from_the_caller() {
    let desc: StudyDescription = serde_json::from_value(json!({
        "road": {"profile": "track.csv", "coherence": "identical", "estimator": "welch", "segment_m": 50.0}
    }))
    .unwrap();
    let source = desc.profile_source().unwrap().unwrap();
    assert_eq!(source.file, "track.csv");
    assert_eq!(source.channels, ridespec::road::io::ChannelOrder::LeftRight);

    let profile = single_track();
    let measured = MeasuredProfile {
        profile: &profile,
        name: "roads/track.csv",
    };
    let (study, estimate) = desc.resolve("s", Some(&measured)).unwrap();
    let estimate = estimate.unwrap();
    // The oracle: the library's own profile spectrum with the same options, coherence
    // replaced by the stated one.
    let opts = ridespec::road::ProfileSpectrumOptions {
        estimator: ridespec::road::ProfileEstimator::Welch,
        segment_m: Some(50.0),
        ..Default::default()
    };
    let (mut road, direct) = RoadSpectrum::from_profile(&profile, &opts).unwrap();
    road.coherence = Coherence::Identical;
    assert_eq!(study.road, road);
    assert_eq!(estimate.segments, direct.segments);
    assert_eq!(estimate.segment_m(), 50.0);

    // Without a stated coherence the error names the profile as the caller does.
    let no_coherence: StudyDescription =
        serde_json::from_value(json!({"road": {"profile": "track.csv"}})).unwrap();
    match no_coherence.resolve("s", Some(&measured)) {
        Err(ridespec::Error::InvalidParameter { key, reason }) => {
            assert_eq!(key, "road.profile");
            assert!(
                reason.starts_with("roads/track.csv has a single track"),
                "{reason}"
            );
        }
        other => panic!("{other:?}"),
    }
    // A profile the road names but the caller did not load, and the other way round.
    assert_eq!(
        desc.resolve("s", None).unwrap_err().key(),
        Some("road.profile")
    );
    let formula: StudyDescription = serde_json::from_value(json!({})).unwrap();
    assert_eq!(
        formula.resolve("s", Some(&measured)).unwrap_err().key(),
        Some("road.profile")
    );
}
