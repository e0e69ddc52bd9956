//! Analytic sensitivities of a study's aggregated RMS values and baseline-normalised indices to
//! every vehicle parameter (issue 12; the formulas are stated here).
//!
//! With `D(ω) = K + jωC − ω²M` and `H = D⁻¹F`, `F = F_k + jωF_c`,
//!
//! ```text
//! ∂H/∂p = D⁻¹ (∂F/∂p − (∂D/∂p) H)
//! ```
//!
//! and an output row `y = r(ω)·H + d(ω)` (`r = Dq + jωDv − ω²Da`, `d = Du + jωDu̇`) moves by
//! `∂y = r·∂H + (∂r)·H + ∂d`. The row coefficients depend on parameters too: the battery
//! point on e and f, a suspension travel on a, b, c, d, a tyre force on its tyre's stiffness and
//! damping, and a tyre load ratio on its static load `N_i = −k_ti δ_st,i`, whose derivative
//! follows from `∂δ_st = K⁻¹ (∂W − (∂K) δ_st)`.
//!
//! The mean square `m₀ = ∫ y G_uu yᴴ df` then moves by `∂m₀ = ∫ 2 Re(∂y G_uu yᴴ) df`, computed
//! by the response-spectra door as a cross mean square ([`RoadSweep::cross_mean_squares`]),
//! and `∂RMS = ∂m₀ / (2 RMS)` (0 where the RMS is 0, where `m₀` has its minimum).
//!
//! # What the road does
//!
//! A [`Study`] holds its road resolved ([`Study::road`]): the track PSDs, the band and the
//! coherence, including an isotropic coherence's track spacing B, are fixed numbers of the
//! study, not functions of the vehicle. So a vehicle parameter changes the road only where the
//! model places the road inputs: the tyre contact points' longitudinal positions x_i (a for the
//! front, −b for the rear), which set the wheelbase delay `τ = (a + b)/v`. With
//! `G_uu[i][j] = P_i G⁰_ij P_j*`, `P_i = e^{jωx_i/v}` (the consistent form; the printed Eq. 15
//! has the conjugate), moving x_i by ∂x_i adds `(jω ∂x_i / v)·y_i` to the row's `∂y_i`. This is
//! exactly what a finite difference of the whole pipeline gives (rebuild the study with the
//! vehicle's parameter perturbed, [`Study::run`], aggregate): its road's B does not follow
//! c + d. A study rebuilt from a description whose `road.track_spacing_m` is left to default
//! would also move B with c and d; that term is not included.
//!
//! # The baseline-normalised index
//!
//! `I(e, f) = (1/n_q) Σ_q A_q(e, f) / A_q(e₁, f₁)` with `A_q` the aggregated RMS of quantity q
//! and (e₁, f₁) the position of the study's first case. The baseline is the same vehicle with
//! the battery at case 1's position, so it moves with every vehicle parameter (springs,
//! masses, geometry, battery mass), and does not move with e and f, which are the evaluated
//! position's coordinates only: `∂I/∂e` moves the evaluated battery with case 1's battery held
//! where it is (so case 1 itself has a nonzero `∂I/∂e` though `I = 1` there).
//!
//! # Aggregation over speeds
//!
//! As the study's [`Aggregation`]: the mean (or weighted mean) of the derivatives; for the
//! maximum, the derivative at the speed where the RMS is largest (the first such speed).

use super::definition::Study;
use super::index::Aggregation;
use crate::conventions::{Corner, GRAVITY};
use crate::error::{self, Error, Result};
use crate::frf::{FrequencyGrid, Frf};
use crate::linalg::{DynamicStiffnessSolver, Matrix, C64};
use crate::model::{Formulation, FullCar, OutputRow, QuantityKind};
use crate::road::RoadSpectrum;
use crate::spectral::RoadSweep;
use crate::statics::static_equilibrium;
use rayon::prelude::*;
use std::f64::consts::PI;

/// Degrees of freedom of the full car.
const N: usize = 7;
/// Road inputs of the full car.
const M: usize = 4;

/// A vehicle parameter of the full car with respect to which sensitivities are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Parameter {
    /// Suspension spring stiffness k_s at a corner, N/m.
    Spring(Corner),
    /// Suspension damping c_s at a corner, N·s/m.
    Damper(Corner),
    /// Tyre vertical stiffness k_t at a corner, N/m.
    TyreStiffness(Corner),
    /// Tyre vertical damping c_t at a corner, N·s/m.
    TyreDamping(Corner),
    /// Body mass without the battery Mc, kg.
    BodyMass,
    /// Battery mass Mb, kg.
    BatteryMass,
    /// Body roll inertia Ixx, kg·m².
    RollInertia,
    /// Body pitch inertia Iyy, kg·m².
    PitchInertia,
    /// Wheel (unsprung) mass at a corner, kg.
    WheelMass(Corner),
    /// CG to front axle a, m.
    A,
    /// CG to rear axle b, m.
    B,
    /// CG to the right wheels c, m.
    C,
    /// CG to the left wheels d, m.
    D,
    /// Battery longitudinal position e, m.
    E,
    /// Battery lateral position f, m.
    F,
}

impl Parameter {
    /// Every parameter, in the order of [`Sensitivities::parameters`]: springs, dampers, tyre
    /// stiffness and damping per corner (1 FR, 2 FL, 3 RR, 4 RL), Mc, Mb, Ixx, Iyy, wheel
    /// masses, a, b, c, d, e, f (30 in all).
    pub fn all() -> Vec<Parameter> {
        let mut out = Vec::with_capacity(30);
        for make in [
            Parameter::Spring as fn(Corner) -> Parameter,
            Parameter::Damper,
            Parameter::TyreStiffness,
            Parameter::TyreDamping,
        ] {
            out.extend(Corner::ALL.iter().map(|&c| make(c)));
        }
        out.extend([
            Parameter::BodyMass,
            Parameter::BatteryMass,
            Parameter::RollInertia,
            Parameter::PitchInertia,
        ]);
        out.extend(Corner::ALL.iter().map(|&c| Parameter::WheelMass(c)));
        out.extend([
            Parameter::A,
            Parameter::B,
            Parameter::C,
            Parameter::D,
            Parameter::E,
            Parameter::F,
        ]);
        out
    }

    /// The parameters of the vehicle itself: [`Parameter::all`] without the battery position
    /// e and f (28).
    pub fn vehicle() -> Vec<Parameter> {
        Self::all()
            .into_iter()
            .filter(|p| !matches!(p, Parameter::E | Parameter::F))
            .collect()
    }

    /// The name with its unit, as in files: `k_s1_n_m`, `c_s1_n_s_m`, `k_t1_n_m`,
    /// `c_t1_n_s_m`, `mc_kg`, `mb_kg`, `ixx_kg_m2`, `iyy_kg_m2`, `m_w1_kg`, `a_m`, … `f_m`
    /// (corner numbers 1 FR, 2 FL, 3 RR, 4 RL).
    pub fn name(self) -> String {
        let n = |c: Corner| c.index() + 1;
        match self {
            Parameter::Spring(c) => format!("k_s{}_n_m", n(c)),
            Parameter::Damper(c) => format!("c_s{}_n_s_m", n(c)),
            Parameter::TyreStiffness(c) => format!("k_t{}_n_m", n(c)),
            Parameter::TyreDamping(c) => format!("c_t{}_n_s_m", n(c)),
            Parameter::BodyMass => "mc_kg".into(),
            Parameter::BatteryMass => "mb_kg".into(),
            Parameter::RollInertia => "ixx_kg_m2".into(),
            Parameter::PitchInertia => "iyy_kg_m2".into(),
            Parameter::WheelMass(c) => format!("m_w{}_kg", n(c)),
            Parameter::A => "a_m".into(),
            Parameter::B => "b_m".into(),
            Parameter::C => "c_m".into(),
            Parameter::D => "d_m".into(),
            Parameter::E => "e_m".into(),
            Parameter::F => "f_m".into(),
        }
    }

    /// The parameter's value in `car` (e and f: its battery position), SI.
    pub fn value(self, car: &FullCar) -> f64 {
        match self {
            Parameter::Spring(c) => car.spring_n_per_m[c.index()],
            Parameter::Damper(c) => car.damper_n_s_per_m[c.index()],
            Parameter::TyreStiffness(c) => car.tyre_stiffness_n_per_m[c.index()],
            Parameter::TyreDamping(c) => car.tyre_damping_n_s_per_m[c.index()],
            Parameter::BodyMass => car.body_mass_kg,
            Parameter::BatteryMass => car.battery.mass_kg,
            Parameter::RollInertia => car.roll_inertia_kg_m2,
            Parameter::PitchInertia => car.pitch_inertia_kg_m2,
            Parameter::WheelMass(c) => car.wheel_mass_kg[c.index()],
            Parameter::A => car.a_m,
            Parameter::B => car.b_m,
            Parameter::C => car.c_m,
            Parameter::D => car.d_m,
            Parameter::E => car.battery.e_m,
            Parameter::F => car.battery.f_m,
        }
    }

    /// Sets the parameter in `car` to `value`, SI.
    pub fn set(self, car: &mut FullCar, value: f64) {
        let slot = match self {
            Parameter::Spring(c) => &mut car.spring_n_per_m[c.index()],
            Parameter::Damper(c) => &mut car.damper_n_s_per_m[c.index()],
            Parameter::TyreStiffness(c) => &mut car.tyre_stiffness_n_per_m[c.index()],
            Parameter::TyreDamping(c) => &mut car.tyre_damping_n_s_per_m[c.index()],
            Parameter::BodyMass => &mut car.body_mass_kg,
            Parameter::BatteryMass => &mut car.battery.mass_kg,
            Parameter::RollInertia => &mut car.roll_inertia_kg_m2,
            Parameter::PitchInertia => &mut car.pitch_inertia_kg_m2,
            Parameter::WheelMass(c) => &mut car.wheel_mass_kg[c.index()],
            Parameter::A => &mut car.a_m,
            Parameter::B => &mut car.b_m,
            Parameter::C => &mut car.c_m,
            Parameter::D => &mut car.d_m,
            Parameter::E => &mut car.battery.e_m,
            Parameter::F => &mut car.battery.f_m,
        };
        *slot = value;
    }

    /// `(∂x, ∂y)` of a corner's position (x, y) with respect to this parameter.
    fn corner_motion(self, corner: Corner) -> (f64, f64) {
        let front = corner.is_front();
        let right = matches!(corner, Corner::FrontRight | Corner::RearRight);
        match self {
            Parameter::A if front => (1.0, 0.0),
            Parameter::B if !front => (-1.0, 0.0),
            Parameter::C if right => (0.0, -1.0),
            Parameter::D if !right => (0.0, 1.0),
            _ => (0.0, 0.0),
        }
    }
}

/// A parameter with its name and value.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterValue {
    /// The parameter.
    pub parameter: Parameter,
    /// [`Parameter::name`].
    pub name: String,
    /// Its value in the evaluated vehicle, SI.
    pub value: f64,
}

/// The sensitivities of one battery position of a study ([`Study::sensitivities`],
/// [`Study::sensitivities_at`]). Tables are `[parameter][quantity]` and `[parameter][set]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivities {
    /// The battery position, m.
    pub e_m: f64,
    /// The battery position, m.
    pub f_m: f64,
    /// The aggregation over speeds.
    pub aggregation: Aggregation,
    /// The parameters, in [`Parameter::all`] order, with their values.
    pub parameters: Vec<ParameterValue>,
    /// The study's quantities (`heave_m`, …).
    pub quantities: Vec<String>,
    /// Each quantity's aggregated RMS, in its unit.
    pub rms: Vec<f64>,
    /// `∂RMS_q/∂p`, in the quantity's unit per the parameter's unit.
    pub d_rms: Vec<Vec<f64>>,
    /// `(p / RMS_q)·∂RMS_q/∂p` (0 where the RMS is 0).
    pub elasticity: Vec<Vec<f64>>,
    /// The index sets' names.
    pub index_sets: Vec<String>,
    /// Each set's baseline-normalised index `(1/n_q) Σ_q A_q / A_q(case 1)`.
    pub index: Vec<f64>,
    /// `∂I/∂p` of the baseline-normalised index, the baseline moving with the vehicle's
    /// parameters and not with e and f (see the module docs).
    pub d_index: Vec<Vec<f64>>,
    /// `(p / I)·∂I/∂p`.
    pub index_elasticity: Vec<Vec<f64>>,
}

/// Quantity names, aggregated RMS `[q]` and derivatives `[p][q]`, summed over a road mix.
type MixedAggregate = (Vec<String>, Vec<f64>, Vec<Vec<f64>>);

/// `∂M, ∂C, ∂K, ∂F_k, ∂F_c, ∂W` and the road inputs' `∂x` of the full car for one parameter.
#[derive(Debug, Clone)]
struct ModelDerivative {
    dm: [f64; N * N],
    dc: [f64; N * N],
    dk: [f64; N * N],
    dfk: [f64; N * M],
    dfc: [f64; N * M],
    dw: [f64; N],
    dx: [f64; M],
}

impl ModelDerivative {
    /// The derivative of [`FullCar::linear_model`] in `formulation`.
    fn of(car: &FullCar, formulation: Formulation, p: Parameter) -> Self {
        let mut d = ModelDerivative {
            dm: [0.0; N * N],
            dc: [0.0; N * N],
            dk: [0.0; N * N],
            dfk: [0.0; N * M],
            dfc: [0.0; N * M],
            dw: [0.0; N],
            dx: [0.0; M],
        };
        let consistent = formulation == Formulation::Consistent;
        let (mb, e, f) = (car.battery.mass_kg, car.battery.e_m, car.battery.f_m);
        let sym = |a: &mut [f64; N * N], i: usize, j: usize, v: f64| {
            a[i * N + j] += v;
            if i != j {
                a[j * N + i] += v;
            }
        };
        // ∂/∂s_i of `Σ s_i [t tᵀ, −t; −tᵀ, 1]`.
        let element = |a: &mut [f64; N * N], corner: Corner| {
            let i = corner.index();
            let (x, y) = car.corner_position(corner);
            let t = [1.0, y, -x];
            for r in 0..3 {
                for c in 0..3 {
                    a[r * N + c] += t[r] * t[c];
                }
                a[r * N + 3 + i] -= t[r];
                a[(3 + i) * N + r] -= t[r];
            }
            a[(3 + i) * N + 3 + i] += 1.0;
        };
        match p {
            Parameter::Spring(c) => element(&mut d.dk, c),
            Parameter::Damper(c) => element(&mut d.dc, c),
            Parameter::TyreStiffness(c) => {
                let i = c.index();
                d.dk[(3 + i) * N + 3 + i] = 1.0;
                d.dfk[(3 + i) * M + i] = 1.0;
            }
            Parameter::TyreDamping(c) => {
                let i = c.index();
                d.dc[(3 + i) * N + 3 + i] = 1.0;
                d.dfc[(3 + i) * M + i] = 1.0;
            }
            Parameter::BodyMass => {
                d.dm[0] = 1.0;
                d.dw[0] = -GRAVITY;
            }
            Parameter::BatteryMass => {
                d.dm[0] = 1.0;
                sym(&mut d.dm, 1, 1, f * f);
                sym(&mut d.dm, 2, 2, e * e);
                sym(&mut d.dm, 1, 2, -e * f);
                if consistent {
                    sym(&mut d.dm, 0, 1, f);
                    sym(&mut d.dm, 0, 2, -e);
                }
                d.dw[0] = -GRAVITY;
                d.dw[1] = -GRAVITY * f;
                d.dw[2] = if consistent {
                    GRAVITY * e
                } else {
                    -GRAVITY * e
                };
            }
            Parameter::RollInertia => d.dm[N + 1] = 1.0,
            Parameter::PitchInertia => d.dm[2 * N + 2] = 1.0,
            Parameter::WheelMass(c) => {
                let i = c.index();
                d.dm[(3 + i) * N + 3 + i] = 1.0;
                d.dw[3 + i] = -GRAVITY;
            }
            Parameter::E => {
                sym(&mut d.dm, 2, 2, 2.0 * mb * e);
                sym(&mut d.dm, 1, 2, -mb * f);
                if consistent {
                    sym(&mut d.dm, 0, 2, -mb);
                }
                d.dw[2] = if consistent {
                    mb * GRAVITY
                } else {
                    -mb * GRAVITY
                };
            }
            Parameter::F => {
                sym(&mut d.dm, 1, 1, 2.0 * mb * f);
                sym(&mut d.dm, 1, 2, -mb * e);
                if consistent {
                    sym(&mut d.dm, 0, 1, mb);
                }
                d.dw[1] = -mb * GRAVITY;
            }
            Parameter::A | Parameter::B | Parameter::C | Parameter::D => {
                for corner in Corner::ALL {
                    let (dxc, dyc) = p.corner_motion(corner);
                    if dxc == 0.0 && dyc == 0.0 {
                        continue;
                    }
                    let i = corner.index();
                    d.dx[i] = dxc;
                    let (x, y) = car.corner_position(corner);
                    let t = [1.0, y, -x];
                    let dt = [0.0, dyc, -dxc];
                    for (a, s) in [
                        (&mut d.dk, car.spring_n_per_m[i]),
                        (&mut d.dc, car.damper_n_s_per_m[i]),
                    ] {
                        for r in 0..3 {
                            for c in 0..3 {
                                a[r * N + c] += s * (dt[r] * t[c] + t[r] * dt[c]);
                            }
                            a[r * N + 3 + i] -= s * dt[r];
                            a[(3 + i) * N + r] -= s * dt[r];
                        }
                    }
                }
            }
        }
        d
    }
}

/// The derivative of an output row's coefficients, as a row (name and kind of the original).
///
/// `static_q` is the static equilibrium the row was built with and `d_static` its derivative.
fn row_derivative(
    row: &OutputRow,
    car: &FullCar,
    static_q: &[f64],
    d_static: &[f64],
    p: Parameter,
) -> Result<OutputRow> {
    let mut d = OutputRow {
        name: row.name.clone(),
        unit: row.unit,
        kind: row.kind.clone(),
        dq: vec![0.0; N],
        dv: vec![0.0; N],
        da: vec![0.0; N],
        du: vec![0.0; M],
        du_dot: vec![0.0; M],
    };
    match &row.kind {
        QuantityKind::Body { .. }
        | QuantityKind::TyreDeflection(_)
        | QuantityKind::Wheel { .. } => {}
        QuantityKind::BodyPoint { point, order } => {
            // Only the battery point moves: t = (1, f, −e).
            if point == "battery" {
                let v = match order {
                    0 => &mut d.dq,
                    1 => &mut d.dv,
                    _ => &mut d.da,
                };
                match p {
                    Parameter::E => v[2] = -1.0,
                    Parameter::F => v[1] = 1.0,
                    _ => {}
                }
            }
        }
        QuantityKind::SuspensionTravel(c) => {
            let (dx, dy) = p.corner_motion(*c);
            d.dq[1] = dy;
            d.dq[2] = -dx;
        }
        QuantityKind::TyreForce(c) => tyre_force_derivative(&mut d, *c, p),
        QuantityKind::TyreLoadRatio(c) => {
            // ratio = force / N with N = −k_t δ_st,i:
            // ∂ratio = ∂force / N − ratio · ∂N / N.
            let i = c.index();
            let kt = car.tyre_stiffness_n_per_m[i];
            let load = -kt * static_q[3 + i];
            let dkt = if p == Parameter::TyreStiffness(*c) {
                1.0
            } else {
                0.0
            };
            let d_load = -dkt * static_q[3 + i] - kt * d_static[3 + i];
            tyre_force_derivative(&mut d, *c, p);
            for (dst, src) in [
                (&mut d.dq, &row.dq),
                (&mut d.dv, &row.dv),
                (&mut d.da, &row.da),
                (&mut d.du, &row.du),
                (&mut d.du_dot, &row.du_dot),
            ] {
                for (a, &r) in dst.iter_mut().zip(src) {
                    *a = *a / load - r * d_load / load;
                }
            }
        }
        other => {
            return Err(Error::invalid(
                "sensitivities",
                format!(
                    "no derivative is known for quantity `{}` ({other:?})",
                    row.name
                ),
            ))
        }
    }
    Ok(d)
}

/// `∂/∂p` of the tyre force row `k_t(u − z) + c_t(u̇ − ż)` at corner `c`.
fn tyre_force_derivative(d: &mut OutputRow, c: Corner, p: Parameter) {
    let i = c.index();
    if p == Parameter::TyreStiffness(c) {
        d.dq[3 + i] = -1.0;
        d.du[i] = 1.0;
    }
    if p == Parameter::TyreDamping(c) {
        d.dv[3 + i] = -1.0;
        d.du_dot[i] = 1.0;
    }
}

/// Per-speed RMS `[speed][quantity]` and their derivatives `[speed][quantity][parameter]` of
/// the chosen quantities of one vehicle.
struct SpeedDerivatives {
    names: Vec<String>,
    rms: Vec<Vec<f64>>,
    d_rms: Vec<Vec<Vec<f64>>>,
}

/// `r(ω)` and `d(ω)` of a row: `y = r·H + d`.
fn row_at(row: &OutputRow, w: f64) -> ([C64; N], [C64; M]) {
    let mut r = [C64::new(0.0, 0.0); N];
    for (i, ri) in r.iter_mut().enumerate() {
        *ri = C64::new(row.dq[i] - w * w * row.da[i], w * row.dv[i]);
    }
    let mut d = [C64::new(0.0, 0.0); M];
    for (j, dj) in d.iter_mut().enumerate() {
        *dj = C64::new(row.du[j], w * row.du_dot[j]);
    }
    (r, d)
}

/// Quantities per cross-mean-square product: bounds the coefficient storage.
const QUANTITY_CHUNK: usize = 4;

impl Study {
    /// The sensitivities of case `case` (0-based index into [`Study::cases`]): as
    /// [`Study::sensitivities_at`] at that case's battery position.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] (`case`) for an index past the cases; as
    /// [`Study::sensitivities_at`].
    pub fn sensitivities(&self, case: usize) -> Result<Sensitivities> {
        let c = self.cases.get(case).ok_or_else(|| {
            Error::invalid(
                "case",
                format!(
                    "case index {case} is past the study's {} cases",
                    self.cases.len()
                ),
            )
        })?;
        self.sensitivities_at(c.e_m, c.f_m)
    }

    /// The derivatives of every study quantity's aggregated RMS (the study's
    /// [`Aggregation`] over its speeds) and of every index set's baseline-normalised index,
    /// with the battery of the study's vehicle at (e, f), with respect to every
    /// [`Parameter`], computed analytically (see the module docs for what the road and the
    /// baseline do).
    ///
    /// # Errors
    ///
    /// Those of [`Study::validate`]; [`Error::InvalidParameter`] (`vehicle.model`) for a model
    /// other than the 7-DoF `full-car`; a position that is not finite (`e_m`, `f_m`); a vehicle
    /// whose tyre lifts off at (e, f) or at case 1; a singular stiffness or dynamic stiffness.
    pub fn sensitivities_at(&self, e_m: f64, f_m: f64) -> Result<Sensitivities> {
        self.sensitivities_over_roads(e_m, f_m, &[(&self.road, 1.0)])
    }

    /// As [`Study::sensitivities_at`], on a mix of roads with occurrence weights (as a map's
    /// `[[map.roads]]`): every aggregated RMS, the baseline's included, is the weighted mean of
    /// its aggregates on each road (the weights normalised to sum to 1), and so is each
    /// derivative; the index and its derivative follow from those.
    ///
    /// # Errors
    ///
    /// As [`Study::sensitivities_at`]; [`Error::InvalidParameter`] for `roads` when there is
    /// none, or a weight is negative or not finite, or the weights sum to zero.
    pub fn sensitivities_over_roads(
        &self,
        e_m: f64,
        f_m: f64,
        roads: &[(&RoadSpectrum, f64)],
    ) -> Result<Sensitivities> {
        self.validate()?;
        self.full_car_only("sensitivities")?;
        let model = self.vehicle.model_name();
        if self.vehicle.n_dofs() != N {
            // The derivatives below are those of the 7-DoF matrices (payloads, which no
            // parameter moves, included); a pack or a seat has parameters of its own.
            return Err(Error::invalid(
                "vehicle.model",
                format!(
                    "sensitivities are computed for the 7-DoF `full-car` model (payloads \
                     included), not for `{model}`: its pack or seat DoFs and parameters are not \
                     covered; run them on `model = \"full-car\"`, or compare two studies"
                ),
            ));
        }
        error::finite("e_m", e_m)?;
        error::finite("f_m", f_m)?;
        let total: f64 = roads.iter().map(|r| r.1).sum();
        if roads.iter().any(|r| !(r.1 >= 0.0 && r.1.is_finite())) || total.is_nan() || total <= 0.0
        {
            return Err(Error::invalid(
                "roads",
                "needs at least one road, and weights that are finite, non-negative and not all zero",
            ));
        }
        let grid = self.grid.build()?;
        let params = Parameter::all();
        let car = self.vehicle.with_battery_at(e_m, f_m);
        let set_names: Vec<String> = {
            let mut v: Vec<String> = Vec::new();
            for s in &self.index_sets {
                for q in &s.quantities {
                    if !v.contains(q) {
                        v.push(q.clone());
                    }
                }
            }
            v
        };
        let first = &self.cases[0];
        let base_car = self.vehicle.with_battery_at(first.e_m, first.f_m);
        let mut mixed: Option<[MixedAggregate; 2]> = None;
        for &(spectrum, weight) in roads {
            let share = weight / total;
            let road = self.road_sweep(&self.vehicle, spectrum, &grid)?;
            let at = self.speed_derivatives(&road, &grid, &car, &params, None)?;
            let mut base =
                self.speed_derivatives(&road, &grid, &base_car, &params, Some(&set_names))?;
            // The baseline's battery stays at case 1's position.
            for per_speed in &mut base.d_rms {
                for per_q in per_speed {
                    for (p, d) in params.iter().zip(per_q.iter_mut()) {
                        if matches!(p, Parameter::E | Parameter::F) {
                            *d = 0.0;
                        }
                    }
                }
            }
            let parts = [
                (self.aggregate_derivatives(&at), at.names),
                (self.aggregate_derivatives(&base), base.names),
            ];
            let acc = mixed.get_or_insert_with(|| {
                parts.clone().map(|((r, d), names)| {
                    (names, vec![0.0; r.len()], vec![vec![0.0; r.len()]; d.len()])
                })
            });
            for (((r, d), _), (_, sum_r, sum_d)) in parts.into_iter().zip(acc.iter_mut()) {
                for (a, x) in sum_r.iter_mut().zip(r) {
                    *a += share * x;
                }
                for (row, xs) in sum_d.iter_mut().zip(d) {
                    for (a, x) in row.iter_mut().zip(xs) {
                        *a += share * x;
                    }
                }
            }
        }
        let Some([(names, rms, d_rms), (base_names, base_rms, base_d)]) = mixed else {
            return Err(Error::invalid("roads", "needs at least one road"));
        };
        let values: Vec<f64> = params.iter().map(|p| p.value(&car)).collect();
        let nq = names.len();
        let elasticity: Vec<Vec<f64>> = (0..params.len())
            .map(|p| {
                (0..nq)
                    .map(|q| ratio(values[p] * d_rms[p][q], rms[q]))
                    .collect()
            })
            .collect();
        let mut index = Vec::new();
        let mut d_index = vec![Vec::new(); params.len()];
        for set in &self.index_sets {
            let mut value = 0.0;
            let mut dv = vec![0.0; params.len()];
            let n = set.quantities.len() as f64;
            for name in &set.quantities {
                let (Some(q), Some(b)) = (
                    names.iter().position(|x| x == name),
                    base_names.iter().position(|x| x == name),
                ) else {
                    return Err(Error::invalid(
                        "index.sets",
                        format!("unknown quantity `{name}`"),
                    ));
                };
                let (a, a0) = (rms[q], base_rms[b]);
                if a0 == 0.0 {
                    // As `VibrationIndex`: a quantity that vanishes at the baseline adds 0.
                    continue;
                }
                value += a / a0 / n;
                for p in 0..params.len() {
                    dv[p] += (d_rms[p][q] / a0 - a * base_d[p][b] / (a0 * a0)) / n;
                }
            }
            index.push(value);
            for p in 0..params.len() {
                d_index[p].push(dv[p]);
            }
        }
        let index_elasticity = (0..params.len())
            .map(|p| {
                index
                    .iter()
                    .zip(&d_index[p])
                    .map(|(&i, &d)| ratio(values[p] * d, i))
                    .collect()
            })
            .collect();
        Ok(Sensitivities {
            e_m,
            f_m,
            aggregation: self.aggregation,
            parameters: params
                .iter()
                .zip(&values)
                .map(|(&p, &v)| ParameterValue {
                    parameter: p,
                    name: p.name(),
                    value: v,
                })
                .collect(),
            quantities: names,
            rms,
            d_rms,
            elasticity,
            index_sets: self.index_sets.iter().map(|s| s.name.clone()).collect(),
            index,
            d_index,
            index_elasticity,
        })
    }

    /// Aggregates per-speed RMS and derivatives over the speeds as [`Study::aggregation`]:
    /// `(A[q], ∂A[p][q])`.
    fn aggregate_derivatives(&self, s: &SpeedDerivatives) -> (Vec<f64>, Vec<Vec<f64>>) {
        let ns = s.rms.len();
        let nq = s.names.len();
        let np = s.d_rms.first().and_then(|r| r.first()).map_or(0, Vec::len);
        let weights: Vec<f64> = match (self.aggregation, &self.speed_weights) {
            (Aggregation::WeightedMean, Some(w)) => {
                let sum: f64 = w.iter().sum();
                w.iter().map(|x| x / sum).collect()
            }
            _ => vec![1.0 / ns as f64; ns],
        };
        let mut a = vec![0.0; nq];
        let mut d = vec![vec![0.0; nq]; np];
        for q in 0..nq {
            if self.aggregation == Aggregation::Max {
                let mut best = 0;
                for k in 1..ns {
                    if s.rms[k][q] > s.rms[best][q] {
                        best = k;
                    }
                }
                a[q] = s.rms[best][q];
                for p in 0..np {
                    d[p][q] = s.d_rms[best][q][p];
                }
            } else {
                for k in 0..ns {
                    a[q] += weights[k] * s.rms[k][q];
                    for p in 0..np {
                        d[p][q] += weights[k] * s.d_rms[k][q][p];
                    }
                }
            }
        }
        (a, d)
    }

    /// RMS and their derivatives per speed for `car` (battery where it is), for the study's
    /// quantities (or those named in `only`).
    fn speed_derivatives(
        &self,
        road: &RoadSweep,
        grid: &FrequencyGrid,
        car: &FullCar,
        params: &[Parameter],
        only: Option<&[String]>,
    ) -> Result<SpeedDerivatives> {
        let model = car.linear_model(self.formulation)?;
        let static_q = static_equilibrium(&model)?;
        for c in 0..4 {
            if car.tyre_stiffness_n_per_m[c] * static_q[3 + c] >= 0.0 {
                return Err(Error::invalid(
                    "battery",
                    format!(
                        "with the battery at ({}, {}) m the static load on tyre {} is not positive: the wheel lifts off",
                        car.battery.e_m,
                        car.battery.f_m,
                        c + 1
                    ),
                ));
            }
        }
        let mut quantities = self.quantities(car, &static_q)?;
        if let Some(names) = only {
            quantities.retain(|q| names.contains(&q.name));
        }
        let derivs: Vec<ModelDerivative> = params
            .iter()
            .map(|&p| ModelDerivative::of(car, self.formulation, p))
            .collect();
        // ∂δ_st = K⁻¹ (∂W − ∂K δ_st).
        let d_static: Vec<Vec<f64>> = derivs
            .iter()
            .map(|d| {
                let rhs: Vec<f64> = (0..N)
                    .map(|i| d.dw[i] - (0..N).map(|j| d.dk[i * N + j] * static_q[j]).sum::<f64>())
                    .collect();
                model.stiffness.solve(
                    &rhs,
                    "the stiffness matrix K",
                    "every DoF must be held by springs and tyres",
                )
            })
            .collect::<Result<_>>()?;

        let freqs = grid.freqs_hz();
        let nf = freqs.len();
        let frf = Frf::compute(&model, grid)?;
        // D⁻¹ at every frequency: the FRF solve with the identity as its right-hand side.
        let mut solver = DynamicStiffnessSolver::new(
            &model.mass,
            &model.damping,
            &model.stiffness,
            &Matrix::identity(N),
            &Matrix::zeros(N, N),
        );
        let mut dinv = vec![C64::new(0.0, 0.0); nf * N * N];
        for (k, &f) in freqs.iter().enumerate() {
            solver.solve(2.0 * PI * f, &mut dinv[k * N * N..(k + 1) * N * N])?;
        }
        let h: Vec<C64> = (0..nf).flat_map(|k| frf.at(k)).collect();
        // ∂H = D⁻¹ (∂F − ∂D·H) per parameter, [k][dof][input].
        let d_h: Vec<Vec<C64>> = derivs
            .par_iter()
            .map(|d| {
                // ∂D and ∂F are sparse: visit their nonzero entries only, and only the rows of
                // Z = ∂F − ∂D·H that can be nonzero.
                let dd_nz: Vec<(usize, usize, f64, f64, f64)> = (0..N * N)
                    .filter(|&e| d.dk[e] != 0.0 || d.dc[e] != 0.0 || d.dm[e] != 0.0)
                    .map(|e| (e / N, e % N, d.dk[e], d.dc[e], d.dm[e]))
                    .collect();
                let df_nz: Vec<(usize, f64, f64)> = (0..N * M)
                    .filter(|&e| d.dfk[e] != 0.0 || d.dfc[e] != 0.0)
                    .map(|e| (e, d.dfk[e], d.dfc[e]))
                    .collect();
                let mut rows: Vec<usize> = dd_nz
                    .iter()
                    .map(|e| e.0)
                    .chain(df_nz.iter().map(|e| e.0 / M))
                    .collect();
                rows.sort_unstable();
                rows.dedup();
                let mut out = vec![C64::new(0.0, 0.0); nf * N * M];
                let mut z = [C64::new(0.0, 0.0); N * M];
                for k in 0..nf {
                    let w = 2.0 * PI * freqs[k];
                    let hk = &h[k * N * M..(k + 1) * N * M];
                    z.fill(C64::new(0.0, 0.0));
                    for &(e, fk, fc) in &df_nz {
                        z[e] = C64::new(fk, w * fc);
                    }
                    for &(i, l, dk, dc, dm) in &dd_nz {
                        let dd = C64::new(dk - w * w * dm, w * dc);
                        for j in 0..M {
                            z[i * M + j] -= dd * hk[l * M + j];
                        }
                    }
                    let di = &dinv[k * N * N..(k + 1) * N * N];
                    let o = &mut out[k * N * M..(k + 1) * N * M];
                    for i in 0..N {
                        let mut acc = [C64::new(0.0, 0.0); M];
                        for &l in &rows {
                            let a = di[i * N + l];
                            for j in 0..M {
                                acc[j] += a * z[l * M + j];
                            }
                        }
                        o[i * M..(i + 1) * M].copy_from_slice(&acc);
                    }
                }
                out
            })
            .collect();
        // The lag: ∂y_i gains s·(jω ∂x_i / v)·y_i; the 1/v is applied per speed below.
        let lag_sign = match self.formulation {
            Formulation::Consistent => 1.0,
            Formulation::PaperAsPrinted => -1.0,
        };
        let lagged: Vec<usize> = (0..params.len())
            .filter(|&p| derivs[p].dx.iter().any(|&x| x != 0.0))
            .collect();
        let speeds = road.speeds_mps();
        let np = params.len();
        let nq = quantities.len();
        let chunks: Vec<Vec<Vec<Vec<f64>>>> = quantities
            .par_chunks(QUANTITY_CHUNK)
            .map(|chunk| -> Result<Vec<Vec<Vec<f64>>>> {
                // Per quantity: y, ∂y per parameter, then the lag rows.
                let per = 1 + np + lagged.len();
                let mut rows: Vec<Vec<C64>> = Vec::with_capacity(chunk.len() * per);
                for row in chunk {
                    let drows: Vec<OutputRow> = params
                        .iter()
                        .zip(&d_static)
                        .map(|(&p, ds)| row_derivative(row, car, &static_q, ds, p))
                        .collect::<Result<_>>()?;
                    // The DoFs a row touches, and the parameters that move its coefficients.
                    let touches = |r: &OutputRow| -> Vec<usize> {
                        (0..N)
                            .filter(|&i| r.dq[i] != 0.0 || r.dv[i] != 0.0 || r.da[i] != 0.0)
                            .collect()
                    };
                    let used = touches(row);
                    let d_used: Vec<Vec<usize>> = drows.iter().map(touches).collect();
                    let d_direct: Vec<bool> = drows
                        .iter()
                        .map(|r| r.du.iter().chain(&r.du_dot).any(|&x| x != 0.0))
                        .collect();
                    let mut y = vec![C64::new(0.0, 0.0); nf * M];
                    let mut dys = vec![vec![C64::new(0.0, 0.0); nf * M]; np];
                    for k in 0..nf {
                        let w = 2.0 * PI * freqs[k];
                        let hk = &h[k * N * M..(k + 1) * N * M];
                        let (r, dd) = row_at(row, w);
                        let yk = &mut y[k * M..(k + 1) * M];
                        for j in 0..M {
                            let mut acc = dd[j];
                            for &i in &used {
                                acc += r[i] * hk[i * M + j];
                            }
                            yk[j] = acc;
                        }
                        for p in 0..np {
                            let dh = &d_h[p][k * N * M..(k + 1) * N * M];
                            let mut acc = [C64::new(0.0, 0.0); M];
                            for &i in &used {
                                for j in 0..M {
                                    acc[j] += r[i] * dh[i * M + j];
                                }
                            }
                            if !d_used[p].is_empty() || d_direct[p] {
                                let (dr, ddd) = row_at(&drows[p], w);
                                for j in 0..M {
                                    acc[j] += ddd[j];
                                }
                                for &i in &d_used[p] {
                                    for j in 0..M {
                                        acc[j] += dr[i] * hk[i * M + j];
                                    }
                                }
                            }
                            dys[p][k * M..(k + 1) * M].copy_from_slice(&acc);
                        }
                    }
                    let lag_rows: Vec<Vec<C64>> = lagged
                        .iter()
                        .map(|&p| {
                            let dx = derivs[p].dx;
                            let mut g = vec![C64::new(0.0, 0.0); nf * M];
                            for k in 0..nf {
                                let jw = C64::new(0.0, lag_sign * 2.0 * PI * freqs[k]);
                                for j in 0..M {
                                    g[k * M + j] = jw * dx[j] * y[k * M + j];
                                }
                            }
                            g
                        })
                        .collect();
                    rows.push(y);
                    rows.extend(dys);
                    rows.extend(lag_rows);
                }
                let pairs: Vec<(&[C64], &[C64])> = rows
                    .chunks(per)
                    .flat_map(|block| {
                        let y = block[0].as_slice();
                        block.iter().map(move |r| (r.as_slice(), y))
                    })
                    .collect();
                let ms = road.cross_mean_squares(&pairs)?;
                // [quantity in chunk][speed][0: m0, 1..: ∂m0 per parameter]
                Ok((0..chunk.len())
                    .map(|c| {
                        ms.iter()
                            .zip(speeds)
                            .map(|(at_speed, &v)| {
                                let x = &at_speed[c * per..(c + 1) * per];
                                let mut out = Vec::with_capacity(1 + np);
                                out.push(x[0]);
                                for p in 0..np {
                                    let mut dm = 2.0 * x[1 + p];
                                    if let Some(l) = lagged.iter().position(|&l| l == p) {
                                        dm += 2.0 * x[1 + np + l] / v;
                                    }
                                    out.push(dm);
                                }
                                out
                            })
                            .collect()
                    })
                    .collect())
            })
            .collect::<Result<Vec<_>>>()?
            .into_iter()
            .collect();
        let per_q: Vec<Vec<Vec<f64>>> = chunks.into_iter().flatten().collect();
        let ns = speeds.len();
        let mut rms = vec![vec![0.0; nq]; ns];
        let mut d_rms = vec![vec![vec![0.0; np]; nq]; ns];
        for (q, speeds_of_q) in per_q.iter().enumerate() {
            for (s, x) in speeds_of_q.iter().enumerate() {
                let r = x[0].max(0.0).sqrt();
                rms[s][q] = r;
                for p in 0..np {
                    d_rms[s][q][p] = if r > 0.0 { x[1 + p] / (2.0 * r) } else { 0.0 };
                }
            }
        }
        Ok(SpeedDerivatives {
            names: quantities.into_iter().map(|q| q.name).collect(),
            rms,
            d_rms,
        })
    }
}

/// `a / b`, 0 when `b` is 0.
fn ratio(a: f64, b: f64) -> f64 {
    if b != 0.0 {
        a / b
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::{Case, GridSpec, PsdSpeeds, StudyResult};

    /// A small asymmetric study with tyre damping, every catalogue quantity, two cases (the
    /// baseline at the CG and an eccentric battery), 3 speeds and 256 frequencies.
    fn small_study() -> Study {
        let mut s = Study::paper();
        s.vehicle.tyre_damping_n_s_per_m = [150.0, 120.0, 180.0, 140.0];
        s.vehicle.spring_n_per_m = [25000.0, 26500.0, 24000.0, 22500.0];
        s.vehicle.damper_n_s_per_m = [1800.0, 1700.0, 1600.0, 1650.0];
        s.vehicle.wheel_mass_kg = [45.0, 47.0, 44.0, 46.0];
        s.vehicle.d_m = 0.75;
        s.cases = vec![
            Case {
                name: "baseline".into(),
                e_m: 0.05,
                f_m: 0.02,
            },
            Case {
                name: "eccentric".into(),
                e_m: 0.3,
                f_m: -0.2,
            },
        ];
        s.speeds_mps = vec![8.0, 17.0, 31.0];
        s.report_speeds_mps = vec![];
        s.speed_weights = Some(vec![0.2, 0.5, 0.3]);
        s.grid = GridSpec {
            points: 256,
            ..GridSpec::default()
        };
        s.outputs = None;
        s
    }

    /// The aggregated RMS `[case][quantity]` of a run under `agg`.
    fn aggregated(r: &StudyResult, agg: Aggregation, w: &[f64]) -> Vec<Vec<f64>> {
        r.cases
            .iter()
            .map(|c| {
                (0..r.quantities.len())
                    .map(|q| {
                        let xs = c.rms.iter().map(|row| row[q]);
                        match agg {
                            Aggregation::Mean => xs.sum::<f64>() / c.rms.len() as f64,
                            Aggregation::Max => xs.fold(f64::NEG_INFINITY, f64::max),
                            Aggregation::WeightedMean => {
                                xs.zip(w).map(|(x, w)| x * w).sum::<f64>() / w.iter().sum::<f64>()
                            }
                        }
                    })
                    .collect()
            })
            .collect()
    }

    /// Analytic derivatives of every quantity's aggregated RMS and of every baseline-normalised
    /// index equal central finite differences of the whole pipeline (the study rebuilt with the
    /// parameter at p(1 ± h), [`Study::run`], aggregated), for every parameter and the three
    /// aggregations, to 1e-6 relative (of the derivative, or of `10⁻³·RMS/|p|`, an elasticity
    /// of 10⁻³, for a derivative that is nearly zero). The worst error is printed.
    #[test]
    fn analytic_sensitivities_match_finite_differences_of_the_pipeline() {
        check_against_finite_differences(&small_study(), &Parameter::all());
    }

    /// The same for the paper-as-printed formulation (its mass matrix, pitch load and input
    /// matrix differ) and the parameters whose derivatives depend on the formulation.
    #[test]
    fn paper_as_printed_sensitivities_match_finite_differences() {
        let mut study = small_study();
        study.formulation = Formulation::PaperAsPrinted;
        let params = [
            Parameter::BatteryMass,
            Parameter::E,
            Parameter::F,
            Parameter::A,
            Parameter::B,
            Parameter::TyreDamping(Corner::RearLeft),
        ];
        check_against_finite_differences(&study, &params);
    }

    fn check_against_finite_differences(study: &Study, params: &[Parameter]) {
        let w = study.speed_weights.clone().unwrap();
        let aggs = [
            Aggregation::Mean,
            Aggregation::Max,
            Aggregation::WeightedMean,
        ];
        let analytic: Vec<Sensitivities> = aggs
            .iter()
            .map(|&a| {
                let mut s = study.clone();
                s.aggregation = a;
                s.sensitivities(1).unwrap()
            })
            .collect();
        let names = study.quantity_names().unwrap();
        assert_eq!(analytic[0].quantities, names);
        let base = study.run(PsdSpeeds::Report, &|_| {}).unwrap();
        for (ai, &agg) in aggs.iter().enumerate() {
            let want = aggregated(&base, agg, &w);
            for (q, &r) in analytic[ai].rms.iter().enumerate() {
                assert!((r - want[1][q]).abs() <= 1e-12 * want[1][q].max(1e-300));
            }
        }
        let index_of = |a: &[Vec<f64>], set: &crate::study::IndexSet| -> f64 {
            set.quantities
                .iter()
                .map(|n| {
                    let q = names.iter().position(|x| x == n).unwrap();
                    a[1][q] / a[0][q]
                })
                .sum::<f64>()
                / set.quantities.len() as f64
        };
        let mut worst = (0.0_f64, String::new());
        for &p in params {
            let pi = Parameter::all().iter().position(|&x| x == p).unwrap();
            let run_at = |scale: f64| {
                let mut s = study.clone();
                let car = s.vehicle.with_battery_at(s.cases[1].e_m, s.cases[1].f_m);
                let v = p.value(&car) * scale;
                match p {
                    Parameter::E => s.cases[1].e_m = v,
                    Parameter::F => s.cases[1].f_m = v,
                    _ => p.set(&mut s.vehicle, v),
                }
                (s.run(PsdSpeeds::Report, &|_| {}).unwrap(), v)
            };
            let h = 1e-5;
            let (plus, vp) = run_at(1.0 + h);
            let (minus, vm) = run_at(1.0 - h);
            let value = analytic[0].parameters[pi].value;
            assert_eq!(analytic[0].parameters[pi].name, p.name());
            assert!(value != 0.0, "{}", p.name());
            for (ai, &agg) in aggs.iter().enumerate() {
                let (ap, am) = (aggregated(&plus, agg, &w), aggregated(&minus, agg, &w));
                let a = &analytic[ai];
                for q in 0..names.len() {
                    let fd = (ap[1][q] - am[1][q]) / (vp - vm);
                    let got = a.d_rms[pi][q];
                    let scale = fd.abs().max(a.rms[q] / value.abs() * 1e-3);
                    let err = (got - fd).abs() / scale;
                    if err > worst.0 {
                        worst = (
                            err,
                            format!("{} {} {:?}: {got} vs {fd}", p.name(), names[q], agg),
                        );
                    }
                    assert!(
                        err <= 1e-6,
                        "{} d{}/dp ({agg:?}): analytic {got} vs fd {fd} (rel {err:.2e})",
                        p.name(),
                        names[q]
                    );
                    let el = a.elasticity[pi][q];
                    assert!((el - value * got / a.rms[q]).abs() <= 1e-12 * el.abs().max(1e-12));
                }
                for (si, set) in study.index_sets.iter().enumerate() {
                    let fd = (index_of(&ap, set) - index_of(&am, set)) / (vp - vm);
                    let got = a.d_index[pi][si];
                    let scale = fd.abs().max(a.index[si] / value.abs() * 1e-3);
                    assert!(
                        (got - fd).abs() <= 1e-6 * scale,
                        "{} d index {} ({agg:?}): {got} vs {fd}",
                        p.name(),
                        set.name
                    );
                }
            }
        }
        eprintln!("worst relative error {:.3e} at {}", worst.0, worst.1);
    }
}
