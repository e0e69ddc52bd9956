//! What the full car carries besides its rigid battery (docs/conventions.md#payloads,
//! #mounted-battery, #seat): payload point masses on the body, the battery pack on elastic
//! mounts (3 more DoFs) and a driver seat mass on a cushion (1 more DoF).
//!
//! Each is an option of [`FullCar`](super::FullCar), so every engine that takes a
//! [`LinearModel`](super::LinearModel) runs on each member of the family.
//!
//! - A payload of mass m at body point (x, y) moves with `tᵀ[z, φ, θ]`, `t = (1, y, −x)`: it adds
//!   `m·t tᵀ` to the body block of M and `−m·g·t` to W (in the `paper-as-printed` formulation,
//!   as the paper's battery: without the heave couplings and with the printed pitch-load sign).
//! - The mounted pack has its own heave, roll and pitch `(z_b, φ_b, θ_b)` about its CG at the
//!   battery position (e, f). Mount j at pack-frame point (x_j, y_j), body point
//!   (e + x_j, f + y_j), deflects by `s_j = t_jᵇᵀ q_pack − t_jᶜᵀ q_body` (extension positive),
//!   with `t_jᵇ = (1, y_j, −x_j)` and `t_jᶜ = (1, f + y_j, −(e + x_j))`; K and C gain
//!   `k_j·v_j v_jᵀ` and `c_j·v_j v_jᵀ` with `v_j = [t_jᵇ on the pack; −t_jᶜ on the body]`.
//! - The seat mass z_s sits on a cushion (spring k_s, damper c_s) at body point (x_s, y_s): its
//!   deflection is `z_s − t_sᵀ q_body`.

use crate::error::{self, Error, Result};

/// A named point mass carried rigidly by the body: a passenger, cargo, a second battery.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "a payload: a `[[vehicle.payload]]` table with `name`, `mass_kg`, `x_m` and `y_m`",
    deny_unknown_fields
)]
pub struct Payload {
    /// Name (letters, digits, underscores), for reports.
    pub name: String,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Longitudinal position from the body CG, m (forward positive).
    pub x_m: f64,
    /// Lateral position from the body CG, m (left positive).
    pub y_m: f64,
}

/// One elastic battery mount: a vertical spring and damper between a pack-frame point and the
/// body point beneath it.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(
    expecting = "a battery mount: a `[[vehicle.battery.mounts]]` table with `name`, `x_m`, `y_m`, \
                 `stiffness_n_per_m` and `damping_n_s_per_m`",
    deny_unknown_fields
)]
pub struct Mount {
    /// Name (letters, digits, underscores), used in quantity names (`mount_force_fr_n`).
    pub name: String,
    /// Longitudinal position in the pack frame, from the pack CG, m (forward positive).
    pub x_m: f64,
    /// Lateral position in the pack frame, from the pack CG, m (left positive).
    pub y_m: f64,
    /// Vertical stiffness, N/m.
    pub stiffness_n_per_m: f64,
    /// Vertical damping, N·s/m.
    #[serde(default)]
    pub damping_n_s_per_m: f64,
}

/// The battery as a rigid pack on elastic mounts: its mass and CG position are the car's
/// [`Battery`](super::Battery) (mass, e, f); this adds the pack's own inertias, its footprint
/// (for the corner accelerations) and the mounts.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatteryMounts {
    /// Pack roll inertia about its own CG, I_bx, kg·m².
    pub roll_inertia_kg_m2: f64,
    /// Pack pitch inertia about its own CG, I_by, kg·m².
    pub pitch_inertia_kg_m2: f64,
    /// Pack length (x), m: its corners are at x = ±length/2 in the pack frame.
    pub length_m: f64,
    /// Pack width (y), m: its corners are at y = ±width/2 in the pack frame.
    pub width_m: f64,
    /// The mounts (at least 3, not all on one line).
    pub mounts: Vec<Mount>,
}

/// A driver seat: a mass (the seat and the part of the occupant it carries) on a cushion spring
/// and damper at a body point.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Seat {
    /// Seat mass, kg.
    pub mass_kg: f64,
    /// Cushion stiffness, N/m.
    pub stiffness_n_per_m: f64,
    /// Cushion damping, N·s/m.
    pub damping_n_s_per_m: f64,
    /// Longitudinal position of the seat's attachment from the body CG, m (forward positive).
    pub x_m: f64,
    /// Lateral position of the seat's attachment from the body CG, m (left positive).
    pub y_m: f64,
}

impl Seat {
    /// The illustrative driver seat of the `full-car-seat` model when no `[vehicle.seat]` is
    /// given: 60 kg on a cushion tuned to about 4.5 Hz with a damping ratio of about 0.35
    /// (`k = m·(2π·4.5)²`, `c = 2·0.35·√(k·m)`, rounded), at the default seat point
    /// (0.1 m ahead, 0.37 m left of the CG). Not measured values: set your own.
    pub fn illustrative() -> Self {
        Seat {
            mass_kg: 60.0,
            stiffness_n_per_m: 48_000.0,
            damping_n_s_per_m: 1_200.0,
            x_m: 0.1,
            y_m: 0.37,
        }
    }
}

impl BatteryMounts {
    /// The illustrative pack of `paper-ev-mounted`, for the paper's 300 kg battery: a
    /// 1.8 m × 1.3 m × 0.15 m uniform slab (`I_bx = m(w² + h²)/12 ≈ 43 kg·m²`,
    /// `I_by = m(l² + h²)/12 ≈ 82 kg·m²`) on four mounts at (±0.7, ±0.5) m in the pack frame,
    /// each 7.6·10⁵ N/m and 1500 N·s/m. The stiffness is chosen for a pack heave frequency of
    /// about 16 Hz on a fixed body (`4k = Mb·(2π·16)²`), which puts roll and pitch near 21 Hz and
    /// the heave damping ratio near 0.1; on the car the three pack modes lie within 15–25 Hz.
    /// These are not measured values: they illustrate a plausible elastomer mounting.
    pub fn illustrative() -> Self {
        let mount = |name: &str, x: f64, y: f64| Mount {
            name: name.into(),
            x_m: x,
            y_m: y,
            stiffness_n_per_m: 7.6e5,
            damping_n_s_per_m: 1500.0,
        };
        BatteryMounts {
            roll_inertia_kg_m2: 43.0,
            pitch_inertia_kg_m2: 82.0,
            length_m: 1.8,
            width_m: 1.3,
            mounts: vec![
                mount("fr", 0.7, -0.5),
                mount("fl", 0.7, 0.5),
                mount("rr", -0.7, -0.5),
                mount("rl", -0.7, 0.5),
            ],
        }
    }

    /// The pack's corners in the pack frame, named as the car's corners:
    /// `[("fr", (l/2, −w/2)), ("fl", (l/2, w/2)), ("rr", (−l/2, −w/2)), ("rl", (−l/2, w/2))]`.
    pub fn corners(&self) -> [(&'static str, (f64, f64)); 4] {
        let (x, y) = (0.5 * self.length_m, 0.5 * self.width_m);
        [
            ("fr", (x, -y)),
            ("fl", (x, y)),
            ("rr", (-x, -y)),
            ("rl", (-x, y)),
        ]
    }

    /// Checks the pack: inertias and dimensions finite and positive, at least three mounts
    /// with finite positions, positive stiffness and non-negative damping, unique names, not
    /// all on one line. Keys as in a vehicle file (`battery.mounts[2].stiffness_n_per_m`).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the first value at fault.
    pub fn validate(&self) -> Result<()> {
        error::positive("battery.roll_inertia_kg_m2", self.roll_inertia_kg_m2)?;
        error::positive("battery.pitch_inertia_kg_m2", self.pitch_inertia_kg_m2)?;
        error::positive("battery.length_m", self.length_m)?;
        error::positive("battery.width_m", self.width_m)?;
        if self.mounts.len() < 3 {
            return Err(Error::invalid(
                "battery.mounts",
                format!(
                    "the pack needs at least 3 mounts to be held in heave, roll and pitch, got {}",
                    self.mounts.len()
                ),
            ));
        }
        for (j, m) in self.mounts.iter().enumerate() {
            let key = |k: &str| format!("battery.mounts[{j}].{k}");
            name_ok(&key("name"), &m.name)?;
            error::finite(&key("x_m"), m.x_m)?;
            error::finite(&key("y_m"), m.y_m)?;
            error::positive(&key("stiffness_n_per_m"), m.stiffness_n_per_m)?;
            error::non_negative(&key("damping_n_s_per_m"), m.damping_n_s_per_m)?;
        }
        unique(
            "battery.mounts",
            "mount",
            self.mounts.iter().map(|m| m.name.as_str()),
        )?;
        // Not all on one line: some triangle of mount points has an area.
        let p: Vec<(f64, f64)> = self.mounts.iter().map(|m| (m.x_m, m.y_m)).collect();
        let (mut size, mut area) = (0.0_f64, 0.0_f64);
        for a in &p {
            for b in &p {
                size = size.max((a.0 - b.0).hypot(a.1 - b.1));
                for c in &p {
                    let twice = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
                    area = area.max(twice.abs());
                }
            }
        }
        if area <= 1e-9 * size * size {
            return Err(Error::invalid(
                "battery.mounts",
                "the mounts lie on one line, so they do not hold the pack in roll or pitch; \
                 place at least three off one line",
            ));
        }
        Ok(())
    }
}

/// Checks a payload list: names, finite positions, non-negative masses, unique names.
pub(crate) fn validate_payloads(payloads: &[Payload]) -> Result<()> {
    for (i, p) in payloads.iter().enumerate() {
        let key = |k: &str| format!("payload[{i}].{k}");
        name_ok(&key("name"), &p.name)?;
        error::non_negative(&key("mass_kg"), p.mass_kg)?;
        error::finite(&key("x_m"), p.x_m)?;
        error::finite(&key("y_m"), p.y_m)?;
    }
    unique(
        "payload",
        "payload",
        payloads.iter().map(|p| p.name.as_str()),
    )
}

impl Seat {
    /// Checks the seat: positive mass and stiffness, non-negative damping, a finite point.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] with the key as in a vehicle file (`seat.mass_kg`).
    pub fn validate(&self) -> Result<()> {
        error::positive("seat.mass_kg", self.mass_kg)?;
        error::positive("seat.stiffness_n_per_m", self.stiffness_n_per_m)?;
        error::non_negative("seat.damping_n_s_per_m", self.damping_n_s_per_m)?;
        error::finite("seat.x_m", self.x_m)?;
        error::finite("seat.y_m", self.y_m)?;
        Ok(())
    }
}

/// A name that goes into quantity names: letters, digits, underscores.
fn name_ok(key: &str, name: &str) -> Result<()> {
    let ok = !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if ok {
        Ok(())
    } else {
        Err(Error::invalid(
            key,
            format!(
                "`{}` is not a usable name: use letters, digits or underscores",
                name.escape_debug()
            ),
        ))
    }
}

/// Refuses a name given twice in the list `key`, naming the second.
fn unique<'a>(key: &str, what: &str, names: impl Iterator<Item = &'a str>) -> Result<()> {
    let mut seen = std::collections::HashMap::new();
    for (i, name) in names.enumerate() {
        if let Some(first) = seen.insert(name, i) {
            return Err(Error::invalid(
                format!("{key}[{i}].name"),
                format!("duplicate {what} name `{name}`: {key}[{first}] has it too"),
            ));
        }
    }
    Ok(())
}
