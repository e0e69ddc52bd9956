//! The 7-DoF full-car model with an eccentric battery (docs/conventions.md#model, paper §2.1).
//!
//! Coordinates `q = [z, φ, θ, z1, z2, z3, z4]` from the unloaded-spring configuration; corner i's
//! body-side displacement is `t_i·[z, φ, θ]` with `t_i = [1, y_i, −x_i]`.

use super::attachments::{self, BatteryMounts, Payload, Seat};
use super::{BodyDof, Dof, DofKind, LinearModel, OutputRow, QuantityKind, RoadInput, Unit};
use crate::conventions::{body_point_row, Corner, GRAVITY};
use crate::error::{self, Error, Result};
use crate::linalg::Matrix;

/// Which equations to build.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Formulation {
    /// docs/conventions.md#model and #input-matrix: the battery couples heave to roll and pitch in
    /// M, a forward battery pitches the nose down, and the input matrix follows `G_xy ∝ E[X·Y*]`.
    #[default]
    Consistent,
    /// The paper's printed Eqs. (8), (9) and (15), inconsistencies included
    /// (docs/conventions.md#inconsistencies).
    PaperAsPrinted,
}

impl Formulation {
    /// The name used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Formulation::Consistent => "consistent",
            Formulation::PaperAsPrinted => "paper-as-printed",
        }
    }
}

impl std::str::FromStr for Formulation {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "consistent" => Ok(Formulation::Consistent),
            "paper-as-printed" => Ok(Formulation::PaperAsPrinted),
            _ => Err(Error::invalid(
                "formulation",
                format!("unknown formulation `{s}`; use `consistent` or `paper-as-printed`"),
            )),
        }
    }
}

impl Formulation {
    /// Every formulation, the default first.
    pub const ALL: [Formulation; 2] = [Formulation::Consistent, Formulation::PaperAsPrinted];

    /// The other formulation: what a side-by-side comparison runs beside this one.
    pub fn other(self) -> Formulation {
        match self {
            Formulation::Consistent => Formulation::PaperAsPrinted,
            Formulation::PaperAsPrinted => Formulation::Consistent,
        }
    }
}

/// Writes [`Formulation::name`], which [`FromStr`](std::str::FromStr) reads back.
impl std::fmt::Display for Formulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A battery: a point mass rigidly attached at (e, f) in the body's x–y plane through the CG.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Battery {
    /// Battery mass Mb, kg.
    pub mass_kg: f64,
    /// Longitudinal offset e from the body CG, m (forward positive).
    #[serde(default)]
    pub e_m: f64,
    /// Lateral offset f from the body CG, m (left positive).
    #[serde(default)]
    pub f_m: f64,
}

/// Parameters of the 7-DoF full car. Per-corner arrays are in the paper's corner order
/// `[FR, FL, RR, RL]` (docs/conventions.md#corners).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FullCar {
    /// Body mass without the battery, Mc, kg.
    pub body_mass_kg: f64,
    /// Body roll inertia about the body CG, Ixx, kg·m².
    pub roll_inertia_kg_m2: f64,
    /// Body pitch inertia about the body CG, Iyy, kg·m².
    pub pitch_inertia_kg_m2: f64,
    /// CG to front axle, a, m.
    pub a_m: f64,
    /// CG to rear axle, b, m.
    pub b_m: f64,
    /// CG to the right wheels, c, m.
    pub c_m: f64,
    /// CG to the left wheels, d, m.
    pub d_m: f64,
    /// CG height, m. It has no role in this vertical model and is carried for reports.
    #[serde(default)]
    pub cg_height_m: f64,
    /// Suspension spring stiffness per corner, N/m.
    pub spring_n_per_m: [f64; 4],
    /// Suspension damping per corner, N·s/m.
    pub damper_n_s_per_m: [f64; 4],
    /// Tyre vertical stiffness per corner, N/m.
    pub tyre_stiffness_n_per_m: [f64; 4],
    /// Tyre vertical damping per corner, N·s/m (0 unless given).
    #[serde(default)]
    pub tyre_damping_n_s_per_m: [f64; 4],
    /// Unsprung (wheel) mass per corner, kg.
    pub wheel_mass_kg: [f64; 4],
    /// The battery; its position (e, f) is usually set per study case.
    pub battery: Battery,
    /// Point masses carried rigidly by the body besides the battery (passengers, cargo).
    #[serde(default, rename = "payload", skip_serializing_if = "Vec::is_empty")]
    pub payloads: Vec<Payload>,
    /// The battery as a pack on elastic mounts (3 more DoFs); `None` for the rigid point mass.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub battery_mounts: Option<BatteryMounts>,
    /// A driver seat mass on a cushion (1 more DoF); `None` for none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seat: Option<Seat>,
}

/// The names of the pack's coordinates in the mounted-battery models, after the first 7.
pub const PACK_DOF_NAMES: [&str; 3] = ["pack_heave", "pack_roll", "pack_pitch"];

/// The name of the seat mass's coordinate, the last one, in the models with a seat.
pub const SEAT_DOF_NAME: &str = "seat";

/// The coordinate names of the 7-DoF car, in order; the other models append theirs
/// ([`FullCar::dof_names`]).
pub const DOF_NAMES: [&str; 7] = [
    "heave", "roll", "pitch", "wheel_fr", "wheel_fl", "wheel_rr", "wheel_rl",
];

impl FullCar {
    /// The embedded preset `paper-ev`: paper Table 2 (the rows labelled r1, r2 are the front
    /// corners), battery at the CG.
    pub fn paper_ev() -> Self {
        FullCar {
            body_mass_kg: 1500.0,
            roll_inertia_kg_m2: 733.5,
            pitch_inertia_kg_m2: 1806.0,
            a_m: 1.4,
            b_m: 1.7,
            c_m: 0.8,
            d_m: 0.8,
            cg_height_m: 1.5,
            spring_n_per_m: [25000.0, 25000.0, 24000.0, 24000.0],
            damper_n_s_per_m: [1800.0, 1800.0, 1600.0, 1600.0],
            tyre_stiffness_n_per_m: [180000.0; 4],
            tyre_damping_n_s_per_m: [0.0; 4],
            wheel_mass_kg: [45.0; 4],
            battery: Battery {
                mass_kg: 300.0,
                e_m: 0.0,
                f_m: 0.0,
            },
            payloads: Vec::new(),
            battery_mounts: None,
            seat: None,
        }
    }

    /// The embedded preset `paper-ev-mounted`: `paper-ev` with its battery a pack on four
    /// elastic mounts, with the illustrative values of [`BatteryMounts::illustrative`] (the
    /// pack's modes at about 15–25 Hz).
    pub fn paper_ev_mounted() -> Self {
        FullCar {
            battery_mounts: Some(BatteryMounts::illustrative()),
            ..FullCar::paper_ev()
        }
    }

    /// The names of the presets.
    pub const PRESETS: [&'static str; 2] = ["paper-ev", "paper-ev-mounted"];

    /// A preset by name.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] (`preset`) for a name that is not a preset; the message lists
    /// the presets.
    pub fn preset(name: &str) -> Result<Self> {
        match name {
            "paper-ev" => Ok(FullCar::paper_ev()),
            "paper-ev-mounted" => Ok(FullCar::paper_ev_mounted()),
            _ => Err(Error::invalid(
                "preset",
                format!(
                    "unknown vehicle preset `{name}`; the presets are: {}",
                    FullCar::PRESETS.join(", ")
                ),
            )),
        }
    }

    /// Number of DoFs: 7, plus 3 for a mounted battery, plus 1 for a seat.
    pub fn n_dofs(&self) -> usize {
        self.model_name().n_dofs()
    }

    /// Index of the pack's heave in `q` (roll and pitch follow), when the battery is mounted.
    pub fn pack_index(&self) -> Option<usize> {
        self.battery_mounts.as_ref().map(|_| 7)
    }

    /// Index of the seat mass in `q`, when there is a seat: the last coordinate.
    pub fn seat_index(&self) -> Option<usize> {
        self.seat.as_ref().map(|_| self.n_dofs() - 1)
    }

    /// The coordinate names, in order: [`DOF_NAMES`], then [`PACK_DOF_NAMES`] for a mounted
    /// battery, then [`SEAT_DOF_NAME`] for a seat.
    pub fn dof_names(&self) -> Vec<&'static str> {
        let mut names = DOF_NAMES.to_vec();
        if self.battery_mounts.is_some() {
            names.extend(PACK_DOF_NAMES);
        }
        if self.seat.is_some() {
            names.push(SEAT_DOF_NAME);
        }
        names
    }

    /// The same car with the battery moved to (e, f) (a mounted pack moves with its mounts).
    pub fn with_battery_at(&self, e_m: f64, f_m: f64) -> Self {
        let mut car = self.clone();
        car.battery.e_m = e_m;
        car.battery.f_m = f_m;
        car
    }

    /// Wheelbase L = a + b, m.
    pub fn wheelbase_m(&self) -> f64 {
        self.a_m + self.b_m
    }

    /// Track width B = c + d, m.
    pub fn track_width_m(&self) -> f64 {
        self.c_m + self.d_m
    }

    /// Position (x, y) of a corner.
    pub fn corner_position(&self, corner: Corner) -> (f64, f64) {
        corner.position(self.a_m, self.b_m, self.c_m, self.d_m)
    }

    /// Checks every parameter.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the key as written in a vehicle file when the body
    /// mass, an inertia, a dimension (a, b, c, d), a tyre stiffness or a wheel mass is not finite
    /// and positive; a spring, damper, tyre damping, the CG height or the battery mass is negative
    /// or not finite; or a battery coordinate is not finite.
    pub fn validate(&self) -> Result<()> {
        error::positive("body_mass_kg", self.body_mass_kg)?;
        error::positive("roll_inertia_kg_m2", self.roll_inertia_kg_m2)?;
        error::positive("pitch_inertia_kg_m2", self.pitch_inertia_kg_m2)?;
        for (key, v) in [
            ("a_m", self.a_m),
            ("b_m", self.b_m),
            ("c_m", self.c_m),
            ("d_m", self.d_m),
        ] {
            error::positive(key, v)?;
        }
        error::non_negative("cg_height_m", self.cg_height_m)?;
        let per_corner: [(&str, &[f64; 4], bool); 5] = [
            // A corner may lack a spring (a failure study); if the body is then not held in
            // every DoF, K is singular and the static solve says so.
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
        for (key, values, strictly) in per_corner {
            for (i, &v) in values.iter().enumerate() {
                let k = format!("{key}[{i}]");
                if strictly {
                    error::positive(&k, v)?;
                } else {
                    error::non_negative(&k, v)?;
                }
            }
        }
        error::non_negative("battery.mass_kg", self.battery.mass_kg)?;
        error::finite("battery.e_m", self.battery.e_m)?;
        error::finite("battery.f_m", self.battery.f_m)?;
        attachments::validate_payloads(&self.payloads)?;
        if let Some(pack) = &self.battery_mounts {
            error::positive("battery.mass_kg", self.battery.mass_kg)?;
            pack.validate()?;
        }
        if let Some(seat) = &self.seat {
            seat.validate()?;
        }
        Ok(())
    }

    /// Builds `M, C, K, F, W` (docs/conventions.md#model) in the chosen formulation.
    ///
    /// # Errors
    ///
    /// As [`FullCar::validate`], and as [`LinearModel::check`] for the matrices built.
    pub fn linear_model(&self, formulation: Formulation) -> Result<LinearModel> {
        self.validate()?;
        let Battery {
            mass_kg: mb,
            e_m: e,
            f_m: f,
        } = self.battery;
        let n = self.n_dofs();
        let mut mass = Matrix::zeros(n, n);
        let mut gravity_load = vec![0.0; n];
        if let (Some(pack), Some(p)) = (&self.battery_mounts, self.pack_index()) {
            // The pack is a body of its own: the car body carries Mc alone, and the pack's
            // weight acts on its own heave (docs/conventions.md#mounted-battery).
            mass[(0, 0)] = self.body_mass_kg;
            mass[(1, 1)] = self.roll_inertia_kg_m2;
            mass[(2, 2)] = self.pitch_inertia_kg_m2;
            mass[(p, p)] = mb;
            mass[(p + 1, p + 1)] = pack.roll_inertia_kg_m2;
            mass[(p + 2, p + 2)] = pack.pitch_inertia_kg_m2;
            gravity_load[0] = -self.body_mass_kg * GRAVITY;
            gravity_load[p] = -mb * GRAVITY;
        } else {
            mass[(0, 0)] = self.body_mass_kg + mb;
            mass[(1, 1)] = self.roll_inertia_kg_m2 + mb * f * f;
            mass[(2, 2)] = self.pitch_inertia_kg_m2 + mb * e * e;
            mass[(1, 2)] = -mb * e * f;
            mass[(2, 1)] = -mb * e * f;
            if formulation == Formulation::Consistent {
                // The battery's vertical displacement is z + f·φ − e·θ, so its kinetic energy
                // couples heave with roll and pitch (docs/conventions.md#inconsistencies, item 1).
                mass[(0, 1)] = mb * f;
                mass[(1, 0)] = mb * f;
                mass[(0, 2)] = -mb * e;
                mass[(2, 0)] = -mb * e;
            }
            // Gravity on the battery at (e, f): moment about +x is −Mb·g·f, about +y is +Mb·g·e
            // (a forward battery pitches the nose down, docs/conventions.md#inconsistencies,
            // item 2).
            gravity_load[0] = -(self.body_mass_kg + mb) * GRAVITY;
            gravity_load[1] = -mb * GRAVITY * f;
            gravity_load[2] = match formulation {
                Formulation::Consistent => mb * GRAVITY * e,
                Formulation::PaperAsPrinted => -mb * GRAVITY * e,
            };
        }
        // Each payload as the rigid battery is: m·t tᵀ on the body block and −m·g·t in W,
        // t = (1, y, −x), in the formulation's form (docs/conventions.md#payloads).
        for p in &self.payloads {
            let (m, x, y) = (p.mass_kg, p.x_m, p.y_m);
            mass[(0, 0)] += m;
            mass[(1, 1)] += m * y * y;
            mass[(2, 2)] += m * x * x;
            mass[(1, 2)] += -m * x * y;
            mass[(2, 1)] += -m * x * y;
            if formulation == Formulation::Consistent {
                mass[(0, 1)] += m * y;
                mass[(1, 0)] += m * y;
                mass[(0, 2)] += -m * x;
                mass[(2, 0)] += -m * x;
            }
            gravity_load[0] += -m * GRAVITY;
            gravity_load[1] += -m * GRAVITY * y;
            gravity_load[2] += match formulation {
                Formulation::Consistent => m * GRAVITY * x,
                Formulation::PaperAsPrinted => -m * GRAVITY * x,
            };
        }
        for i in 0..4 {
            mass[(3 + i, 3 + i)] = self.wheel_mass_kg[i];
            gravity_load[3 + i] = -self.wheel_mass_kg[i] * GRAVITY;
        }

        let mut stiffness = self.assemble(n, &self.spring_n_per_m, &self.tyre_stiffness_n_per_m);
        let mut damping = self.assemble(n, &self.damper_n_s_per_m, &self.tyre_damping_n_s_per_m);
        // Mounts and the seat cushion: k·v vᵀ and c·v vᵀ, v the element's deflection row.
        let mut element = |v: &[f64], k: f64, c: f64| {
            for r in 0..n {
                if v[r] == 0.0 {
                    continue;
                }
                for col in 0..n {
                    stiffness[(r, col)] += k * v[r] * v[col];
                    damping[(r, col)] += c * v[r] * v[col];
                }
            }
        };
        if let Some(pack) = &self.battery_mounts {
            for m in &pack.mounts {
                element(
                    &self.mount_deflection_row(m),
                    m.stiffness_n_per_m,
                    m.damping_n_s_per_m,
                );
            }
        }
        if let (Some(seat), Some(s)) = (&self.seat, self.seat_index()) {
            element(
                &self.seat_deflection_row(),
                seat.stiffness_n_per_m,
                seat.damping_n_s_per_m,
            );
            mass[(s, s)] = seat.mass_kg;
            gravity_load[s] = -seat.mass_kg * GRAVITY;
        }
        let mut input_stiffness = Matrix::zeros(n, 4);
        let mut input_damping = Matrix::zeros(n, 4);
        for i in 0..4 {
            input_stiffness[(3 + i, i)] = self.tyre_stiffness_n_per_m[i];
            input_damping[(3 + i, i)] = self.tyre_damping_n_s_per_m[i];
        }

        let dofs = self
            .dof_names()
            .iter()
            .map(|name| Dof {
                name: (*name).into(),
                kind: if matches!(*name, "roll" | "pitch" | "pack_roll" | "pack_pitch") {
                    DofKind::Rotation
                } else {
                    DofKind::Translation
                },
            })
            .collect();
        let inputs = Corner::ALL
            .iter()
            .map(|&corner| RoadInput {
                name: format!("u_{}", corner.tag()),
                track: corner.track(),
                x_m: self.corner_position(corner).0,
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

    /// The deflection of mount `m` as a row over `q` (extension positive):
    /// `s = t_bᵀ q_pack − t_cᵀ q_body` with `t_b = (1, y, −x)` and
    /// `t_c = (1, f + y, −(e + x))` (docs/conventions.md#mounted-battery). All zeros when the
    /// battery is not mounted.
    pub fn mount_deflection_row(&self, m: &attachments::Mount) -> Vec<f64> {
        let mut v = vec![0.0; self.n_dofs()];
        if let Some(p) = self.pack_index() {
            let tb = body_point_row(m.x_m, m.y_m);
            let tc = body_point_row(self.battery.e_m + m.x_m, self.battery.f_m + m.y_m);
            for r in 0..3 {
                v[p + r] = tb[r];
                v[r] = -tc[r];
            }
        }
        v
    }

    /// The seat cushion's deflection as a row over `q`, `z_s − t_sᵀ q_body` (extension
    /// positive); all zeros without a seat.
    pub fn seat_deflection_row(&self) -> Vec<f64> {
        let mut v = vec![0.0; self.n_dofs()];
        if let (Some(seat), Some(s)) = (&self.seat, self.seat_index()) {
            let t = body_point_row(seat.x_m, seat.y_m);
            v[s] = 1.0;
            for r in 0..3 {
                v[r] = -t[r];
            }
        }
        v
    }

    /// `K` or `C` from suspension elements `s` and tyre elements `t`:
    /// `[body,body] = Σ s_i t_i t_iᵀ`, `[body, wheel i] = −s_i t_i`, `[wheel i, wheel i] = s_i + t_i`.
    fn assemble(&self, n: usize, s: &[f64; 4], t: &[f64; 4]) -> Matrix {
        let mut k = Matrix::zeros(n, n);
        for corner in Corner::ALL {
            let i = corner.index();
            let (x, y) = self.corner_position(corner);
            let ti = body_point_row(x, y);
            for r in 0..3 {
                for c in 0..3 {
                    k[(r, c)] += s[i] * ti[r] * ti[c];
                }
                k[(r, 3 + i)] = -s[i] * ti[r];
                k[(3 + i, r)] = -s[i] * ti[r];
            }
            k[(3 + i, 3 + i)] = s[i] + t[i];
        }
        k
    }
}

/// Standard response quantities of the full car (docs/conventions.md#frf; names, units and signs in
/// docs/quantities.md), each an [`OutputRow`] with a stable name that carries its unit
/// (`battery_acc_m_s2`, `tyre_force_fl_n`, ...).
pub mod outputs {
    use super::*;

    /// A named point on the body whose vertical motion is reported.
    #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
    #[serde(
        expecting = "a body point: a `[[points]]` table with `name`, `x_m` and `y_m`",
        deny_unknown_fields
    )]
    pub struct BodyPoint {
        /// Name used in quantity names (`seat` → `seat_acc_m_s2`).
        pub name: String,
        /// Longitudinal position from the body CG, m (forward positive).
        pub x_m: f64,
        /// Lateral position from the body CG, m (left positive).
        pub y_m: f64,
    }

    /// The default driver seat point: 0.1 m ahead of the CG, 0.37 m left of the centre line
    /// (a left-hand-drive car). An assumption, not from the paper; set your own in a study file.
    pub fn default_seat() -> BodyPoint {
        BodyPoint {
            name: "seat".into(),
            x_m: 0.1,
            y_m: 0.37,
        }
    }

    fn dof_row(i: usize, name: String, unit: Unit, order: usize, kind: QuantityKind) -> OutputRow {
        let mut row = OutputRow::displacement(name, unit, vec![0.0; 7], 4);
        row.kind = kind;
        match order {
            0 => row.dq[i] = 1.0,
            1 => row.dv[i] = 1.0,
            _ => row.da[i] = 1.0,
        }
        row
    }

    /// Heave, roll and pitch displacement: the paper's outputs, selection `[I₃ 0]`.
    pub fn body_displacements() -> Vec<OutputRow> {
        BodyDof::ALL
            .iter()
            .map(|&dof| {
                let unit = dof.unit();
                let name = format!("{}_{}", dof.name(), unit.name_suffix());
                dof_row(
                    dof.index(),
                    name,
                    unit,
                    0,
                    QuantityKind::Body { dof, order: 0 },
                )
            })
            .collect()
    }

    /// Heave, roll, pitch velocity and acceleration.
    pub fn body_rates() -> Vec<OutputRow> {
        let mut rows = Vec::new();
        for order in [1u32, 2] {
            let suffix = if order == 1 { "vel" } else { "acc" };
            for dof in BodyDof::ALL {
                let unit = dof.unit().derivative(order).unwrap_or(Unit::One);
                let name = format!("{}_{suffix}_{}", dof.name(), unit.name_suffix());
                let kind = QuantityKind::Body { dof, order };
                rows.push(dof_row(dof.index(), name, unit, order as usize, kind));
            }
        }
        rows
    }

    /// Vertical displacement of the body point (x, y): `z + y·φ − x·θ`.
    pub fn body_point(name: &str, x: f64, y: f64) -> OutputRow {
        let t = body_point_row(x, y);
        let mut dq = vec![0.0; 7];
        dq[..3].copy_from_slice(&t);
        let mut row = OutputRow::displacement(format!("{name}_m"), Unit::Metre, dq, 4);
        row.kind = QuantityKind::BodyPoint {
            point: name.to_string(),
            order: 0,
        };
        row
    }

    /// Vertical displacement, velocity and acceleration of a body point.
    pub fn body_point_motion(p: &BodyPoint) -> Vec<OutputRow> {
        let d = body_point(&p.name, p.x_m, p.y_m);
        let mut v = d.clone();
        v.name = format!("{}_vel_m_s", p.name);
        v.unit = Unit::MetrePerSecond;
        v.kind = QuantityKind::BodyPoint {
            point: p.name.clone(),
            order: 1,
        };
        v.dv = std::mem::take(&mut v.dq);
        v.dq = vec![0.0; 7];
        let mut a = d.clone();
        a.name = format!("{}_acc_m_s2", p.name);
        a.unit = Unit::MetrePerSecond2;
        a.kind = QuantityKind::BodyPoint {
            point: p.name.clone(),
            order: 2,
        };
        a.da = std::mem::take(&mut a.dq);
        a.dq = vec![0.0; 7];
        vec![d, v, a]
    }

    /// Suspension deflection (travel) at a corner, `t_i·[z, φ, θ] − z_i`: positive when the
    /// body side moves up relative to the wheel (extension).
    pub fn suspension_deflection(car: &FullCar, corner: Corner) -> OutputRow {
        let (x, y) = car.corner_position(corner);
        let t = body_point_row(x, y);
        let mut dq = vec![0.0; 7];
        dq[..3].copy_from_slice(&t);
        dq[3 + corner.index()] = -1.0;
        let name = format!("suspension_travel_{}_m", corner.tag());
        let mut row = OutputRow::displacement(name, Unit::Metre, dq, 4);
        row.kind = QuantityKind::SuspensionTravel(corner);
        row
    }

    /// Tyre deflection at a corner, `z_i − u_i` (negative when the tyre is compressed further).
    pub fn tyre_deflection(corner: Corner) -> OutputRow {
        let i = corner.index();
        let mut row = OutputRow::displacement(
            format!("tyre_deflection_{}_m", corner.tag()),
            Unit::Metre,
            vec![0.0; 7],
            4,
        );
        row.kind = QuantityKind::TyreDeflection(corner);
        row.dq[3 + i] = 1.0;
        row.du[i] = -1.0;
        row
    }

    /// Dynamic tyre force at a corner, `kt_i·(u_i − z_i) + ct_i·(u̇_i − ż_i)`, N (compression positive).
    pub fn tyre_force(car: &FullCar, corner: Corner) -> OutputRow {
        let i = corner.index();
        let kt = car.tyre_stiffness_n_per_m[i];
        let mut dq = vec![0.0; 7];
        dq[3 + i] = -kt;
        let mut dv = vec![0.0; 7];
        dv[3 + i] = -car.tyre_damping_n_s_per_m[i];
        let mut du = vec![0.0; 4];
        du[i] = kt;
        let mut du_dot = vec![0.0; 4];
        du_dot[i] = car.tyre_damping_n_s_per_m[i];
        OutputRow {
            name: format!("tyre_force_{}_n", corner.tag()),
            unit: Unit::Newton,
            kind: QuantityKind::TyreForce(corner),
            dq,
            dv,
            da: vec![0.0; 7],
            du,
            du_dot,
        }
    }

    /// Dynamic tyre force divided by the static tyre load (dimensionless); −1 is lift-off.
    pub fn tyre_load_ratio(car: &FullCar, corner: Corner, static_load_n: f64) -> OutputRow {
        let mut row = tyre_force(car, corner);
        let s = 1.0 / static_load_n;
        for v in row
            .dq
            .iter_mut()
            .chain(row.dv.iter_mut())
            .chain(row.du.iter_mut())
            .chain(row.du_dot.iter_mut())
        {
            *v *= s;
        }
        row.name = format!("tyre_load_ratio_{}", corner.tag());
        row.unit = Unit::One;
        row.kind = QuantityKind::TyreLoadRatio(corner);
        row
    }

    /// Wheel hop displacement and acceleration at a corner.
    pub fn wheel_motion(corner: Corner) -> Vec<OutputRow> {
        let i = 3 + corner.index();
        let kind = |order| QuantityKind::Wheel { corner, order };
        vec![
            dof_row(
                i,
                format!("wheel_{}_m", corner.tag()),
                Unit::Metre,
                0,
                kind(0),
            ),
            dof_row(
                i,
                format!("wheel_acc_{}_m_s2", corner.tag()),
                Unit::MetrePerSecond2,
                2,
                kind(2),
            ),
        ]
    }

    /// The catalogue quantities called `names`, in the order given: what a front end that takes
    /// quantity names (a Python `outputs=[...]` list) hands to the engines.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] with key `outputs[i]` for a name that is not in
    /// [`catalogue`]`(car, static_q, points)`, listing the known names; `outputs` when
    /// `static_q` does not hold one value per DoF of the car ([`FullCar::n_dofs`]).
    pub fn select(
        car: &FullCar,
        static_q: &[f64],
        points: &[BodyPoint],
        names: &[&str],
    ) -> Result<Vec<OutputRow>> {
        if static_q.len() != car.n_dofs() {
            return Err(Error::invalid(
                "outputs",
                format!(
                    "the static equilibrium has {} values, the {} model {} DoFs",
                    static_q.len(),
                    car.model_name(),
                    car.n_dofs()
                ),
            ));
        }
        let all = catalogue(car, static_q, points);
        names
            .iter()
            .enumerate()
            .map(|(i, &name)| {
                all.iter().find(|q| q.name == name).cloned().ok_or_else(|| {
                    let known: Vec<&str> = all.iter().map(|q| q.name.as_str()).collect();
                    Error::invalid(
                        format!("outputs[{i}]"),
                        format!("unknown quantity `{name}`; known: {}", known.join(", ")),
                    )
                })
            })
            .collect()
    }

    /// Every standard quantity of the car with its battery where it is, in a stable order: body
    /// motion, the body points (the battery CG first, then `points`), and per corner suspension
    /// travel, tyre deflection, tyre force, load ratio and wheel motion; then, for a mounted
    /// battery, the pack's motion, its corners' accelerations and each mount's deflection and
    /// force ([`pack_quantities`]); for a seat, the seat mass's motion and the cushion's
    /// deflection and force ([`seat_quantities`]). Every row spans the car's
    /// [`FullCar::n_dofs`]. `static_q` is the static equilibrium (for the static tyre loads).
    ///
    /// # Panics
    ///
    /// When `static_q` has fewer than the 7 values of the full car's first DoFs.
    pub fn catalogue(car: &FullCar, static_q: &[f64], points: &[BodyPoint]) -> Vec<OutputRow> {
        let mut rows = body_displacements();
        rows.extend(body_rates());
        let battery = BodyPoint {
            name: "battery".into(),
            x_m: car.battery.e_m,
            y_m: car.battery.f_m,
        };
        for p in std::iter::once(&battery).chain(points) {
            rows.extend(body_point_motion(p));
        }
        for c in Corner::ALL {
            rows.push(suspension_deflection(car, c));
        }
        for c in Corner::ALL {
            rows.push(tyre_deflection(c));
        }
        for c in Corner::ALL {
            rows.push(tyre_force(car, c));
        }
        for c in Corner::ALL {
            let i = c.index();
            let load = -car.tyre_stiffness_n_per_m[i] * static_q[3 + i];
            rows.push(tyre_load_ratio(car, c, load));
        }
        for c in Corner::ALL {
            rows.extend(wheel_motion(c));
        }
        let n = car.n_dofs();
        let mut rows: Vec<OutputRow> = rows.into_iter().map(|r| r.padded(n)).collect();
        rows.extend(pack_quantities(car));
        rows.extend(seat_quantities(car));
        rows
    }

    /// A row over the car's DoFs reading `coef` at each `(DoF, coefficient)` of `at`, at time
    /// derivative `order`.
    fn row_over(
        car: &FullCar,
        name: String,
        unit: Unit,
        kind: QuantityKind,
        order: usize,
        at: &[(usize, f64)],
    ) -> OutputRow {
        let mut row = OutputRow::displacement(name, unit, vec![0.0; car.n_dofs()], 4);
        row.kind = kind;
        for &(i, c) in at {
            match order {
                0 => row.dq[i] += c,
                1 => row.dv[i] += c,
                _ => row.da[i] += c,
            }
        }
        row
    }

    /// The mounted pack's quantities (none when the battery is rigid), every row over the car's
    /// DoFs:
    /// - `pack_m`, `pack_vel_m_s`, `pack_acc_m_s2`: the pack CG's vertical motion z_b;
    /// - `pack_roll_rad`, `pack_roll_acc_rad_s2`, `pack_pitch_rad`, `pack_pitch_acc_rad_s2`;
    /// - `pack_corner_acc_<fr|fl|rr|rl>_m_s2`: the vertical acceleration of the pack's corners
    ///   (±length/2, ±width/2) in the pack frame, `z̈_b + y·φ̈_b − x·θ̈_b`;
    /// - `mount_deflection_<name>_m`: `s_j`, extension positive;
    /// - `mount_force_<name>_n`: `k_j s_j + c_j ṡ_j`, the dynamic force in the mount, tension
    ///   positive (it pulls the pack down and the body up).
    pub fn pack_quantities(car: &FullCar) -> Vec<OutputRow> {
        let (Some(pack), Some(p)) = (&car.battery_mounts, car.pack_index()) else {
            return Vec::new();
        };
        let mut rows = Vec::new();
        let pack_kind = |dof: BodyDof, order: u32| QuantityKind::Pack { dof, order };
        for (order, suffix) in [(0usize, ""), (1, "_vel"), (2, "_acc")] {
            let unit = Unit::Metre.derivative(order as u32).unwrap_or(Unit::One);
            rows.push(row_over(
                car,
                format!("pack{suffix}_{}", unit.name_suffix()),
                unit,
                pack_kind(BodyDof::Heave, order as u32),
                order,
                &[(p, 1.0)],
            ));
        }
        for (k, dof) in [(1usize, BodyDof::Roll), (2, BodyDof::Pitch)] {
            for (order, suffix) in [(0usize, ""), (2, "_acc")] {
                let unit = Unit::Radian.derivative(order as u32).unwrap_or(Unit::One);
                rows.push(row_over(
                    car,
                    format!("pack_{}{suffix}_{}", dof.name(), unit.name_suffix()),
                    unit,
                    pack_kind(dof, order as u32),
                    order,
                    &[(p + k, 1.0)],
                ));
            }
        }
        for (name, (x, y)) in pack.corners() {
            rows.push(row_over(
                car,
                format!("pack_corner_acc_{name}_m_s2"),
                Unit::MetrePerSecond2,
                QuantityKind::PackPoint {
                    point: name.to_string(),
                    order: 2,
                },
                2,
                &[(p, 1.0), (p + 1, y), (p + 2, -x)],
            ));
        }
        for m in &pack.mounts {
            let s = car.mount_deflection_row(m);
            let mut d = OutputRow::displacement(
                format!("mount_deflection_{}_m", m.name),
                Unit::Metre,
                s.clone(),
                4,
            );
            d.kind = QuantityKind::MountDeflection(m.name.clone());
            let mut f = OutputRow::displacement(
                format!("mount_force_{}_n", m.name),
                Unit::Newton,
                s.iter().map(|v| m.stiffness_n_per_m * v).collect(),
                4,
            );
            f.dv = s.iter().map(|v| m.damping_n_s_per_m * v).collect();
            f.kind = QuantityKind::MountForce(m.name.clone());
            rows.push(d);
            rows.push(f);
        }
        rows
    }

    /// The seat's quantities (none without a seat), every row over the car's DoFs:
    /// `seat_mass_m`, `seat_mass_vel_m_s`, `seat_mass_acc_m_s2` (the seat mass's vertical
    /// motion: what the occupant feels, and the seat-surface z axis of the comfort evaluation),
    /// `seat_cushion_deflection_m` (`z_s − t_sᵀ q_body`, extension positive) and
    /// `seat_cushion_force_n` (`k_s s + c_s ṡ`, tension positive).
    pub fn seat_quantities(car: &FullCar) -> Vec<OutputRow> {
        let (Some(seat), Some(s)) = (&car.seat, car.seat_index()) else {
            return Vec::new();
        };
        let mut rows = Vec::new();
        for (order, suffix) in [(0usize, ""), (1, "_vel"), (2, "_acc")] {
            let unit = Unit::Metre.derivative(order as u32).unwrap_or(Unit::One);
            rows.push(row_over(
                car,
                format!("seat_mass{suffix}_{}", unit.name_suffix()),
                unit,
                QuantityKind::SeatMass {
                    order: order as u32,
                },
                order,
                &[(s, 1.0)],
            ));
        }
        let v = car.seat_deflection_row();
        let mut d = OutputRow::displacement("seat_cushion_deflection_m", Unit::Metre, v.clone(), 4);
        d.kind = QuantityKind::SeatCushionDeflection;
        let mut f = OutputRow::displacement(
            "seat_cushion_force_n",
            Unit::Newton,
            v.iter().map(|x| seat.stiffness_n_per_m * x).collect(),
            4,
        );
        f.dv = v.iter().map(|x| seat.damping_n_s_per_m * x).collect();
        f.kind = QuantityKind::SeatCushionForce;
        rows.push(d);
        rows.push(f);
        rows
    }

    /// The seat-surface vertical acceleration of the comfort evaluation (ISO 2631-1, Wk): the
    /// seat mass's acceleration `seat_mass_acc_m_s2` when the car has a seat, else the floor
    /// point `point`'s, as a row over the car's DoFs.
    pub fn seat_surface_acceleration(car: &FullCar, point: &BodyPoint) -> OutputRow {
        match seat_quantities(car).into_iter().nth(2) {
            Some(row) => row,
            None => body_point_motion(point).swap_remove(2).padded(car.n_dofs()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::outputs::{self, select};
    use super::*;

    #[test]
    fn select_returns_the_named_rows_in_the_order_asked_and_names_an_unknown_one() {
        let car = FullCar::paper_ev().with_battery_at(0.3, -0.2);
        let q = [0.0; 7];
        let points = [outputs::default_seat()];
        let rows = select(
            &car,
            &q,
            &points,
            &["pitch_rad", "seat_acc_m_s2", "heave_m"],
        )
        .unwrap();
        let names: Vec<&str> = rows.iter().map(|r| r.name.as_str()).collect();
        assert_eq!(names, ["pitch_rad", "seat_acc_m_s2", "heave_m"]);
        // Pitch is the third DoF; the seat's acceleration reads z̈ + y·φ̈ − x·θ̈.
        assert_eq!(rows[0].dq, [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(&rows[1].da[..3], &[1.0, 0.37, -0.1]);
        let e = select(&car, &q, &points, &["heave_m", "nope"]).unwrap_err();
        assert_eq!(e.key(), Some("outputs[1]"));
        assert!(e.to_string().contains("unknown quantity `nope`"));
        assert_eq!(
            select(&car, &q[..3], &points, &["heave_m"])
                .unwrap_err()
                .key(),
            Some("outputs")
        );
    }
}
