//! The battery positions of a map: a rectangular grid of (e, f) cells ([`MapGrid`]) and an
//! optional polygon footprint ([`Footprint`]) that masks the cells outside it.

use crate::error::{self, Error, Result};
use crate::model::FullCar;

/// The margin kept between the default grid and the axles and wheel tracks, m.
pub const DEFAULT_MARGIN_M: f64 = 0.1;

/// The spacing of the default grid, m.
pub const DEFAULT_SPACING_M: f64 = 0.05;

/// The most cells a map grid may have (10⁷): far beyond any useful resolution, small enough that
/// a mistyped count fails with a message instead of running for hours.
pub const MAX_CELLS: usize = 10_000_000;

/// One axis of a grid: `points` values from `from` to `to` inclusive, evenly spaced (a map
/// file's `e_m = [from, to, points]`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct AxisRange {
    /// The first value, m.
    pub from: f64,
    /// The last value, m.
    pub to: f64,
    /// The number of values.
    pub points: usize,
}

impl AxisRange {
    /// The range, checked.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for `key` when a limit is not finite, `from > to`, `from == to`
    /// with other than one point, or `from < to` with fewer than two points.
    pub fn new(key: &str, from: f64, to: f64, points: usize) -> Result<Self> {
        error::finite(key, from)?;
        error::finite(key, to)?;
        if from > to {
            return Err(Error::invalid(
                key,
                format!("the range runs from {from} m to {to} m: `from` must not exceed `to`"),
            ));
        }
        if from == to && points != 1 {
            return Err(Error::invalid(
                key,
                format!("a single value ({from} m) needs exactly 1 point, got {points}"),
            ));
        }
        if from < to && points < 2 {
            return Err(Error::invalid(
                key,
                format!("the range {from}..{to} m needs at least 2 points, got {points}"),
            ));
        }
        if points > MAX_CELLS {
            return Err(Error::invalid(
                key,
                format!("{points} points is more than {MAX_CELLS}"),
            ));
        }
        Ok(AxisRange { from, to, points })
    }

    /// The range from a file's `[from, to, points]`, where `points` is a number that must be a
    /// whole number.
    ///
    /// # Errors
    ///
    /// As [`AxisRange::new`], and for a `points` that is not a whole, non-negative number.
    pub fn from_triple(key: &str, triple: [f64; 3]) -> Result<Self> {
        let [from, to, points] = triple;
        if !(points.is_finite() && points >= 0.0 && points.fract() == 0.0) {
            return Err(Error::invalid(
                key,
                format!("the number of points must be a whole number, got {points}"),
            ));
        }
        if points > MAX_CELLS as f64 {
            return Err(Error::invalid(
                key,
                format!("{points} points is more than {MAX_CELLS}"),
            ));
        }
        Self::new(key, from, to, points as usize)
    }

    /// The values, m. The last is `to` exactly.
    pub fn values(&self) -> Vec<f64> {
        if self.points == 1 {
            return vec![self.from];
        }
        let last = (self.points - 1) as f64;
        (0..self.points)
            .map(|i| {
                if i + 1 == self.points {
                    self.to
                } else {
                    self.from + (self.to - self.from) * i as f64 / last
                }
            })
            .collect()
    }

    /// The spacing between values, m (0 for a single value).
    pub fn spacing(&self) -> f64 {
        if self.points < 2 {
            0.0
        } else {
            (self.to - self.from) / (self.points - 1) as f64
        }
    }
}

/// A rectangular grid of battery positions: every e of [`MapGrid::e`] with every f of
/// [`MapGrid::f`]. Cells are numbered e-major: cell `i_e·n_f + i_f` is `(e[i_e], f[i_f])`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MapGrid {
    /// Longitudinal battery offsets e, m (forward positive).
    pub e: AxisRange,
    /// Lateral battery offsets f, m (left positive).
    pub f: AxisRange,
}

impl MapGrid {
    /// The grid of two checked ranges.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] (`map.e_m`) when the grid has more than [`MAX_CELLS`] cells.
    pub fn new(e: AxisRange, f: AxisRange) -> Result<Self> {
        if e.points.saturating_mul(f.points) > MAX_CELLS {
            return Err(Error::invalid(
                "map.e_m",
                format!("{} × {} cells is more than {MAX_CELLS}", e.points, f.points),
            ));
        }
        Ok(MapGrid { e, f })
    }

    /// The grid from a map file's `e_m = [from, to, points]` and `f_m = [from, to, points]`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `map.e_m` or `map.f_m`: a limit that is not finite, an
    /// inverted range, a point count that is not a whole number or does not fit the range (see
    /// [`AxisRange::new`]), or more than [`MAX_CELLS`] cells.
    pub fn from_triples(e_m: [f64; 3], f_m: [f64; 3]) -> Result<Self> {
        Self::new(
            AxisRange::from_triple("map.e_m", e_m)?,
            AxisRange::from_triple("map.f_m", f_m)?,
        )
    }

    /// The default grid of a car: the floor inside the axles and the wheel tracks less
    /// [`DEFAULT_MARGIN_M`] on every side, at [`DEFAULT_SPACING_M`] spacing, the limits rounded
    /// inward to whole multiples of the spacing (so e = 0, f = 0 is a cell when it is inside).
    /// For `paper-ev` (a = 1.4, b = 1.7, c = d = 0.8 m): e from −1.6 to 1.3 m (59 values), f from
    /// −0.7 to 0.7 m (29 values).
    ///
    /// # Errors
    ///
    /// As [`MapGrid::default_with`].
    pub fn default_for(car: &FullCar) -> Result<Self> {
        Self::default_with(car, DEFAULT_MARGIN_M, DEFAULT_SPACING_M)
    }

    /// The floor inside the axles and wheel tracks less `margin_m`, at `spacing_m`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`]: an invalid car, a margin that is negative or a spacing that is
    /// not positive (`map.margin_m`, `map.spacing_m`), or a margin that leaves no floor.
    pub fn default_with(car: &FullCar, margin_m: f64, spacing_m: f64) -> Result<Self> {
        car.validate()?;
        error::non_negative("map.margin_m", margin_m)?;
        error::positive("map.spacing_m", spacing_m)?;
        let axis = |key: &str, lo: f64, hi: f64| -> Result<AxisRange> {
            // Whole multiples of the spacing, with a little slack for rounding (1.6 / 0.05).
            let i0 = ((lo + margin_m) / spacing_m - 1e-9).ceil();
            let i1 = ((hi - margin_m) / spacing_m + 1e-9).floor();
            if i1 < i0 {
                return Err(Error::invalid(
                    "map.margin_m",
                    format!("a margin of {margin_m} m leaves no floor between {lo} and {hi} m"),
                ));
            }
            let points = (i1 - i0) as usize + 1;
            AxisRange::new(key, i0 * spacing_m, i1 * spacing_m, points)
        };
        Self::new(
            axis("map.e_m", -car.b_m, car.a_m)?,
            axis("map.f_m", -car.c_m, car.d_m)?,
        )
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.e.points * self.f.points
    }

    /// Whether the grid has no cells (never true for a constructed grid).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Every cell's `(e, f)`, e-major.
    pub fn cells(&self) -> Vec<(f64, f64)> {
        let (es, fs) = (self.e.values(), self.f.values());
        es.iter()
            .flat_map(|&e| fs.iter().map(move |&f| (e, f)))
            .collect()
    }

    /// The grid's rectangle as a footprint (the domain of the continuous optimum when no
    /// footprint is given).
    pub fn rectangle(&self) -> Footprint {
        let (e0, e1, f0, f1) = (self.e.from, self.e.to, self.f.from, self.f.to);
        Footprint {
            vertices: vec![[e0, f0], [e1, f0], [e1, f1], [e0, f1]],
        }
    }
}

/// A simple polygon in the (e, f) plane (a map file's `footprint_m = [[e, f], …]`, m): the
/// cells outside it are not evaluated. Points on its boundary are inside.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Footprint {
    vertices: Vec<[f64; 2]>,
}

/// The key of a footprint in a map file.
const FOOTPRINT_KEY: &str = "map.footprint_m";

impl Footprint {
    /// The polygon through `vertices` in order (closed implicitly; either orientation).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `map.footprint_m` (or `map.footprint_m[i]` for a
    /// vertex) when there are fewer than 3 vertices, a coordinate is not finite, two consecutive
    /// vertices coincide, two edges cross or touch other than at their shared vertex (not a
    /// simple polygon), or the area is zero.
    pub fn new(vertices: Vec<[f64; 2]>) -> Result<Self> {
        let n = vertices.len();
        if n < 3 {
            return Err(Error::invalid(
                FOOTPRINT_KEY,
                format!("a polygon needs at least 3 vertices, got {n}"),
            ));
        }
        for (i, v) in vertices.iter().enumerate() {
            let key = format!("{FOOTPRINT_KEY}[{i}]");
            error::finite(&key, v[0])?;
            error::finite(&key, v[1])?;
        }
        for i in 0..n {
            let (a, b) = (vertices[i], vertices[(i + 1) % n]);
            if a == b {
                return Err(Error::invalid(
                    format!("{FOOTPRINT_KEY}[{}]", (i + 1) % n),
                    format!("repeats the vertex before it ({}, {})", a[0], a[1]),
                ));
            }
        }
        // Every pair of edges that do not share a vertex must not meet; edges that share one
        // must meet only there (no fold-back along the same line).
        for i in 0..n {
            for j in i + 1..n {
                let (p1, p2) = (vertices[i], vertices[(i + 1) % n]);
                let (q1, q2) = (vertices[j], vertices[(j + 1) % n]);
                let adjacent = j == i + 1 || (i == 0 && j == n - 1);
                let bad = if adjacent {
                    // Shared vertex: the other ends must not lie on the other edge.
                    let (shared, a, b) = if j == i + 1 {
                        (p2, p1, q2)
                    } else {
                        (p1, p2, q1)
                    };
                    collinear_overlap(shared, a, b)
                } else {
                    segments_meet(p1, p2, q1, q2)
                };
                if bad {
                    return Err(Error::invalid(
                        FOOTPRINT_KEY,
                        format!(
                            "not a simple polygon: edge {i}–{} crosses edge {j}–{}",
                            (i + 1) % n,
                            (j + 1) % n
                        ),
                    ));
                }
            }
        }
        let fp = Footprint { vertices };
        let scale = fp.bounding_box();
        let size = (scale.1 - scale.0).max(scale.3 - scale.2);
        if fp.area().abs() <= 1e-12 * size * size {
            return Err(Error::invalid(FOOTPRINT_KEY, "the polygon has zero area"));
        }
        Ok(fp)
    }

    /// The vertices, in the order given.
    pub fn vertices(&self) -> &[[f64; 2]] {
        &self.vertices
    }

    /// The signed area (positive for counter-clockwise vertices), m².
    pub fn area(&self) -> f64 {
        let n = self.vertices.len();
        0.5 * (0..n)
            .map(|i| {
                let (a, b) = (self.vertices[i], self.vertices[(i + 1) % n]);
                a[0] * b[1] - b[0] * a[1]
            })
            .sum::<f64>()
    }

    /// `(e_min, e_max, f_min, f_max)`, m.
    pub fn bounding_box(&self) -> (f64, f64, f64, f64) {
        self.vertices.iter().fold(
            (
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
            ),
            |(a, b, c, d), v| (a.min(v[0]), b.max(v[0]), c.min(v[1]), d.max(v[1])),
        )
    }

    /// Whether (e, f) is inside or on the boundary (within 1e-12 of the polygon's size).
    pub fn contains(&self, e: f64, f: f64) -> bool {
        if !(e.is_finite() && f.is_finite()) {
            return false;
        }
        let (b0, b1, b2, b3) = self.bounding_box();
        let tol = 1e-12 * (b1 - b0).max(b3 - b2);
        if self.boundary_distance(e, f) <= tol {
            return true;
        }
        // Even–odd ray casting along +e.
        let n = self.vertices.len();
        let mut inside = false;
        for i in 0..n {
            let (a, b) = (self.vertices[i], self.vertices[(i + 1) % n]);
            if (a[1] > f) != (b[1] > f) {
                let x = a[0] + (f - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
                if x > e {
                    inside = !inside;
                }
            }
        }
        inside
    }

    /// The distance from (e, f) to the nearest point of the boundary, m.
    pub fn boundary_distance(&self, e: f64, f: f64) -> f64 {
        let p = self.nearest_boundary_point(e, f);
        (p[0] - e).hypot(p[1] - f)
    }

    /// The point of the boundary nearest to (e, f).
    pub fn nearest_boundary_point(&self, e: f64, f: f64) -> [f64; 2] {
        let n = self.vertices.len();
        let mut best = self.vertices[0];
        let mut best_d = f64::INFINITY;
        for i in 0..n {
            let (a, b) = (self.vertices[i], self.vertices[(i + 1) % n]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len2 = dx * dx + dy * dy;
            let t = (((e - a[0]) * dx + (f - a[1]) * dy) / len2).clamp(0.0, 1.0);
            let q = [a[0] + t * dx, a[1] + t * dy];
            let d = (q[0] - e).hypot(q[1] - f);
            if d < best_d {
                best_d = d;
                best = q;
            }
        }
        best
    }

    /// (e, f) itself when it is inside, else the nearest point of the boundary, and the distance
    /// moved.
    pub fn project(&self, e: f64, f: f64) -> ([f64; 2], f64) {
        if self.contains(e, f) {
            ([e, f], 0.0)
        } else {
            let p = self.nearest_boundary_point(e, f);
            (p, (p[0] - e).hypot(p[1] - f))
        }
    }
}

/// The orientation of the triangle (a, b, c): > 0 counter-clockwise.
fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Whether c, collinear with a–b, lies within the segment's box.
fn on_segment(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> bool {
    c[0] >= a[0].min(b[0])
        && c[0] <= a[0].max(b[0])
        && c[1] >= a[1].min(b[1])
        && c[1] <= a[1].max(b[1])
}

/// Whether the closed segments p1–p2 and q1–q2 have a point in common.
fn segments_meet(p1: [f64; 2], p2: [f64; 2], q1: [f64; 2], q2: [f64; 2]) -> bool {
    let (d1, d2) = (orient(q1, q2, p1), orient(q1, q2, p2));
    let (d3, d4) = (orient(p1, p2, q1), orient(p1, p2, q2));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on_segment(q1, q2, p1))
        || (d2 == 0.0 && on_segment(q1, q2, p2))
        || (d3 == 0.0 && on_segment(p1, p2, q1))
        || (d4 == 0.0 && on_segment(p1, p2, q2))
}

/// Whether two edges that share the vertex `s` (edges s–a and s–b) overlap along a line: b on
/// s–a or a on s–b.
fn collinear_overlap(s: [f64; 2], a: [f64; 2], b: [f64; 2]) -> bool {
    orient(s, a, b) == 0.0 && {
        let dot = (a[0] - s[0]) * (b[0] - s[0]) + (a[1] - s[1]) * (b[1] - s[1]);
        dot > 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key_of(e: Error) -> String {
        e.key().unwrap_or("").to_string()
    }

    #[test]
    fn ranges_are_checked_and_name_their_key() {
        for (e, f, key) in [
            ([1.0, -1.0, 5.0], [0.0, 1.0, 3.0], "map.e_m"),
            ([0.0, 1.0, 0.0], [0.0, 1.0, 3.0], "map.e_m"),
            ([0.0, 1.0, 1.0], [0.0, 1.0, 3.0], "map.e_m"),
            ([0.0, 1.0, 2.5], [0.0, 1.0, 3.0], "map.e_m"),
            ([0.0, 1.0, 3.0], [0.0, 1.0, 0.0], "map.f_m"),
            ([0.0, 1.0, 3.0], [0.2, 0.2, 2.0], "map.f_m"),
            ([0.0, 1.0, 3.0], [f64::NAN, 1.0, 2.0], "map.f_m"),
            ([0.0, 1.0, 3.0], [0.0, 1.0, -2.0], "map.f_m"),
        ] {
            let err = MapGrid::from_triples(e, f).unwrap_err();
            assert_eq!(key_of(err), key, "{e:?} {f:?}");
        }
        let g = MapGrid::from_triples([-0.5, 0.5, 3.0], [0.2, 0.2, 1.0]).unwrap();
        assert_eq!(g.cells(), vec![(-0.5, 0.2), (0.0, 0.2), (0.5, 0.2)]);
    }

    /// The default grid of the paper's car: hand-computed limits (a = 1.4, b = 1.7, c = d = 0.8
    /// less 0.1 m), 0.05 m apart, every cell inside the axles and tracks by the margin.
    #[test]
    fn default_grid_of_the_paper_car() {
        let car = FullCar::paper_ev();
        let g = MapGrid::default_for(&car).unwrap();
        assert_eq!((g.e.points, g.f.points), (59, 29));
        assert!((g.e.from + 1.6).abs() < 1e-12 && (g.e.to - 1.3).abs() < 1e-12);
        assert!((g.f.from + 0.7).abs() < 1e-12 && (g.f.to - 0.7).abs() < 1e-12);
        assert!((g.e.spacing() - 0.05).abs() < 1e-12);
        for (e, f) in g.cells() {
            assert!(e >= -car.b_m + 0.1 - 1e-12 && e <= car.a_m - 0.1 + 1e-12);
            assert!(f >= -car.c_m + 0.1 - 1e-12 && f <= car.d_m - 0.1 + 1e-12);
        }
        let err = MapGrid::default_with(&car, 1.0, 0.05).unwrap_err();
        assert_eq!(key_of(err), "map.margin_m");
    }

    #[test]
    fn footprints_must_be_simple_polygons() {
        for bad in [
            vec![[0.0, 0.0], [1.0, 0.0]],
            vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]], // a bow tie
            vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]],             // no area
            vec![[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0]], // repeated vertex
            vec![[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [1.0, 1.0]], // folds back on itself
            vec![[0.0, 0.0], [f64::INFINITY, 0.0], [0.0, 1.0]],
        ] {
            let err = Footprint::new(bad.clone()).unwrap_err();
            assert!(
                key_of(err).starts_with("map.footprint_m"),
                "{bad:?} accepted"
            );
        }
        // An L shape (non-convex), clockwise.
        let l = Footprint::new(vec![
            [0.0, 0.0],
            [0.0, 2.0],
            [1.0, 2.0],
            [1.0, 1.0],
            [2.0, 1.0],
            [2.0, 0.0],
        ])
        .unwrap();
        assert!((l.area() + 3.0).abs() < 1e-12);
        assert!(l.contains(0.5, 1.5) && l.contains(1.5, 0.5) && l.contains(1.0, 1.0));
        assert!(l.contains(0.0, 0.7), "on the boundary");
        assert!(!l.contains(1.5, 1.5) && !l.contains(-0.1, 0.5));
        let (p, d) = l.project(1.5, 1.2);
        assert!((p[0] - 1.5).abs() < 1e-12 && (p[1] - 1.0).abs() < 1e-12);
        assert!((d - 0.2).abs() < 1e-12);
    }

    proptest::proptest! {
        /// A convex polygon (points on a circle) contains exactly the points whose distance to
        /// the centre is below the inscribed radius... and none beyond the circumscribed one.
        #[test]
        fn regular_polygons_contain_their_inner_disc(n in 3usize..12, r in 0.1f64..2.0,
                                                     t in 0.0f64..6.3, s in 0.0f64..1.5) {
            let vs: Vec<[f64; 2]> = (0..n)
                .map(|k| {
                    let a = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
                    [r * a.cos(), r * a.sin()]
                })
                .collect();
            let fp = Footprint::new(vs).unwrap();
            let inner = r * (std::f64::consts::PI / n as f64).cos();
            let rho = s * r;
            let (e, f) = (rho * t.cos(), rho * t.sin());
            if rho < inner * (1.0 - 1e-9) {
                proptest::prop_assert!(fp.contains(e, f));
            }
            if rho > r * (1.0 + 1e-9) {
                proptest::prop_assert!(!fp.contains(e, f));
            }
        }
    }
}
