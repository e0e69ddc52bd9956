//! The 2-DoF quarter car: body (sprung) mass over one wheel. Used as a limit case of the full
//! car and as a check against its closed-form FRF.

use super::{Dof, DofKind, LinearModel, OutputRow, RoadInput, Unit};
use crate::conventions::{Track, GRAVITY};
use crate::error::{self, Result};
use crate::linalg::Matrix;

/// Quarter-car parameters. Coordinates `q = [z_s, z_u]`, one road input `u`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuarterCar {
    /// Sprung mass, kg.
    pub sprung_mass_kg: f64,
    /// Unsprung mass, kg.
    pub unsprung_mass_kg: f64,
    /// Suspension spring, N/m.
    pub spring_n_per_m: f64,
    /// Suspension damper, N·s/m.
    pub damper_n_s_per_m: f64,
    /// Tyre stiffness, N/m.
    pub tyre_stiffness_n_per_m: f64,
    /// Tyre damping, N·s/m.
    #[serde(default)]
    pub tyre_damping_n_s_per_m: f64,
}

impl QuarterCar {
    /// The preset `quarter-car`: one front corner of the paper's car
    /// [`FullCar::paper_ev`](super::FullCar): a quarter of its sprung mass with the battery
    /// ((1500 + 300)/4 = 450 kg), one front wheel (45 kg), the front corner's spring
    /// (25 000 N/m), damper (1800 N·s/m) and tyre (180 000 N/m, no tyre damping).
    pub fn paper_ev() -> Self {
        let full = super::FullCar::paper_ev();
        QuarterCar {
            sprung_mass_kg: (full.body_mass_kg + full.battery.mass_kg) / 4.0,
            unsprung_mass_kg: full.wheel_mass_kg[0],
            spring_n_per_m: full.spring_n_per_m[0],
            damper_n_s_per_m: full.damper_n_s_per_m[0],
            tyre_stiffness_n_per_m: full.tyre_stiffness_n_per_m[0],
            tyre_damping_n_s_per_m: full.tyre_damping_n_s_per_m[0],
        }
    }

    /// The standard quantities of the quarter car, in a stable order: `body_m`,
    /// `body_acc_m_s2`, `suspension_travel_m` (body up relative to the wheel positive),
    /// `tyre_force_n` (dynamic, compression positive) and `wheel_m`.
    pub fn outputs(&self) -> Vec<OutputRow> {
        let mut body = OutputRow::displacement("body_m", Unit::Metre, vec![1.0, 0.0], 1);
        let mut acc = body.clone();
        acc.name = "body_acc_m_s2".into();
        acc.unit = Unit::MetrePerSecond2;
        acc.da = std::mem::take(&mut acc.dq);
        acc.dq = vec![0.0; 2];
        let travel =
            OutputRow::displacement("suspension_travel_m", Unit::Metre, vec![1.0, -1.0], 1);
        let (kt, ct) = (self.tyre_stiffness_n_per_m, self.tyre_damping_n_s_per_m);
        let mut force = OutputRow::displacement("tyre_force_n", Unit::Newton, vec![0.0, -kt], 1);
        force.dv = vec![0.0, -ct];
        force.du = vec![kt];
        force.du_dot = vec![ct];
        let wheel = OutputRow::displacement("wheel_m", Unit::Metre, vec![0.0, 1.0], 1);
        body.name = "body_m".into();
        vec![body, acc, travel, force, wheel]
    }

    /// Builds the linear model.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming the field when a mass,
    /// the spring or the tyre stiffness is not finite and positive, or a damping is negative or
    /// not finite.
    pub fn linear_model(&self) -> Result<LinearModel> {
        let ms = error::positive("sprung_mass_kg", self.sprung_mass_kg)?;
        let mu = error::positive("unsprung_mass_kg", self.unsprung_mass_kg)?;
        let ks = error::positive("spring_n_per_m", self.spring_n_per_m)?;
        let cs = error::non_negative("damper_n_s_per_m", self.damper_n_s_per_m)?;
        let kt = error::positive("tyre_stiffness_n_per_m", self.tyre_stiffness_n_per_m)?;
        let ct = error::non_negative("tyre_damping_n_s_per_m", self.tyre_damping_n_s_per_m)?;
        let two = |a: f64, b: f64, c: f64| Matrix::from_fn(2, 2, |i, j| [[a, b], [b, c]][i][j]);
        let model = LinearModel {
            dofs: vec![
                Dof {
                    name: "body".into(),
                    kind: DofKind::Translation,
                },
                Dof {
                    name: "wheel".into(),
                    kind: DofKind::Translation,
                },
            ],
            inputs: vec![RoadInput {
                name: "u".into(),
                track: Track::Right,
                x_m: 0.0,
            }],
            mass: two(ms, 0.0, mu),
            damping: two(cs, -cs, cs + ct),
            stiffness: two(ks, -ks, ks + kt),
            input_stiffness: Matrix::from_fn(2, 1, |i, _| if i == 1 { kt } else { 0.0 }),
            input_damping: Matrix::from_fn(2, 1, |i, _| if i == 1 { ct } else { 0.0 }),
            gravity_load: vec![-ms * GRAVITY, -mu * GRAVITY],
        };
        model.check()?;
        Ok(model)
    }
}
