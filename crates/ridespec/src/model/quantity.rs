//! What a response quantity is: its SI unit and what it measures.
//!
//! Every [`OutputRow`](super::OutputRow) carries a [`Unit`] and a [`QuantityKind`], so that code
//! downstream asks "is this an acceleration?" or "which corner's tyre force is this?" of the type,
//! not of the quantity's name or unit string.

use crate::conventions::Corner;

/// The SI unit of a response quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Unit {
    /// m
    Metre,
    /// rad
    Radian,
    /// m/s
    MetrePerSecond,
    /// rad/s
    RadianPerSecond,
    /// m/s²
    MetrePerSecond2,
    /// rad/s²
    RadianPerSecond2,
    /// N
    Newton,
    /// 1 (a ratio)
    One,
}

impl Unit {
    /// The unit as written in tables and figures (`m/s²`).
    pub fn symbol(self) -> &'static str {
        match self {
            Unit::Metre => "m",
            Unit::Radian => "rad",
            Unit::MetrePerSecond => "m/s",
            Unit::RadianPerSecond => "rad/s",
            Unit::MetrePerSecond2 => "m/s²",
            Unit::RadianPerSecond2 => "rad/s²",
            Unit::Newton => "N",
            Unit::One => "1",
        }
    }

    /// The unit as it ends a file column name (`m_s2` in `battery_acc_m_s2`; empty for a ratio).
    pub fn name_suffix(self) -> &'static str {
        match self {
            Unit::Metre => "m",
            Unit::Radian => "rad",
            Unit::MetrePerSecond => "m_s",
            Unit::RadianPerSecond => "rad_s",
            Unit::MetrePerSecond2 => "m_s2",
            Unit::RadianPerSecond2 => "rad_s2",
            Unit::Newton => "n",
            Unit::One => "",
        }
    }

    /// The unit of the quantity's PSD as it ends a file column name, before `_per_hz`
    /// (`m2_s4` for m/s², giving `battery_acc_m2_s4_per_hz`; empty for a ratio).
    pub fn psd_suffix(self) -> &'static str {
        match self {
            Unit::Metre => "m2",
            Unit::Radian => "rad2",
            Unit::MetrePerSecond => "m2_s2",
            Unit::RadianPerSecond => "rad2_s2",
            Unit::MetrePerSecond2 => "m2_s4",
            Unit::RadianPerSecond2 => "rad2_s4",
            Unit::Newton => "n2",
            Unit::One => "",
        }
    }

    /// A quantity name without this unit's suffix: `heave_m` → `heave`, `battery_acc_m_s2` →
    /// `battery_acc`; a name that does not end in the suffix is returned whole.
    pub fn strip_from(self, name: &str) -> &str {
        let suffix = self.name_suffix();
        if suffix.is_empty() {
            return name;
        }
        name.strip_suffix(suffix)
            .and_then(|n| n.strip_suffix('_'))
            .unwrap_or(name)
    }

    /// The unit of the `order`-th time derivative of a displacement in this unit (m or rad);
    /// `None` for any other unit or an order above 2.
    pub fn derivative(self, order: u32) -> Option<Unit> {
        match (self, order) {
            (u, 0) => Some(u),
            (Unit::Metre, 1) => Some(Unit::MetrePerSecond),
            (Unit::Metre, 2) => Some(Unit::MetrePerSecond2),
            (Unit::Radian, 1) => Some(Unit::RadianPerSecond),
            (Unit::Radian, 2) => Some(Unit::RadianPerSecond2),
            _ => None,
        }
    }

    /// Whether this is a linear acceleration (m/s²), the unit of the comfort and g-level
    /// statistics.
    pub fn is_linear_acceleration(self) -> bool {
        self == Unit::MetrePerSecond2
    }

    /// Whether this is a length (m).
    pub fn is_length(self) -> bool {
        self == Unit::Metre
    }
}

/// Serialised as its symbol (`"m/s²"`), as tables and `summary.json` show it.
impl serde::Serialize for Unit {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(self.symbol())
    }
}

impl std::fmt::Display for Unit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.symbol())
    }
}

/// One of the body's rigid-body coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BodyDof {
    /// z, m (up positive).
    Heave,
    /// φ, rad (right side down positive).
    Roll,
    /// θ, rad (nose down positive).
    Pitch,
}

impl BodyDof {
    /// Heave, roll, pitch: the order of the body's coordinates in `q`.
    pub const ALL: [BodyDof; 3] = [BodyDof::Heave, BodyDof::Roll, BodyDof::Pitch];

    /// Stable name (`heave`, `roll`, `pitch`).
    pub fn name(self) -> &'static str {
        match self {
            BodyDof::Heave => "heave",
            BodyDof::Roll => "roll",
            BodyDof::Pitch => "pitch",
        }
    }

    /// Index of the coordinate in `q`.
    pub fn index(self) -> usize {
        self as usize
    }

    /// m for heave, rad for roll and pitch.
    pub fn unit(self) -> Unit {
        match self {
            BodyDof::Heave => Unit::Metre,
            _ => Unit::Radian,
        }
    }
}

/// What a response quantity measures. `order` is the time derivative: 0 displacement,
/// 1 velocity, 2 acceleration.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum QuantityKind {
    /// Heave, roll or pitch of the body, or its rate.
    Body {
        /// The coordinate.
        dof: BodyDof,
        /// Time derivative.
        order: u32,
    },
    /// Vertical motion of a named body point (`battery`, `seat`, ...).
    BodyPoint {
        /// The point's name.
        point: String,
        /// Time derivative.
        order: u32,
    },
    /// Suspension deflection at a corner (extension positive).
    SuspensionTravel(Corner),
    /// Tyre deflection at a corner.
    TyreDeflection(Corner),
    /// Dynamic tyre force at a corner (compression positive).
    TyreForce(Corner),
    /// Dynamic tyre force over the static tyre load at a corner.
    TyreLoadRatio(Corner),
    /// Wheel hop at a corner, or its rate.
    Wheel {
        /// The corner.
        corner: Corner,
        /// Time derivative.
        order: u32,
    },
    /// Heave, roll or pitch of the mounted battery pack about its own CG, or its rate.
    Pack {
        /// The pack's coordinate.
        dof: BodyDof,
        /// Time derivative.
        order: u32,
    },
    /// Vertical motion of a named point of the mounted pack (a corner: `fr`, ...).
    PackPoint {
        /// The point's name.
        point: String,
        /// Time derivative.
        order: u32,
    },
    /// Deflection of a named battery mount (extension positive).
    MountDeflection(String),
    /// Dynamic force in a named battery mount (tension positive).
    MountForce(String),
    /// Vertical motion of the seat mass, or its rate.
    SeatMass {
        /// Time derivative.
        order: u32,
    },
    /// Deflection of the seat cushion (extension positive).
    SeatCushionDeflection,
    /// Dynamic force in the seat cushion (tension positive).
    SeatCushionForce,
    /// Any other linear combination (a model's own DoF, a user-built row).
    Other,
}

impl QuantityKind {
    /// The corner whose dynamic tyre force this is, if it is one.
    pub fn tyre_force_corner(&self) -> Option<Corner> {
        match self {
            QuantityKind::TyreForce(c) => Some(*c),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::full_car::outputs;
    use crate::model::{Formulation, FullCar};

    /// The catalogue's names carry their units, and each quantity's kind says what its
    /// coefficients compute: checked from the coefficients, not from the names.
    #[test]
    fn catalogue_kinds_and_units_agree_with_the_rows() {
        let car = FullCar::paper_ev().with_battery_at(0.3, -0.2);
        let model = car.linear_model(Formulation::Consistent).unwrap();
        let q = crate::statics::static_equilibrium(&model).unwrap();
        let rows = outputs::catalogue(&car, &q, &[outputs::default_seat()]);
        for r in &rows {
            let suffix = r.unit.name_suffix();
            assert!(
                suffix.is_empty() || r.name.ends_with(&format!("_{suffix}")),
                "{} {}",
                r.name,
                r.unit
            );
            assert_ne!(r.kind, QuantityKind::Other, "{}", r.name);
            // The order of the derivative is where the row's coefficients are.
            let order = |r: &crate::model::OutputRow| {
                if r.da.iter().any(|&x| x != 0.0) {
                    2
                } else if r.dv.iter().any(|&x| x != 0.0) {
                    1
                } else {
                    0
                }
            };
            match &r.kind {
                QuantityKind::Body { dof, order: o } => {
                    assert_eq!(order(r), *o, "{}", r.name);
                    assert_eq!(Some(r.unit), dof.unit().derivative(*o), "{}", r.name);
                }
                QuantityKind::BodyPoint { order: o, .. } | QuantityKind::Wheel { order: o, .. } => {
                    assert_eq!(order(r), *o, "{}", r.name);
                    assert_eq!(Some(r.unit), Unit::Metre.derivative(*o), "{}", r.name);
                }
                QuantityKind::TyreForce(c) => {
                    assert_eq!(r.unit, Unit::Newton);
                    // Only its own corner's road input drives it, with the tyre stiffness.
                    for (i, &du) in r.du.iter().enumerate() {
                        let want = if i == c.index() {
                            car.tyre_stiffness_n_per_m[i]
                        } else {
                            0.0
                        };
                        assert_eq!(du, want, "{}", r.name);
                    }
                }
                QuantityKind::TyreLoadRatio(c) | QuantityKind::TyreDeflection(c) => {
                    assert!(r.du[c.index()] != 0.0, "{}", r.name);
                    let others = (0..4).filter(|&i| i != c.index());
                    assert!(others.clone().all(|i| r.du[i] == 0.0), "{}", r.name);
                }
                QuantityKind::SuspensionTravel(c) => {
                    assert_eq!(r.dq[3 + c.index()], -1.0, "{}", r.name);
                }
                // The mounted pack's and the seat's quantities: their own tests check them.
                QuantityKind::Pack { .. }
                | QuantityKind::PackPoint { .. }
                | QuantityKind::MountDeflection(_)
                | QuantityKind::MountForce(_)
                | QuantityKind::SeatMass { .. }
                | QuantityKind::SeatCushionDeflection
                | QuantityKind::SeatCushionForce
                | QuantityKind::Other => unreachable!(),
            }
        }
        let forces: Vec<_> = rows
            .iter()
            .filter_map(|r| r.kind.tyre_force_corner())
            .collect();
        assert_eq!(forces, crate::conventions::Corner::ALL.to_vec());
    }

    #[test]
    fn names_lose_exactly_their_unit_suffix() {
        assert_eq!(Unit::Metre.strip_from("heave_m"), "heave");
        assert_eq!(
            Unit::MetrePerSecond2.strip_from("battery_acc_m_s2"),
            "battery_acc"
        );
        assert_eq!(Unit::Newton.strip_from("tyre_force_fl_n"), "tyre_force_fl");
        assert_eq!(
            Unit::One.strip_from("tyre_load_ratio_fr"),
            "tyre_load_ratio_fr"
        );
        // Not a suffix of its own: kept whole.
        assert_eq!(Unit::Metre.strip_from("heave_mm"), "heave_mm");
        assert_eq!(Unit::Metre.strip_from("q0"), "q0");
        assert_eq!(Unit::MetrePerSecond2.to_string(), "m/s²");
    }
}
