//! A general vertical vehicle model assembled from named parts: rigid bodies (heave, roll, pitch
//! or a subset) with rigidly attached payload point masses, point masses with one vertical DoF,
//! springs and dampers between named points, tyres from a point to a road input, and named
//! outputs. `docs/models.md` describes the TOML form ([`crate::description::GeneralDescription`]).
//!
//! # Kinematics
//!
//! Every point has a vertical displacement linear in `q`, its row `t`:
//!
//! - a point (x, y) of a body with CG at (x₀, y₀) moves by `z + (y − y₀)·φ − (x − x₀)·θ`
//!   (the conventions' `z + y·φ − x·θ` about the body's own CG), restricted to the DoFs the body
//!   has (a body without roll is held level in roll);
//! - a point mass moves by its own coordinate;
//! - the ground does not move.
//!
//! # Assembly
//!
//! - a body adds `m`, `I_xx`, `I_yy` on its heave, roll and pitch diagonal; a payload of mass m
//!   at a body point with row `t` adds `m·t tᵀ` to M (its inertia and its coupling of heave
//!   with roll and pitch about the body CG); a point mass adds m on its diagonal;
//! - the weight of every mass adds `−m·g·t` to W;
//! - a spring or damper from point a to point b, deflection `δ = (t_a − t_b)·q`, adds
//!   `k·d dᵀ` to K and `c·d dᵀ` to C with `d = t_a − t_b`;
//! - a wheel's tyre from point p to road input j, deflection `t_p·q − u_j`, adds `k_t·t_p t_pᵀ`
//!   to K, `c_t·t_p t_pᵀ` to C, and `k_t·t_p`, `c_t·t_p` to column j of F_k and F_c.
//!
//! DoFs are ordered body by body (heave, roll, pitch of those it has, named `{body}_heave`,
//! `{body}_roll`, `{body}_pitch`), then the point masses (named as the mass). Road inputs are
//! the wheels in order, named `u_{wheel}`.

use super::{Dof, DofKind, LinearModel, OutputRow, RoadInput, Unit};
use crate::conventions::{Track, GRAVITY};
use crate::error::{self, Error, Result};
use crate::linalg::Matrix;
use std::collections::HashMap;

/// The name the ground point goes by.
pub const GROUND: &str = "ground";

/// A rigid body.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidBody {
    /// Name, unique among bodies, point masses and named points.
    pub name: String,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Roll inertia about its CG, kg·m² (used when it has roll).
    pub roll_inertia_kg_m2: f64,
    /// Pitch inertia about its CG, kg·m² (used when it has pitch).
    pub pitch_inertia_kg_m2: f64,
    /// CG position, m (x forward, y left).
    pub x_m: f64,
    /// CG lateral position, m.
    pub y_m: f64,
    /// Whether it heaves, rolls, pitches.
    pub dofs: BodyDofs,
    /// Point masses rigidly attached to it.
    pub payloads: Vec<Payload>,
}

/// Which of heave, roll and pitch a body has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BodyDofs {
    /// Heave z.
    pub heave: bool,
    /// Roll φ.
    pub roll: bool,
    /// Pitch θ.
    pub pitch: bool,
}

impl BodyDofs {
    /// All three.
    pub const ALL: BodyDofs = BodyDofs {
        heave: true,
        roll: true,
        pitch: true,
    };
}

/// A point mass rigidly attached to a body at (x, y).
#[derive(Debug, Clone, PartialEq)]
pub struct Payload {
    /// Name (used in messages).
    pub name: String,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Position, m.
    pub x_m: f64,
    /// Lateral position, m.
    pub y_m: f64,
}

/// A point mass with one vertical DoF (a wheel, a seat, a pack on soft mounts).
#[derive(Debug, Clone, PartialEq)]
pub struct PointMass {
    /// Name, unique among bodies, point masses and named points; also its DoF's name.
    pub name: String,
    /// Mass, kg.
    pub mass_kg: f64,
}

/// A named point of a body.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedPoint {
    /// Name.
    pub name: String,
    /// The body it belongs to.
    pub body: String,
    /// Position, m.
    pub x_m: f64,
    /// Lateral position, m.
    pub y_m: f64,
}

/// Where an element attaches.
#[derive(Debug, Clone, PartialEq)]
pub enum Point {
    /// A point mass, a named body point, or `ground`, by name.
    Named(String),
    /// The point (x, y) of a body.
    OnBody {
        /// The body's name.
        body: String,
        /// Position, m.
        x_m: f64,
        /// Lateral position, m.
        y_m: f64,
    },
}

/// A spring with a parallel damper (either may be zero) from one point to another.
#[derive(Debug, Clone, PartialEq)]
pub struct Connection {
    /// Name, unique among springs, dampers and wheels.
    pub name: String,
    /// First point.
    pub from: Point,
    /// Second point.
    pub to: Point,
    /// Stiffness, N/m.
    pub stiffness_n_per_m: f64,
    /// Damping, N·s/m.
    pub damping_n_s_per_m: f64,
}

/// A wheel's tyre: a spring and damper from a point to a road input.
#[derive(Debug, Clone, PartialEq)]
pub struct Wheel {
    /// Name; its road input is `u_{name}`.
    pub name: String,
    /// The point the tyre carries (usually a wheel's point mass).
    pub point: Point,
    /// The track its contact patch runs in.
    pub track: Track,
    /// Longitudinal position of the contact patch, m (x forward).
    pub x_m: f64,
    /// Tyre stiffness, N/m.
    pub tyre_stiffness_n_per_m: f64,
    /// Tyre damping, N·s/m.
    pub tyre_damping_n_s_per_m: f64,
}

/// What an output measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measure {
    /// A point's vertical displacement, m.
    Displacement,
    /// A point's vertical velocity, m/s.
    Velocity,
    /// A point's vertical acceleration, m/s².
    Acceleration,
    /// An element's deflection, m.
    Deflection,
    /// An element's force, N.
    Force,
}

impl Measure {
    /// The name in a description (`displacement`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Measure::Displacement => "displacement",
            Measure::Velocity => "velocity",
            Measure::Acceleration => "acceleration",
            Measure::Deflection => "deflection",
            Measure::Force => "force",
        }
    }
}

/// What an output is about.
#[derive(Debug, Clone, PartialEq)]
pub enum OutputOf {
    /// The vertical motion of a point.
    Point(Point),
    /// A spring, damper or wheel (tyre), by name.
    Element(String),
}

/// A named output.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    /// Base name; the row's name adds the unit (`seat_acc` → `seat_acc_m_s2`).
    pub name: String,
    /// What it is about.
    pub of: OutputOf,
    /// What it measures.
    pub measure: Measure,
}

/// The general model: every part by name (see the module docs).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GeneralModel {
    /// Rigid bodies.
    pub bodies: Vec<RigidBody>,
    /// Point masses.
    pub point_masses: Vec<PointMass>,
    /// Named body points.
    pub points: Vec<NamedPoint>,
    /// Springs (each with an optional parallel damper).
    pub springs: Vec<Connection>,
    /// Dampers (stiffness zero).
    pub dampers: Vec<Connection>,
    /// Wheels: tyres to the road.
    pub wheels: Vec<Wheel>,
    /// Named outputs.
    pub outputs: Vec<Output>,
    /// Lateral distance of the two tracks, m, for the road's coherence (needed when wheels run
    /// in both tracks).
    pub track_width_m: Option<f64>,
}

/// A resolved point: its body (index, CG) or point mass index, or ground.
#[derive(Debug, Clone, Copy)]
enum At {
    Ground,
    Mass(usize),
    Body(usize, f64, f64),
}

/// The DoF indices of one body: heave, roll, pitch.
type BodyIdx = [Option<usize>; 3];

struct Layout<'a> {
    model: &'a GeneralModel,
    n: usize,
    body_dofs: Vec<BodyIdx>,
    mass_dof: Vec<usize>,
    bodies: HashMap<&'a str, usize>,
    masses: HashMap<&'a str, usize>,
    points: HashMap<&'a str, usize>,
}

fn check_name(key: &str, what: &str, name: &str) -> Result<()> {
    if name.is_empty()
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    {
        return Err(Error::invalid(
            key,
            format!(
                "{what} name `{}` must be letters, digits, `_` or `-` (it names DoFs and columns)",
                name
            ),
        ));
    }
    Ok(())
}

impl<'a> Layout<'a> {
    fn new(model: &'a GeneralModel) -> Result<Self> {
        let mut names: HashMap<&str, String> = HashMap::new();
        let mut claim = |name: &'a str, key: String, what: &str| -> Result<()> {
            check_name(&format!("{key}.name"), what, name)?;
            if name == GROUND {
                return Err(Error::invalid(
                    format!("{key}.name"),
                    format!("{what} `{GROUND}`: the name `{GROUND}` is the ground"),
                ));
            }
            if let Some(first) = names.insert(name, key.clone()) {
                return Err(Error::invalid(
                    format!("{key}.name"),
                    format!("{what} `{name}`: the name is already used by {first}"),
                ));
            }
            Ok(())
        };
        let mut bodies = HashMap::new();
        let mut body_dofs = Vec::new();
        let mut n = 0;
        for (i, b) in model.bodies.iter().enumerate() {
            let key = format!("bodies[{i}]");
            claim(&b.name, key.clone(), "body")?;
            let what = |field: &str| format!("{key}.{field}");
            error::positive(&what("mass_kg"), b.mass_kg)?;
            error::finite(&what("x_m"), b.x_m)?;
            error::finite(&what("y_m"), b.y_m)?;
            let mut idx: BodyIdx = [None; 3];
            for (j, on) in [b.dofs.heave, b.dofs.roll, b.dofs.pitch]
                .into_iter()
                .enumerate()
            {
                if on {
                    idx[j] = Some(n);
                    n += 1;
                }
            }
            if idx.iter().all(Option::is_none) {
                return Err(Error::invalid(
                    what("dofs"),
                    format!(
                        "body `{}` has no DoF; give one or more of heave, roll, pitch",
                        b.name
                    ),
                ));
            }
            if b.dofs.roll {
                error::positive(&what("roll_inertia_kg_m2"), b.roll_inertia_kg_m2)?;
            }
            if b.dofs.pitch {
                error::positive(&what("pitch_inertia_kg_m2"), b.pitch_inertia_kg_m2)?;
            }
            for (j, p) in b.payloads.iter().enumerate() {
                let pk = format!("{key}.payloads[{j}]");
                check_name(&format!("{pk}.name"), "payload", &p.name)?;
                error::non_negative(&format!("{pk}.mass_kg"), p.mass_kg)?;
                error::finite(&format!("{pk}.x_m"), p.x_m)?;
                error::finite(&format!("{pk}.y_m"), p.y_m)?;
            }
            bodies.insert(b.name.as_str(), i);
            body_dofs.push(idx);
        }
        let mut masses = HashMap::new();
        let mut mass_dof = Vec::new();
        for (i, m) in model.point_masses.iter().enumerate() {
            let key = format!("point_masses[{i}]");
            claim(&m.name, key.clone(), "point mass")?;
            error::positive(&format!("{key}.mass_kg"), m.mass_kg)?;
            masses.insert(m.name.as_str(), i);
            mass_dof.push(n);
            n += 1;
        }
        let mut points = HashMap::new();
        for (i, p) in model.points.iter().enumerate() {
            let key = format!("points[{i}]");
            claim(&p.name, key.clone(), "point")?;
            if !bodies.contains_key(p.body.as_str()) {
                return Err(Error::invalid(
                    format!("{key}.body"),
                    format!("point `{}`: unknown body `{}`", p.name, p.body),
                ));
            }
            error::finite(&format!("{key}.x_m"), p.x_m)?;
            error::finite(&format!("{key}.y_m"), p.y_m)?;
            points.insert(p.name.as_str(), i);
        }
        if n == 0 {
            return Err(Error::invalid(
                "bodies",
                "the model has no DoF: give a rigid body or a point mass",
            ));
        }
        Ok(Layout {
            model,
            n,
            body_dofs,
            mass_dof,
            bodies,
            masses,
            points,
        })
    }

    /// Resolves a point; `key` and `owner` (`spring "susp_fl"`) place the error.
    fn at(&self, p: &Point, key: &str, owner: &str) -> Result<At> {
        match p {
            Point::Named(name) if name == GROUND => Ok(At::Ground),
            Point::Named(name) => {
                if let Some(&i) = self.masses.get(name.as_str()) {
                    Ok(At::Mass(i))
                } else if let Some(&i) = self.points.get(name.as_str()) {
                    let np = &self.model.points[i];
                    Ok(At::Body(self.bodies[np.body.as_str()], np.x_m, np.y_m))
                } else {
                    Err(Error::invalid(
                        key,
                        format!(
                            "{owner}: unknown point `{}` (a point mass, a `[[points]]` name, `{GROUND}`, or {{ body, x_m, y_m }})",
                            name
                        ),
                    ))
                }
            }
            Point::OnBody { body, x_m, y_m } => {
                error::finite(&format!("{key}.x_m"), *x_m)?;
                error::finite(&format!("{key}.y_m"), *y_m)?;
                match self.bodies.get(body.as_str()) {
                    Some(&i) => Ok(At::Body(i, *x_m, *y_m)),
                    None => Err(Error::invalid(
                        format!("{key}.body"),
                        format!("{owner}: unknown body `{}`", body),
                    )),
                }
            }
        }
    }

    /// The row `t` of a resolved point.
    fn row(&self, at: At) -> Vec<f64> {
        let mut t = vec![0.0; self.n];
        match at {
            At::Ground => {}
            At::Mass(i) => t[self.mass_dof[i]] = 1.0,
            At::Body(i, x, y) => {
                let b = &self.model.bodies[i];
                let coef = [1.0, y - b.y_m, -(x - b.x_m)];
                for (d, c) in self.body_dofs[i].iter().zip(coef) {
                    if let Some(d) = d {
                        t[*d] = c;
                    }
                }
            }
        }
        t
    }
}

fn add_outer(m: &mut Matrix, s: f64, a: &[f64], b: &[f64]) {
    if s == 0.0 {
        return;
    }
    for (i, &ai) in a.iter().enumerate() {
        if ai == 0.0 {
            continue;
        }
        for (j, &bj) in b.iter().enumerate() {
            m[(i, j)] += s * ai * bj;
        }
    }
}

impl GeneralModel {
    /// The DoFs, in order.
    fn dofs(&self) -> Vec<Dof> {
        let mut dofs = Vec::new();
        for b in &self.bodies {
            for (on, name, kind) in [
                (b.dofs.heave, "heave", DofKind::Translation),
                (b.dofs.roll, "roll", DofKind::Rotation),
                (b.dofs.pitch, "pitch", DofKind::Rotation),
            ] {
                if on {
                    dofs.push(Dof {
                        name: format!("{}_{name}", b.name),
                        kind,
                    });
                }
            }
        }
        for m in &self.point_masses {
            dofs.push(Dof {
                name: m.name.clone(),
                kind: DofKind::Translation,
            });
        }
        dofs
    }

    /// Checks the elements' names, points and values, and returns their rows.
    fn elements(&self, layout: &Layout) -> Result<HashMap<String, ElementRows>> {
        let mut out: HashMap<String, (String, ElementRows)> = HashMap::new();
        let mut put = |name: &str, key: String, what: &str, rows: ElementRows| -> Result<()> {
            check_name(&format!("{key}.name"), what, name)?;
            if let Some((first, _)) = out.get(name) {
                return Err(Error::invalid(
                    format!("{key}.name"),
                    format!("{what} `{name}`: the name is already used by {first}"),
                ));
            }
            out.insert(name.to_string(), (key, rows));
            Ok(())
        };
        for (list, lname, what) in [
            (&self.springs, "springs", "spring"),
            (&self.dampers, "dampers", "damper"),
        ] {
            for (i, c) in list.iter().enumerate() {
                let key = format!("{lname}[{i}]");
                let owner = format!("{what} `{}`", &c.name);
                let a = layout.at(&c.from, &format!("{key}.from"), &owner)?;
                let b = layout.at(&c.to, &format!("{key}.to"), &owner)?;
                error::non_negative(&format!("{key}.stiffness_n_per_m"), c.stiffness_n_per_m)?;
                error::non_negative(&format!("{key}.damping_n_s_per_m"), c.damping_n_s_per_m)?;
                let (ta, tb) = (layout.row(a), layout.row(b));
                let d: Vec<f64> = ta.iter().zip(&tb).map(|(x, y)| x - y).collect();
                if d.iter().all(|&x| x == 0.0) {
                    return Err(Error::invalid(
                        format!("{key}.to"),
                        format!("{owner}: both ends move together (it connects a point to itself or the ground to the ground)"),
                    ));
                }
                put(
                    &c.name,
                    key,
                    what,
                    ElementRows {
                        d,
                        input: None,
                        k: c.stiffness_n_per_m,
                        c: c.damping_n_s_per_m,
                    },
                )?;
            }
        }
        for (j, w) in self.wheels.iter().enumerate() {
            let key = format!("wheels[{j}]");
            let owner = format!("wheel `{}`", &w.name);
            let p = layout.at(&w.point, &format!("{key}.point"), &owner)?;
            if matches!(p, At::Ground) {
                return Err(Error::invalid(
                    format!("{key}.point"),
                    format!("{owner}: a tyre cannot carry the ground"),
                ));
            }
            error::finite(&format!("{key}.x_m"), w.x_m)?;
            error::positive(
                &format!("{key}.tyre_stiffness_n_per_m"),
                w.tyre_stiffness_n_per_m,
            )?;
            error::non_negative(
                &format!("{key}.tyre_damping_n_s_per_m"),
                w.tyre_damping_n_s_per_m,
            )?;
            put(
                &w.name,
                key,
                "wheel",
                ElementRows {
                    d: layout.row(p),
                    input: Some(j),
                    k: w.tyre_stiffness_n_per_m,
                    c: w.tyre_damping_n_s_per_m,
                },
            )?;
        }
        Ok(out.into_iter().map(|(k, (_, r))| (k, r)).collect())
    }

    /// Builds `M, C, K, F_k, F_c, W` (see the module docs).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] with the key of the offending entry as a description writes
    /// it (`springs[2].to`, `bodies[0].mass_kg`) and a reason that names the part
    /// (`spring "susp_fl": unknown point "whel_fl"`): a name used twice or not letters, digits,
    /// `_` or `-`; an unknown body, point or element; a mass or inertia (of a DoF the body
    /// has) not positive; a stiffness or damping negative; a position not finite; a body
    /// with no DoF; no wheel; wheels in both tracks without `track_width_m`; an output with
    /// the wrong measure for what it is about. As [`LinearModel::check`] for the matrices.
    pub fn linear_model(&self) -> Result<LinearModel> {
        let layout = Layout::new(self)?;
        let n = layout.n;
        let m_in = self.wheels.len();
        if m_in == 0 {
            return Err(Error::invalid(
                "wheels",
                "the model has no wheel: give a `[[wheels]]` tyre to the road",
            ));
        }
        if let Some(b) = self.track_width_m {
            error::positive("track_width_m", b)?;
        }
        let both = self.wheels.iter().any(|w| w.track == Track::Left)
            && self.wheels.iter().any(|w| w.track == Track::Right);
        if both && self.track_width_m.is_none() {
            return Err(Error::invalid(
                "track_width_m",
                "wheels run in both tracks: give `track_width_m`, the lateral distance of the tracks (for the road's coherence)",
            ));
        }
        let mut mass = Matrix::zeros(n, n);
        let mut gravity_load = vec![0.0; n];
        let mut weigh = |t: &[f64], m: f64, mass: &mut Matrix| {
            add_outer(mass, m, t, t);
            for (w, &ti) in gravity_load.iter_mut().zip(t) {
                *w -= m * GRAVITY * ti;
            }
        };
        for (i, b) in self.bodies.iter().enumerate() {
            let idx = layout.body_dofs[i];
            let cg = layout.row(At::Body(i, b.x_m, b.y_m));
            weigh(&cg, b.mass_kg, &mut mass);
            if let Some(r) = idx[1] {
                mass[(r, r)] += b.roll_inertia_kg_m2;
            }
            if let Some(p) = idx[2] {
                mass[(p, p)] += b.pitch_inertia_kg_m2;
            }
            for p in &b.payloads {
                let t = layout.row(At::Body(i, p.x_m, p.y_m));
                weigh(&t, p.mass_kg, &mut mass);
            }
        }
        for (i, m) in self.point_masses.iter().enumerate() {
            let t = layout.row(At::Mass(i));
            weigh(&t, m.mass_kg, &mut mass);
        }
        let elements = self.elements(&layout)?;
        let mut stiffness = Matrix::zeros(n, n);
        let mut damping = Matrix::zeros(n, n);
        let mut input_stiffness = Matrix::zeros(n, m_in);
        let mut input_damping = Matrix::zeros(n, m_in);
        // In a fixed order (the elements' lists), so that the sums round the same every time.
        let order = self
            .springs
            .iter()
            .chain(&self.dampers)
            .map(|c| &c.name)
            .chain(self.wheels.iter().map(|w| &w.name));
        for name in order {
            let e = &elements[name];
            add_outer(&mut stiffness, e.k, &e.d, &e.d);
            add_outer(&mut damping, e.c, &e.d, &e.d);
            if let Some(j) = e.input {
                for (i, &di) in e.d.iter().enumerate() {
                    input_stiffness[(i, j)] += e.k * di;
                    input_damping[(i, j)] += e.c * di;
                }
            }
        }
        let model = LinearModel {
            dofs: self.dofs(),
            inputs: self
                .wheels
                .iter()
                .map(|w| RoadInput {
                    name: format!("u_{}", w.name),
                    track: w.track,
                    x_m: w.x_m,
                })
                .collect(),
            mass,
            damping,
            stiffness,
            input_stiffness,
            input_damping,
            gravity_load,
        };
        model.check()?;
        // Built here so that a bad output is refused with the model, not when it is used.
        self.output_rows_in(&layout, &elements)?;
        Ok(model)
    }

    /// The named outputs as rows, in order: a point's `{name}_m`, `{name}_m_s`, `{name}_m_s2`;
    /// an element's deflection `{name}_m` and force `{name}_n`. A spring's or damper's deflection
    /// is `from − to` (extension positive when `from` is above `to`), its force `k·δ + c·δ̇`
    /// (positive in extension); a wheel's tyre deflection is `point − road` and its force the
    /// dynamic tyre force `k_t(u − z) + c_t(u̇ − ż)` (compression positive), as the full car's.
    ///
    /// # Errors
    ///
    /// As [`GeneralModel::linear_model`].
    pub fn output_rows(&self) -> Result<Vec<OutputRow>> {
        let layout = Layout::new(self)?;
        let elements = self.elements(&layout)?;
        self.output_rows_in(&layout, &elements)
    }

    /// The standard quantities: every DoF's displacement (`{dof}_m` or `{dof}_rad`), then the
    /// named outputs.
    ///
    /// # Errors
    ///
    /// As [`GeneralModel::linear_model`]; also when a named output takes a DoF's name.
    pub fn quantities(&self) -> Result<Vec<OutputRow>> {
        let model = self.linear_model()?;
        let mut rows: Vec<OutputRow> = model
            .dofs
            .iter()
            .map(|d| model.dof_output(&d.name))
            .collect::<Result<_>>()?;
        let named = self.output_rows()?;
        for (i, r) in named.into_iter().enumerate() {
            if rows.iter().any(|q| q.name == r.name) {
                return Err(Error::invalid(
                    format!("outputs[{i}].name"),
                    format!(
                        "output `{}` is also the name of a DoF's displacement; rename the output",
                        r.name
                    ),
                ));
            }
            rows.push(r);
        }
        Ok(rows)
    }

    fn output_rows_in(
        &self,
        layout: &Layout,
        elements: &HashMap<String, ElementRows>,
    ) -> Result<Vec<OutputRow>> {
        let n = layout.n;
        let m_in = self.wheels.len();
        let mut rows: Vec<OutputRow> = Vec::new();
        for (i, o) in self.outputs.iter().enumerate() {
            let key = format!("outputs[{i}]");
            check_name(&format!("{key}.name"), "output", &o.name)?;
            let owner = format!("output `{}`", o.name);
            let mut row = OutputRow::displacement(String::new(), Unit::Metre, vec![0.0; n], m_in);
            match (&o.of, o.measure) {
                (
                    OutputOf::Point(p),
                    Measure::Displacement | Measure::Velocity | Measure::Acceleration,
                ) => {
                    let t = layout.row(layout.at(p, &format!("{key}.point"), &owner)?);
                    let (unit, target) = match o.measure {
                        Measure::Displacement => (Unit::Metre, &mut row.dq),
                        Measure::Velocity => (Unit::MetrePerSecond, &mut row.dv),
                        _ => (Unit::MetrePerSecond2, &mut row.da),
                    };
                    *target = t;
                    row.unit = unit;
                }
                (OutputOf::Element(name), Measure::Deflection | Measure::Force) => {
                    let e = elements.get(name).ok_or_else(|| {
                        Error::invalid(
                            format!("{key}.element"),
                            format!(
                                "{owner}: unknown element `{}` (a spring, damper or wheel)",
                                name
                            ),
                        )
                    })?;
                    let force = o.measure == Measure::Force;
                    match (e.input, force) {
                        (None, false) => row.dq = e.d.clone(),
                        (None, true) => {
                            row.dq = e.d.iter().map(|x| e.k * x).collect();
                            row.dv = e.d.iter().map(|x| e.c * x).collect();
                        }
                        (Some(j), false) => {
                            row.dq = e.d.clone();
                            row.du[j] = -1.0;
                        }
                        (Some(j), true) => {
                            row.dq = e.d.iter().map(|x| -e.k * x).collect();
                            row.dv = e.d.iter().map(|x| -e.c * x).collect();
                            row.du[j] = e.k;
                            row.du_dot[j] = e.c;
                        }
                    }
                    row.unit = if force { Unit::Newton } else { Unit::Metre };
                }
                (OutputOf::Point(_), m) => {
                    return Err(Error::invalid(
                        format!("{key}.quantity"),
                        format!(
                            "{owner}: a point has displacement, velocity or acceleration, not {}",
                            m.name()
                        ),
                    ))
                }
                (OutputOf::Element(_), m) => {
                    return Err(Error::invalid(
                        format!("{key}.quantity"),
                        format!(
                            "{owner}: an element has deflection or force, not {}",
                            m.name()
                        ),
                    ))
                }
            }
            row.name = format!("{}_{}", o.name, row.unit.name_suffix());
            if rows.iter().any(|r| r.name == row.name) {
                return Err(Error::invalid(
                    format!("{key}.name"),
                    format!("{owner}: `{}` is given twice", row.name),
                ));
            }
            rows.push(row);
        }
        Ok(rows)
    }

    /// The lateral track distance for the road's coherence: `track_width_m`, or `None` when the
    /// wheels run in one track (any value then gives the same response).
    pub fn track_width(&self) -> Option<f64> {
        self.track_width_m
    }
}

/// An element's deflection row, its road input (a tyre) and its coefficients.
struct ElementRows {
    d: Vec<f64>,
    input: Option<usize>,
    k: f64,
    c: f64,
}
