//! Vehicle descriptions and the general linear model they build.
//!
//! Every vehicle builder (the 7-DoF [`FullCar`], the 2-DoF [`QuarterCar`], the 4-DoF
//! [`HalfCar`], the [`GeneralModel`] assembled from named parts) produces one [`LinearModel`]:
//!
//! ```text
//! M q̈ + C q̇ + K q = F_k u + F_c u̇ + W
//! ```
//!
//! with named degrees of freedom `q`, named road inputs `u` (each on a [`Track`] at a longitudinal
//! position), and the gravity load `W`. Every engine downstream (statics, modal analysis, FRF,
//! spectra, time simulation) takes a `LinearModel` and nothing else.

pub mod attachments;
pub mod family;
pub mod full_car;
pub mod general;
pub mod half_car;
pub mod quantity;
pub mod quarter_car;

pub use attachments::{BatteryMounts, Mount, Payload, Seat};
pub use family::{Family, ModelName};
pub use full_car::{Battery, Formulation, FullCar};
pub use general::GeneralModel;
pub use half_car::HalfCar;
pub use quantity::{BodyDof, QuantityKind, Unit};
pub use quarter_car::QuarterCar;

use crate::conventions::Track;
use crate::error::{Error, Result};
use crate::linalg::Matrix;

/// What a generalized coordinate measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DofKind {
    /// A translation, in m.
    Translation,
    /// A rotation, in rad.
    Rotation,
}

impl DofKind {
    /// SI unit of the coordinate.
    pub fn unit(self) -> Unit {
        match self {
            DofKind::Translation => Unit::Metre,
            DofKind::Rotation => Unit::Radian,
        }
    }
}

/// A named generalized coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct Dof {
    /// Stable name (`heave`, `roll`, `pitch`, `wheel_fr`, ...).
    pub name: String,
    /// Translation or rotation.
    pub kind: DofKind,
}

/// A named road input: the vertical road displacement under one tyre.
#[derive(Debug, Clone, PartialEq)]
pub struct RoadInput {
    /// Stable name (`u_fr`, ...).
    pub name: String,
    /// The track this tyre runs in.
    pub track: Track,
    /// Longitudinal position of the contact point relative to the body CG, m (x forward).
    /// A tyre at x sees the road that a tyre at x' > x saw `(x' − x)/v` seconds earlier.
    pub x_m: f64,
}

/// A linear response quantity `y = Dq·q + Dv·q̇ + Da·q̈ + Du·u + Du̇·u̇`.
///
/// In the frequency domain its row of the FRF is `(Dq + jω Dv − ω² Da) H + Du + jω Du̇`.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputRow {
    /// Stable name, with its unit (`heave_m`, `tyre_force_fl_n`, ...).
    pub name: String,
    /// SI unit of the quantity.
    pub unit: Unit,
    /// What the quantity measures.
    pub kind: QuantityKind,
    /// Coefficients on displacement, one per DoF.
    pub dq: Vec<f64>,
    /// Coefficients on velocity, one per DoF.
    pub dv: Vec<f64>,
    /// Coefficients on acceleration, one per DoF.
    pub da: Vec<f64>,
    /// Direct coefficients on the road inputs, one per input.
    pub du: Vec<f64>,
    /// Direct coefficients on the road input rates, one per input.
    pub du_dot: Vec<f64>,
}

impl OutputRow {
    /// A quantity linear in the displacements only, of kind [`QuantityKind::Other`] (set
    /// [`OutputRow::kind`] to say what it measures).
    pub fn displacement(
        name: impl Into<String>,
        unit: Unit,
        dq: Vec<f64>,
        n_inputs: usize,
    ) -> Self {
        let n = dq.len();
        OutputRow {
            name: name.into(),
            unit,
            kind: QuantityKind::Other,
            dq,
            dv: vec![0.0; n],
            da: vec![0.0; n],
            du: vec![0.0; n_inputs],
            du_dot: vec![0.0; n_inputs],
        }
    }
}

impl OutputRow {
    /// The same quantity over `n_dofs` DoFs: the coefficients of the DoFs past its own are 0.
    /// This is how a row of the 7-DoF full car ([`full_car::outputs`]) reads the same quantity
    /// of a car with more DoFs (a mounted battery, a seat), whose first 7 DoFs are the same.
    /// A row with `n_dofs` DoFs or more is returned as it is.
    pub fn padded(mut self, n_dofs: usize) -> Self {
        for v in [&mut self.dq, &mut self.dv, &mut self.da] {
            if v.len() < n_dofs {
                v.resize(n_dofs, 0.0);
            }
        }
        self
    }

    /// The row's coefficients by power of `jω`: its FRF is `Σ_p (jω)^p c_p·[H; I]` with
    /// `c_0 = [Dq | Du]`, `c_1 = [Dv | Du̇]`, `c_2 = [Da | 0]`.
    fn by_power(&self) -> [Vec<f64>; 3] {
        let cat = |a: &[f64], b: &[f64]| a.iter().chain(b).copied().collect::<Vec<f64>>();
        [
            cat(&self.dq, &self.du),
            cat(&self.dv, &self.du_dot),
            cat(&self.da, &vec![0.0; self.du.len()]),
        ]
    }

    /// Whether this row's FRF is `s·(jω)^p` times `base`'s at every frequency, whatever the
    /// model: true when the coefficient polynomials in `jω` are proportional (to a relative
    /// 1e-12). Returns `(s, p)`; then the response PSD is `s²·ω^{2p}` times `base`'s. A velocity
    /// is `p = 1` of its displacement, an acceleration `p = 2`, a tyre force without tyre
    /// damping `s = −k_t` of the tyre deflection.
    pub fn proportional_to(&self, base: &OutputRow) -> Option<(f64, u32)> {
        if self.dq.len() != base.dq.len() || self.du.len() != base.du.len() {
            return None;
        }
        let (a, b) = (self.by_power(), base.by_power());
        let scale = |c: &[Vec<f64>; 3]| c.iter().flatten().fold(0.0_f64, |m, x| m.max(x.abs()));
        let (sa, sb) = (scale(&a), scale(&b));
        if sa == 0.0 || sb == 0.0 || !sa.is_finite() || !sb.is_finite() {
            return None;
        }
        let flat_b: Vec<f64> = b.iter().flatten().copied().collect();
        let k = flat_b.iter().position(|x| x.abs() == sb)?;
        let width = a[0].len();
        for p in 0..3u32 {
            // self = s·(jω)^p·base: a[i + p] = s·b[i], a[< p] = 0, b[i] = 0 where i + p > 2.
            let (pb, ib) = (k / width, k % width);
            if pb + p as usize > 2 {
                break;
            }
            let s = a[pb + p as usize][ib] / b[pb][ib];
            if s == 0.0 {
                continue;
            }
            let tol = 1e-12 * sa;
            let fits = (0..3usize).all(|pa| {
                (0..width).all(|i| {
                    let want = match pa.checked_sub(p as usize) {
                        Some(q) => s * b[q][i],
                        None => 0.0,
                    };
                    (a[pa][i] - want).abs() <= tol
                })
            }) && (3 - p as usize..3)
                .all(|q| b[q].iter().all(|&x| x.abs() <= 1e-12 * sb));
            if fits {
                return Some((s, p));
            }
        }
        None
    }
}

/// The general linear vehicle model `M q̈ + C q̇ + K q = F_k u + F_c u̇ + W`.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearModel {
    /// The generalized coordinates, in order.
    pub dofs: Vec<Dof>,
    /// The road inputs, in order.
    pub inputs: Vec<RoadInput>,
    /// Mass matrix M (n × n).
    pub mass: Matrix,
    /// Damping matrix C (n × n).
    pub damping: Matrix,
    /// Stiffness matrix K (n × n).
    pub stiffness: Matrix,
    /// Input stiffness F_k (n × m): force per unit road displacement.
    pub input_stiffness: Matrix,
    /// Input damping F_c (n × m): force per unit road velocity (tyre damping).
    pub input_damping: Matrix,
    /// Gravity load W (n), N or N·m.
    pub gravity_load: Vec<f64>,
}

impl LinearModel {
    /// Number of DoFs.
    pub fn n_dofs(&self) -> usize {
        self.dofs.len()
    }

    /// Number of road inputs.
    pub fn n_inputs(&self) -> usize {
        self.inputs.len()
    }

    /// Index of the DoF called `name`.
    pub fn dof_index(&self, name: &str) -> Option<usize> {
        self.dofs.iter().position(|d| d.name == name)
    }

    /// The displacement of DoF `name` as an output row named `{name}_{unit}`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] (`output`) when the model has no DoF called `name`.
    pub fn dof_output(&self, name: &str) -> Result<OutputRow> {
        let i = self
            .dof_index(name)
            .ok_or_else(|| Error::invalid("output", format!("the model has no DoF `{name}`")))?;
        let mut dq = vec![0.0; self.n_dofs()];
        dq[i] = 1.0;
        let unit = self.dofs[i].kind.unit();
        Ok(OutputRow::displacement(
            format!("{name}_{}", unit.name_suffix()),
            unit,
            dq,
            self.n_inputs(),
        ))
    }

    /// Checks the structural assumptions every engine relies on: consistent sizes, finite
    /// entries, symmetric M, C, K, and positive definite M.
    ///
    /// # Errors
    ///
    /// [`Error::Length`] for a matrix or the gravity load of the wrong size;
    /// [`Error::InvalidParameter`] for a non-finite entry, an unsymmetric M, C or K, or an M that
    /// is not positive definite.
    pub fn check(&self) -> Result<()> {
        let n = self.n_dofs();
        let m = self.n_inputs();
        let sized = |what: &str, mat: &Matrix, r: usize, c: usize| -> Result<()> {
            if mat.rows() != r || mat.cols() != c {
                return Err(Error::Length {
                    what: format!("{what} ({}×{})", mat.rows(), mat.cols()),
                    expected: r * c,
                    found: mat.rows() * mat.cols(),
                });
            }
            if mat.as_slice().iter().any(|v| !v.is_finite()) {
                return Err(Error::invalid(what, "has a non-finite entry"));
            }
            Ok(())
        };
        sized("mass matrix", &self.mass, n, n)?;
        sized("damping matrix", &self.damping, n, n)?;
        sized("stiffness matrix", &self.stiffness, n, n)?;
        sized("input stiffness", &self.input_stiffness, n, m)?;
        sized("input damping", &self.input_damping, n, m)?;
        if self.gravity_load.len() != n {
            return Err(Error::Length {
                what: "gravity load".into(),
                expected: n,
                found: self.gravity_load.len(),
            });
        }
        for (what, mat) in [
            ("mass matrix", &self.mass),
            ("damping matrix", &self.damping),
            ("stiffness matrix", &self.stiffness),
        ] {
            if !mat.is_symmetric(1e-12) {
                return Err(Error::invalid(what, "is not symmetric"));
            }
        }
        if !self.mass.is_positive_definite() {
            return Err(Error::invalid(
                "mass matrix",
                "is not positive definite (check masses and inertias)",
            ));
        }
        Ok(())
    }
}
