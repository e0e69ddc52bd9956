//! The 4-DoF half car in the pitch plane: body heave and pitch over a front and a rear wheel,
//! both wheels in one track, with an optional battery point mass on the centre line.
//!
//! Coordinates `q = [z, θ, z_f, z_r]` from the unloaded springs (z up, θ nose down positive, as
//! the full car's). The front axle is `a` ahead of the body CG, the rear axle `b` behind it, so
//! the body point at x moves by `z − x·θ`. Two road inputs `u_f` (at x = a) and `u_r` (at
//! x = −b) run in the same track: the spectral engine gives the rear input the front one's road
//! `L/v` later (the wheelbase delay), and the time-domain sampler reads it `L` behind.
//!
//! The half car is one side of a full car that is symmetric left to right: with the full car's
//! mass, pitch inertia and battery halved and one side's springs, dampers, tyres and wheels, its
//! heave and pitch under identical left and right tracks are exactly the full car's.

use super::{Dof, DofKind, LinearModel, OutputRow, QuantityKind, RoadInput, Unit};
use crate::conventions::{Track, GRAVITY};
use crate::error::{self, Error, Result};
use crate::linalg::Matrix;

/// Half-car parameters; per-axle arrays are `[front, rear]`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HalfCar {
    /// Body mass without the battery, kg.
    pub body_mass_kg: f64,
    /// Body pitch inertia about the body CG, kg·m².
    pub pitch_inertia_kg_m2: f64,
    /// CG to front axle, m.
    pub a_m: f64,
    /// CG to rear axle, m.
    pub b_m: f64,
    /// Suspension spring per axle, N/m.
    pub spring_n_per_m: [f64; 2],
    /// Suspension damper per axle, N·s/m.
    pub damper_n_s_per_m: [f64; 2],
    /// Tyre stiffness per axle, N/m.
    pub tyre_stiffness_n_per_m: [f64; 2],
    /// Tyre damping per axle, N·s/m.
    #[serde(default)]
    pub tyre_damping_n_s_per_m: [f64; 2],
    /// Unsprung (wheel) mass per axle, kg.
    pub wheel_mass_kg: [f64; 2],
    /// Battery mass, kg (a point mass rigidly on the body's centre line).
    #[serde(default)]
    pub battery_mass_kg: f64,
    /// Battery position ahead of the body CG, m.
    #[serde(default)]
    pub battery_e_m: f64,
}

/// The half car's coordinate names, in order.
pub const DOF_NAMES: [&str; 4] = ["heave", "pitch", "wheel_f", "wheel_r"];

/// The axle tags used in names: `f`, `r`.
pub const AXLES: [&str; 2] = ["f", "r"];

impl HalfCar {
    /// The preset `half-car`: one side of the paper's car [`FullCar::paper_ev`](super::FullCar):
    /// half its body mass (750 kg) and half its pitch inertia (903 kg·m²), half its battery
    /// (150 kg at the CG), the same axle positions (a = 1.4 m, b = 1.7 m), and one side's front
    /// and rear springs (25 000, 24 000 N/m), dampers (1800, 1600 N·s/m), tyres (180 000 N/m)
    /// and wheels (45 kg).
    pub fn paper_ev() -> Self {
        let full = super::FullCar::paper_ev();
        HalfCar {
            body_mass_kg: full.body_mass_kg / 2.0,
            pitch_inertia_kg_m2: full.pitch_inertia_kg_m2 / 2.0,
            a_m: full.a_m,
            b_m: full.b_m,
            spring_n_per_m: [full.spring_n_per_m[1], full.spring_n_per_m[3]],
            damper_n_s_per_m: [full.damper_n_s_per_m[1], full.damper_n_s_per_m[3]],
            tyre_stiffness_n_per_m: [
                full.tyre_stiffness_n_per_m[1],
                full.tyre_stiffness_n_per_m[3],
            ],
            tyre_damping_n_s_per_m: [
                full.tyre_damping_n_s_per_m[1],
                full.tyre_damping_n_s_per_m[3],
            ],
            wheel_mass_kg: [full.wheel_mass_kg[1], full.wheel_mass_kg[3]],
            battery_mass_kg: full.battery.mass_kg / 2.0,
            battery_e_m: full.battery.e_m,
        }
    }

    /// Wheelbase a + b, m.
    pub fn wheelbase_m(&self) -> f64 {
        self.a_m + self.b_m
    }

    /// Checks every parameter.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the key as written in a vehicle file when a mass, the
    /// pitch inertia, a or b, or a tyre stiffness is not finite and positive; a spring, damper,
    /// tyre damping or the battery mass is negative or not finite; or the battery position is
    /// not finite.
    pub fn validate(&self) -> Result<()> {
        error::positive("body_mass_kg", self.body_mass_kg)?;
        error::positive("pitch_inertia_kg_m2", self.pitch_inertia_kg_m2)?;
        error::positive("a_m", self.a_m)?;
        error::positive("b_m", self.b_m)?;
        let per_axle: [(&str, &[f64; 2], bool); 5] = [
            ("spring_n_per_m", &self.spring_n_per_m, false),
            ("damper_n_s_per_m", &self.damper_n_s_per_m, false),
            ("tyre_stiffness_n_per_m", &self.tyre_stiffness_n_per_m, true),
            (
                "tyre_damping_n_s_per_m",
                &self.tyre_damping_n_s_per_m,
                false,
            ),
            ("wheel_mass_kg", &self.wheel_mass_kg, true),
        ];
        for (key, values, strictly) in per_axle {
            for (i, &v) in values.iter().enumerate() {
                let k = format!("{key}[{i}]");
                if strictly {
                    error::positive(&k, v)?;
                } else {
                    error::non_negative(&k, v)?;
                }
            }
        }
        error::non_negative("battery_mass_kg", self.battery_mass_kg)?;
        error::finite("battery_e_m", self.battery_e_m)?;
        Ok(())
    }

    /// Axle positions `[a, −b]` relative to the body CG, m.
    fn axle_x(&self) -> [f64; 2] {
        [self.a_m, -self.b_m]
    }

    /// Builds `M, C, K, F, W`: the battery at e couples heave and pitch in M (its vertical
    /// displacement is `z − e·θ`) and its weight pitches the nose down for e > 0.
    ///
    /// # Errors
    ///
    /// As [`HalfCar::validate`], and as [`LinearModel::check`] for the matrices built.
    pub fn linear_model(&self) -> Result<LinearModel> {
        self.validate()?;
        let (mb, e) = (self.battery_mass_kg, self.battery_e_m);
        let mut mass = Matrix::zeros(4, 4);
        mass[(0, 0)] = self.body_mass_kg + mb;
        mass[(1, 1)] = self.pitch_inertia_kg_m2 + mb * e * e;
        mass[(0, 1)] = -mb * e;
        mass[(1, 0)] = -mb * e;
        mass[(2, 2)] = self.wheel_mass_kg[0];
        mass[(3, 3)] = self.wheel_mass_kg[1];
        let assemble = |s: &[f64; 2], t: &[f64; 2]| {
            let mut k = Matrix::zeros(4, 4);
            for (i, x) in self.axle_x().into_iter().enumerate() {
                let row = [1.0, -x];
                for r in 0..2 {
                    for c in 0..2 {
                        k[(r, c)] += s[i] * row[r] * row[c];
                    }
                    k[(r, 2 + i)] = -s[i] * row[r];
                    k[(2 + i, r)] = -s[i] * row[r];
                }
                k[(2 + i, 2 + i)] = s[i] + t[i];
            }
            k
        };
        let stiffness = assemble(&self.spring_n_per_m, &self.tyre_stiffness_n_per_m);
        let damping = assemble(&self.damper_n_s_per_m, &self.tyre_damping_n_s_per_m);
        let mut input_stiffness = Matrix::zeros(4, 2);
        let mut input_damping = Matrix::zeros(4, 2);
        for i in 0..2 {
            input_stiffness[(2 + i, i)] = self.tyre_stiffness_n_per_m[i];
            input_damping[(2 + i, i)] = self.tyre_damping_n_s_per_m[i];
        }
        let gravity_load = vec![
            -(self.body_mass_kg + mb) * GRAVITY,
            mb * GRAVITY * e,
            -self.wheel_mass_kg[0] * GRAVITY,
            -self.wheel_mass_kg[1] * GRAVITY,
        ];
        let dofs = DOF_NAMES
            .iter()
            .enumerate()
            .map(|(i, n)| Dof {
                name: (*n).into(),
                kind: if i == 1 {
                    DofKind::Rotation
                } else {
                    DofKind::Translation
                },
            })
            .collect();
        let inputs = AXLES
            .iter()
            .zip(self.axle_x())
            .map(|(tag, x)| RoadInput {
                name: format!("u_{tag}"),
                track: Track::Right,
                x_m: x,
            })
            .collect();
        let model = LinearModel {
            dofs,
            inputs,
            mass,
            damping,
            stiffness,
            input_stiffness,
            input_damping,
            gravity_load,
        };
        model.check()?;
        Ok(model)
    }

    /// The standard quantities of the half car, in a stable order: `heave_m`, `pitch_rad`, their
    /// accelerations `heave_acc_m_s2`, `pitch_acc_rad_s2`, the battery's vertical acceleration
    /// `battery_acc_m_s2` (when it has a battery), and per axle (`f`, `r`) the suspension travel
    /// `suspension_travel_f_m` (body side up relative to the wheel positive), the dynamic tyre
    /// force `tyre_force_f_n` (compression positive) and the wheel hop `wheel_f_m`.
    pub fn outputs(&self) -> Vec<OutputRow> {
        let n = 4;
        let row = |name: String, unit: Unit, order: usize, coef: &[(usize, f64)]| {
            let mut r = OutputRow::displacement(name, unit, vec![0.0; n], 2);
            let target = match order {
                0 => &mut r.dq,
                1 => &mut r.dv,
                _ => &mut r.da,
            };
            for &(i, c) in coef {
                target[i] = c;
            }
            r
        };
        let mut rows = vec![
            row("heave_m".into(), Unit::Metre, 0, &[(0, 1.0)]),
            row("pitch_rad".into(), Unit::Radian, 0, &[(1, 1.0)]),
            row(
                "heave_acc_m_s2".into(),
                Unit::MetrePerSecond2,
                2,
                &[(0, 1.0)],
            ),
            row(
                "pitch_acc_rad_s2".into(),
                Unit::RadianPerSecond2,
                2,
                &[(1, 1.0)],
            ),
        ];
        if self.battery_mass_kg > 0.0 {
            let mut b = row(
                "battery_acc_m_s2".into(),
                Unit::MetrePerSecond2,
                2,
                &[(0, 1.0), (1, -self.battery_e_m)],
            );
            b.kind = QuantityKind::BodyPoint {
                point: "battery".into(),
                order: 2,
            };
            rows.push(b);
        }
        for (i, (tag, x)) in AXLES.iter().zip(self.axle_x()).enumerate() {
            rows.push(row(
                format!("suspension_travel_{tag}_m"),
                Unit::Metre,
                0,
                &[(0, 1.0), (1, -x), (2 + i, -1.0)],
            ));
            let (kt, ct) = (
                self.tyre_stiffness_n_per_m[i],
                self.tyre_damping_n_s_per_m[i],
            );
            let mut f = row(format!("tyre_force_{tag}_n"), Unit::Newton, 0, &[]);
            f.dq[2 + i] = -kt;
            f.dv[2 + i] = -ct;
            f.du[i] = kt;
            f.du_dot[i] = ct;
            rows.push(f);
            rows.push(row(
                format!("wheel_{tag}_m"),
                Unit::Metre,
                0,
                &[(2 + i, 1.0)],
            ));
        }
        rows
    }
}

/// A half-car preset by name (`half-car`).
///
/// # Errors
///
/// [`Error::InvalidParameter`] (`preset`) for any other name.
pub fn preset(name: &str) -> Result<HalfCar> {
    match name {
        "half-car" => Ok(HalfCar::paper_ev()),
        _ => Err(Error::invalid(
            "preset",
            format!("unknown half-car preset `{name}`; the preset is: half-car"),
        )),
    }
}
