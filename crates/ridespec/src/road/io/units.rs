//! Length units of profile files, converted to metres.

/// A length unit: values are converted to m by dividing by the units per metre (metric units, so
/// that mm convert as exactly as the decimal text allows) or multiplying by the metres per unit.
#[derive(Debug, Clone, Copy)]
pub(super) enum Unit {
    PerMetre(f64),
    MetresPer(f64),
}

impl Unit {
    pub(super) const METRE: Unit = Unit::PerMetre(1.0);

    pub(super) fn parse(name: &str) -> Option<Unit> {
        let n = name.trim().trim_end_matches('.').to_ascii_lowercase();
        Some(match n.as_str() {
            "m" | "meter" | "meters" | "metre" | "metres" => Unit::METRE,
            "mm" | "millimeter" | "millimeters" | "millimetre" | "millimetres" => {
                Unit::PerMetre(1e3)
            }
            "cm" | "centimeter" | "centimeters" | "centimetre" | "centimetres" => {
                Unit::PerMetre(1e2)
            }
            "um" | "\u{b5}m" | "\u{3bc}m" | "micron" | "microns" => Unit::PerMetre(1e6),
            "km" | "kilometer" | "kilometers" | "kilometre" | "kilometres" => Unit::MetresPer(1e3),
            "in" | "inch" | "inches" => Unit::MetresPer(0.0254),
            "ft" | "foot" | "feet" => Unit::MetresPer(0.3048),
            "mil" | "mils" => Unit::MetresPer(0.0254e-3),
            "mi" | "mile" | "miles" => Unit::MetresPer(1609.344),
            _ => return None,
        })
    }

    /// A unit for elevations (km and mi are refused: no road rises in them).
    pub(super) fn parse_elevation(name: &str) -> Option<Unit> {
        match Unit::parse(name)? {
            Unit::MetresPer(k) if k > 1.0 => None,
            u => Some(u),
        }
    }

    pub(super) fn to_m(self, v: f64) -> f64 {
        match self {
            Unit::PerMetre(k) => v / k,
            Unit::MetresPer(k) => v * k,
        }
    }

    pub(super) fn convert_all(self, values: &mut [f64]) {
        let identity = match self {
            Unit::PerMetre(k) | Unit::MetresPer(k) => k == 1.0,
        };
        if identity {
            return;
        }
        for v in values {
            *v = self.to_m(*v);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_convert_to_metres_and_elevations_refuse_long_units() {
        for (name, v, m) in [
            ("m", 2.5, 2.5),
            ("MM", 25.4, 0.0254),
            ("cm.", 3.0, 0.03),
            ("\u{b5}m", 1e6, 1.0),
            ("in", 1.0, 0.0254),
            ("feet", 1.0, 0.3048),
            ("mils", 1e3, 0.0254),
            ("km", 1.5, 1500.0),
            ("mi", 1.0, 1609.344),
        ] {
            let u = Unit::parse(name).unwrap();
            assert!((u.to_m(v) - m).abs() <= 1e-15 * m, "{name}: {}", u.to_m(v));
        }
        assert!(Unit::parse("furlong").is_none());
        assert!(Unit::parse_elevation("km").is_none());
        assert!(Unit::parse_elevation("mi").is_none());
        assert!(Unit::parse_elevation("ft").is_some());
        let mut v = [1.0, -2.0];
        Unit::parse("mm").unwrap().convert_all(&mut v);
        assert_eq!(v, [0.001, -0.002]);
    }
}
