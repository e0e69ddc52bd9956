//! Studies on the quarter car, the half car and the general model (docs/models.md#studies):
//! what a case moves on each, the quantities and index sets each has, and the per-case linear
//! model that [`Study::run`] hands to the same spectral door as the full car's.
//!
//! - The half car's case moves its battery to `e_m` along the centre line (`f_m` must be 0).
//! - A general model's case moves one named payload (`moves`, default `battery`) to
//!   `(x_m, y_m) = (e_m, f_m)` in the model's coordinates.
//! - A quarter car has nothing to move: its study has one case, the vehicle as it is.

use super::definition::{Case, IndexSet, Study};
use crate::error::{self, Error, Result};
use crate::model::{Family, LinearModel, OutputRow, QuantityKind, Unit};

/// The payload a general model's cases move unless the study names another.
pub const DEFAULT_MOVED_PAYLOAD: &str = "battery";

/// The vehicle of a study that is not of the full-car family: a quarter car, a half car or a
/// general model, and for a general model the payload its cases move.
#[derive(Debug, Clone, PartialEq)]
pub struct FamilyVehicle {
    /// The model as given (its battery or moved payload where the file puts it).
    pub model: Family,
    /// The payload of a general model that every case moves (`None`:
    /// [`DEFAULT_MOVED_PAYLOAD`]); must be `None` for a quarter car or a half car.
    pub moves: Option<String>,
}

/// The linear model of one case and what the run needs besides it.
pub(crate) struct CaseModel {
    pub model: LinearModel,
    pub static_q: Vec<f64>,
    /// Static load of every tyre, by road input, N (compression positive).
    pub static_tyre_loads_n: Vec<f64>,
    pub quantities: Vec<OutputRow>,
    /// The rows whose FRF the result keeps.
    pub frf_rows: Vec<OutputRow>,
}

impl FamilyVehicle {
    /// The model, its cases moving the default payload.
    pub fn new(model: Family) -> Self {
        FamilyVehicle { model, moves: None }
    }

    /// `quarter-car`, `half-car` or `general`.
    pub fn kind(&self) -> &'static str {
        self.model.kind()
    }

    /// The payload a general model's cases move.
    pub fn moved_payload(&self) -> &str {
        self.moves.as_deref().unwrap_or(DEFAULT_MOVED_PAYLOAD)
    }

    /// The cases a study of this model has when its file gives none: the quarter car's one
    /// case (the vehicle as it is); the half car's battery at the paper's centre-line
    /// positions (e = 0, 0.6, 0.3, −0.3, −0.6 m: cases 1, 6–9 of the paper's Table 1); a general
    /// model's moved payload at the paper's nine positions.
    pub fn default_cases(&self) -> Vec<Case> {
        match &self.model {
            Family::QuarterCar(_) => vec![Case {
                name: "the quarter car".into(),
                e_m: 0.0,
                f_m: 0.0,
            }],
            Family::HalfCar(_) => super::paper_cases()
                .into_iter()
                .filter(|c| c.f_m == 0.0)
                .collect(),
            Family::General(_) => super::paper_cases(),
        }
    }

    /// The index sets of a study of this model whose file gives none: the quarter car's `body`
    /// (body displacement and acceleration); the half car's `paper` (heave, pitch) and
    /// `battery-comfort` (the battery's acceleration, the heave acceleration without a
    /// battery); a general model's `bodies` (every rigid-body DoF) and `moved`
    /// (the moved payload's acceleration).
    ///
    /// # Errors
    ///
    /// As [`Family::frf_rows`].
    pub fn default_index_sets(&self) -> Result<Vec<IndexSet>> {
        let set = |name: &str, q: &[&str]| IndexSet {
            name: name.into(),
            quantities: q.iter().map(|s| s.to_string()).collect(),
        };
        Ok(match &self.model {
            Family::QuarterCar(_) => vec![set("body", &["body_m", "body_acc_m_s2"])],
            Family::HalfCar(h) => vec![
                set("paper", &["heave_m", "pitch_rad"]),
                if h.battery_mass_kg > 0.0 {
                    set("battery-comfort", &["battery_acc_m_s2"])
                } else {
                    set("battery-comfort", &["heave_acc_m_s2"])
                },
            ],
            Family::General(_) => {
                let bodies = IndexSet {
                    name: "bodies".into(),
                    quantities: self.model.frf_rows()?.into_iter().map(|r| r.name).collect(),
                };
                vec![bodies, set("moved", &[&self.moved_acc_name()])]
            }
        })
    }

    /// The name of a general model's moved-payload acceleration, `{payload}_payload_acc_m_s2`.
    pub fn moved_acc_name(&self) -> String {
        format!("{}_payload_acc_m_s2", self.moved_payload())
    }

    /// The model with case `i` applied: the half car's battery at `e_m`, a general model's
    /// moved payload at `(e_m, f_m)`, the quarter car as it is.
    ///
    /// # Errors
    ///
    /// As [`FamilyVehicle::check_case`].
    pub fn at_case(&self, i: usize, case: &Case) -> Result<Family> {
        self.check_case(i, case, true)?;
        let mut model = self.model.clone();
        match &mut model {
            Family::QuarterCar(_) => {}
            Family::HalfCar(h) => h.battery_e_m = case.e_m,
            Family::General(g) => {
                let name = self.moved_payload().to_string();
                if let Some(p) = g
                    .bodies
                    .iter_mut()
                    .flat_map(|b| b.payloads.iter_mut())
                    .find(|p| p.name == name)
                {
                    p.x_m = case.e_m;
                    p.y_m = case.f_m;
                }
            }
        }
        Ok(model)
    }

    /// Checks case `i` against the model: finite positions; the quarter car's single case at
    /// (0, 0); the half car's `f_m = 0` and, unless `allow_outside`, `e_m` between the axles;
    /// a general model's moved payload present.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `cases[i].e_m`, `cases[i].f_m`, `cases` (a quarter
    /// car with more than one case) or `moves` (a payload the model does not have).
    pub fn check_case(&self, i: usize, case: &Case, allow_outside: bool) -> Result<()> {
        let (ke, kf) = (format!("cases[{i}].e_m"), format!("cases[{i}].f_m"));
        error::finite(&ke, case.e_m)?;
        error::finite(&kf, case.f_m)?;
        match &self.model {
            Family::QuarterCar(_) => {
                let nothing = "the quarter car has no battery or payload to move: its study has \
                               one case, the vehicle as it is (leave `[[cases]]` out)";
                if i > 0 {
                    return Err(Error::invalid("cases", nothing));
                }
                if case.e_m != 0.0 {
                    return Err(Error::invalid(ke, nothing));
                }
                if case.f_m != 0.0 {
                    return Err(Error::invalid(kf, nothing));
                }
            }
            Family::HalfCar(h) => {
                if case.f_m != 0.0 {
                    return Err(Error::invalid(
                        kf,
                        format!(
                            "the half car's battery sits on its centre line (the pitch plane): \
                             give f_m = 0, got {}",
                            case.f_m
                        ),
                    ));
                }
                if !allow_outside && (case.e_m > h.a_m || case.e_m < -h.b_m) {
                    return Err(Error::invalid(
                        ke,
                        format!(
                            "the battery at e = {} m is outside the wheelbase (−{} … {} m) \
                             (set `allow_outside_footprint = true` in the study to allow it)",
                            case.e_m, h.b_m, h.a_m
                        ),
                    ));
                }
            }
            Family::General(g) => {
                let name = self.moved_payload();
                let all: Vec<&str> = g
                    .bodies
                    .iter()
                    .flat_map(|b| b.payloads.iter().map(|p| p.name.as_str()))
                    .collect();
                if !all.contains(&name) {
                    let known = if all.is_empty() {
                        "the model has no payloads ([[bodies.payloads]])".to_string()
                    } else {
                        format!("its payloads: {}", all.join(", "))
                    };
                    return Err(Error::invalid(
                        "moves",
                        format!(
                            "the cases move the payload `{}`, which the model does not have; {known}",
                            name.escape_debug()
                        ),
                    ));
                }
            }
        }
        if self.moves.is_some() && !matches!(self.model, Family::General(_)) {
            return Err(Error::invalid(
                "moves",
                format!(
                    "`moves` names the payload a general model's cases move; the {} model's cases \
                     move {}",
                    self.kind(),
                    match self.model {
                        Family::HalfCar(_) => "its battery",
                        _ => "nothing",
                    }
                ),
            ));
        }
        Ok(())
    }

    /// Every standard quantity of `model` (this vehicle at a case): [`Family::quantities`], and
    /// for a general model the moved payload's vertical acceleration
    /// ([`FamilyVehicle::moved_acc_name`]), which follows the payload from case to case.
    ///
    /// # Errors
    ///
    /// As [`Family::quantities`].
    pub fn quantities(&self, model: &Family) -> Result<Vec<OutputRow>> {
        let mut rows = model.quantities()?;
        if let Family::General(g) = model {
            let lm = g.linear_model()?;
            let name = self.moved_payload();
            let found = g
                .bodies
                .iter()
                .find_map(|b| b.payloads.iter().find(|p| p.name == name).map(|p| (b, p)));
            if let Some((body, p)) = found {
                let mut da = vec![0.0; lm.n_dofs()];
                let coef = [
                    ("heave", 1.0),
                    ("roll", p.y_m - body.y_m),
                    ("pitch", -(p.x_m - body.x_m)),
                ];
                for (dof, c) in coef {
                    if let Some(k) = lm.dof_index(&format!("{}_{dof}", body.name)) {
                        da[k] = c;
                    }
                }
                let mut row = OutputRow::displacement(
                    self.moved_acc_name(),
                    Unit::MetrePerSecond2,
                    vec![0.0; lm.n_dofs()],
                    lm.n_inputs(),
                );
                row.da = da;
                row.kind = QuantityKind::BodyPoint {
                    point: name.to_string(),
                    order: 2,
                };
                if rows.iter().any(|r| r.name == row.name) {
                    return Err(Error::invalid(
                        "moves",
                        format!(
                            "the moved payload's acceleration `{}` is also the name of an output; \
                             rename the output",
                            row.name
                        ),
                    ));
                }
                rows.push(row);
            }
        }
        Ok(rows)
    }

    /// The seat-surface comfort rows of a general model with an output `seat_acc_m_s2` (a
    /// seat point's or a seat mass's vertical acceleration): it, and the first rigid body's
    /// roll and pitch accelerations (zero rows for a DoF it lacks). `None` for a model without
    /// a seat (the quarter car, the half car): its study has no comfort evaluation.
    pub(crate) fn comfort_rows(
        &self,
        all: &[OutputRow],
        model: &LinearModel,
    ) -> Option<Vec<OutputRow>> {
        let Family::General(g) = &self.model else {
            return None;
        };
        let seat = all.iter().find(|r| r.name == "seat_acc_m_s2")?.clone();
        let body = g.bodies.first();
        let rate = |dof: &str, name: &str| {
            let mut row = OutputRow::displacement(
                name,
                Unit::RadianPerSecond2,
                vec![0.0; model.n_dofs()],
                model.n_inputs(),
            );
            if let Some(k) = body.and_then(|b| model.dof_index(&format!("{}_{dof}", b.name))) {
                row.da[k] = 1.0;
            }
            row
        };
        Some(vec![
            seat,
            rate("roll", "roll_acc_rad_s2"),
            rate("pitch", "pitch_acc_rad_s2"),
        ])
    }

    /// The case's model: built, its static equilibrium (every tyre loaded), its quantities.
    pub(crate) fn case_model(&self, study: &Study, i: usize, case: &Case) -> Result<CaseModel> {
        let at = self.at_case(i, case)?;
        let model = at
            .linear_model()
            .map_err(|e| super::definition::prefix("vehicle", e))?;
        let static_q = crate::statics::static_equilibrium(&model)?;
        if static_q.iter().any(|v| !v.is_finite()) {
            return Err(Error::invalid(
                format!("cases[{i}]"),
                "the static equilibrium is not a finite number: the vehicle's parameters are too \
                 large or too small for the arithmetic",
            ));
        }
        let static_tyre_loads_n = static_tyre_loads(&model, &static_q);
        if let Some(j) = static_tyre_loads_n.iter().position(|&l| l <= 0.0) {
            return Err(Error::invalid(
                format!("cases[{i}]"),
                format!(
                    "the static load on the tyre of road input `{}` is not positive: the wheel \
                     lifts off",
                    model.inputs[j].name
                ),
            ));
        }
        let all = self.quantities(&at)?;
        let quantities = study.select_quantities(all)?;
        let frf_rows = at.frf_rows()?;
        Ok(CaseModel {
            model,
            static_q,
            static_tyre_loads_n,
            quantities,
            frf_rows,
        })
    }
}

/// The static load of every tyre, by road input, N (compression positive): the tyre's force
/// `k_t (u − z)` at rest on a flat road is `−(F_k column)ᵀ q` (`F_k` holds `k_t` times the
/// tyre point's row).
pub(crate) fn static_tyre_loads(model: &LinearModel, static_q: &[f64]) -> Vec<f64> {
    (0..model.n_inputs())
        .map(|j| {
            -(0..model.n_dofs())
                .map(|k| model.input_stiffness[(k, j)] * static_q[k])
                .sum::<f64>()
        })
        .collect()
}

impl Study {
    /// Refuses an analysis that is written for the full-car family (sensitivities, rank
    /// stability, maps on the rank-one engine, fatigue) when the study's vehicle is a quarter
    /// car, a half car or a general model.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] (`vehicle.model`) naming the analysis.
    pub fn full_car_only(&self, analysis: &str) -> Result<()> {
        match &self.family {
            None => Ok(()),
            Some(f) => Err(Error::invalid(
                "vehicle.model",
                format!(
                    "{analysis} is written for the full-car family (its parameters and battery); \
                     the {} model's study runs without it",
                    f.kind()
                ),
            )),
        }
    }
}
