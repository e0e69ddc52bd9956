//! The `[map]` table of a study: a grid of battery positions, a footprint, and how RMS is
//! aggregated over speeds and over a mix of roads.

use super::road::RoadDescription;
use super::within;
use crate::error::{Error, Result};
use crate::map::{
    speed_weights_from_drive_cycle, speed_weights_from_histogram, AxisRange, Footprint, MapGrid,
    MapSpec, MixRoad, RoadMix,
};
use crate::study::{Aggregation, Study};

/// How a map reduces each quantity's RMS over the speed sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MapAggregation {
    /// Mean over the study's speeds (default).
    #[default]
    Mean,
    /// Maximum over the study's speeds.
    Max,
    /// Weighted by a speed distribution: a histogram or a drive cycle's time at speed.
    Weighted,
}

impl MapAggregation {
    /// The name used in files.
    pub fn name(self) -> &'static str {
        match self {
            MapAggregation::Mean => "mean",
            MapAggregation::Max => "max",
            MapAggregation::Weighted => "weighted",
        }
    }
}

/// One road of a `[[map.roads]]` mix: an ISO 8608 class (on the study road's band and
/// coherence) or a whole road table, and its occurrence weight.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(expecting = "struct MapRoadFile", deny_unknown_fields)]
pub struct MapRoadDescription {
    /// A label for reports (default `class-<c>` for a class, `road-<i>` for a table).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
    /// ISO 8608 class, `A` … `H`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub class: Option<String>,
    /// A road table (as `[road]`; a measured profile is not supported in a mix).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub road: Option<RoadDescription>,
    /// Occurrence weight (> 0; the weights are normalised).
    pub weight: f64,
}

/// The `[map]` table.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(expecting = "struct MapFile", deny_unknown_fields)]
pub struct MapDescription {
    /// The grid of battery x positions `[from, to, points]`, m (forward of the body CG; default
    /// the floor inside the axles less a margin, [`MapGrid::default_for`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub e_m: Option<[f64; 3]>,
    /// The grid of battery y positions `[from, to, points]`, m (left of the body CG; default
    /// the floor inside the wheel tracks less a margin).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub f_m: Option<[f64; 3]>,
    /// A polygon `[[x, y], …]` (m, body frame) outside which cells are masked.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub footprint_m: Option<Vec<[f64; 2]>>,
    /// The aggregation over speeds (default mean; `weighted` with a histogram or drive cycle,
    /// which it is by default when either is given).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub aggregation: Option<MapAggregation>,
    /// A speed histogram CSV (`speed_mps,weight`), relative to the study file.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed_histogram: Option<String>,
    /// A drive cycle CSV (`time_s,speed_mps`), relative to the study file.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drive_cycle: Option<String>,
    /// A mix of roads with occurrence weights (default the study's road alone).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub roads: Option<Vec<MapRoadDescription>>,
}

/// Where a map's speed distribution comes from, for the caller to read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpeedSource<'a> {
    /// A `speed_mps,weight` histogram file, as named.
    Histogram(&'a str),
    /// A `time_s,speed_mps` drive cycle file, as named.
    DriveCycle(&'a str),
}

/// A map's speed distribution as read by the caller: histogram bins `(speed_mps, weight)` or
/// drive-cycle samples `(time_s, speed_mps)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpeedTable<'a> {
    /// Histogram rows.
    Histogram(&'a [(f64, f64)]),
    /// Drive-cycle rows.
    DriveCycle(&'a [(f64, f64)]),
}

/// The key [`MapDescription::resolve`] gives the rows of a speed histogram in its errors
/// (`speed_histogram[3].weight`, row 3 counted from 0 after the header).
pub const HISTOGRAM_KEY: &str = "speed_histogram";
/// The key of a drive cycle's rows (`drive_cycle[0].time_s`).
pub const DRIVE_CYCLE_KEY: &str = "drive_cycle";

impl MapDescription {
    /// The aggregation in effect: as written, else `weighted` when a histogram or a drive
    /// cycle is given, else `mean`.
    pub fn aggregation(&self) -> MapAggregation {
        self.aggregation.unwrap_or(
            if self.speed_histogram.is_some() || self.drive_cycle.is_some() {
                MapAggregation::Weighted
            } else {
                MapAggregation::Mean
            },
        )
    }

    /// The file the speed distribution is in, if any, for the caller to read and pass to
    /// [`MapDescription::resolve`].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`]: both files given (`map.drive_cycle`), `weighted` without
    /// either (`map.aggregation`), or a file with `mean` or `max` (the file's key).
    pub fn speed_source(&self) -> Result<Option<SpeedSource<'_>>> {
        match (self.aggregation(), &self.speed_histogram, &self.drive_cycle) {
            (_, Some(_), Some(_)) => Err(Error::invalid(
                "map.drive_cycle",
                "give either `speed_histogram` or `drive_cycle`, not both",
            )),
            (MapAggregation::Weighted, None, None) => Err(Error::invalid(
                "map.aggregation",
                "`weighted` needs a speed distribution: `speed_histogram` or `drive_cycle`",
            )),
            (MapAggregation::Weighted, Some(h), None) => Ok(Some(SpeedSource::Histogram(h))),
            (MapAggregation::Weighted, None, Some(d)) => Ok(Some(SpeedSource::DriveCycle(d))),
            (a, h, d) if h.is_some() || d.is_some() => Err(Error::invalid(
                if h.is_some() {
                    "map.speed_histogram"
                } else {
                    "map.drive_cycle"
                },
                format!(
                    "a speed distribution is only used by `aggregation = \"weighted\"`, not `{}`",
                    a.name()
                ),
            )),
            _ => Ok(None),
        }
    }

    /// The map: the study with the map's aggregation (and speed weights), and the engine's
    /// spec. `study_road` is the study's `[road]` as written (a road mix of classes keeps its
    /// band and coherence); `speeds` the distribution [`MapDescription::speed_source`] names,
    /// read by the caller.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] with keys under `map.` (`map.e_m`, `map.footprint_m[3]`,
    /// `map.roads[1].weight`, …), those of [`MapDescription::speed_source`], and
    /// `speed_histogram[i].…` / `drive_cycle[i].…` for a row of the distribution
    /// ([`speed_weights_from_histogram`], [`speed_weights_from_drive_cycle`]).
    pub fn resolve(
        &self,
        study: &Study,
        study_road: Option<&RoadDescription>,
        speeds: Option<SpeedTable>,
    ) -> Result<(Study, MapSpec)> {
        let source = self.speed_source()?;
        let default = || MapGrid::default_for(&study.vehicle);
        let grid = match (self.e_m, self.f_m) {
            (Some(e), Some(f)) => MapGrid::from_triples(e, f)?,
            (Some(e), None) => MapGrid::new(AxisRange::from_triple("map.e_m", e)?, default()?.f)?,
            (None, Some(f)) => MapGrid::new(default()?.e, AxisRange::from_triple("map.f_m", f)?)?,
            (None, None) => default()?,
        };
        let footprint = self.footprint_m.clone().map(Footprint::new).transpose()?;
        let roads = self.roads(study_road, study.vehicle.track_width_m())?;
        let mut study = study.clone();
        match (self.aggregation(), source, speeds) {
            (MapAggregation::Mean, _, _) => study.aggregation = Aggregation::Mean,
            (MapAggregation::Max, _, _) => study.aggregation = Aggregation::Max,
            (MapAggregation::Weighted, Some(src), Some(table)) => {
                let w = match (src, table) {
                    (SpeedSource::Histogram(_), SpeedTable::Histogram(rows)) => {
                        speed_weights_from_histogram(HISTOGRAM_KEY, &study.speeds_mps, rows)?
                    }
                    (SpeedSource::DriveCycle(_), SpeedTable::DriveCycle(rows)) => {
                        speed_weights_from_drive_cycle(DRIVE_CYCLE_KEY, &study.speeds_mps, rows)?
                    }
                    _ => {
                        return Err(Error::invalid(
                            "map.aggregation",
                            "the speed table given is not the kind the map names",
                        ))
                    }
                };
                study.aggregation = Aggregation::WeightedMean;
                study.speed_weights = Some(w);
            }
            (MapAggregation::Weighted, _, _) => {
                return Err(Error::invalid(
                    "map.aggregation",
                    "the speed distribution was not given to resolve the map with",
                ))
            }
        }
        let mut spec = MapSpec::new(grid);
        spec.footprint = footprint;
        spec.roads = roads;
        Ok((study, spec))
    }

    /// The road mix, each `class` entry being the study's road (`study_road`, its band and
    /// coherence) with that class, each `road` entry resolved on its own. `None` when the map
    /// has no `roads`.
    fn roads(
        &self,
        study_road: Option<&RoadDescription>,
        track_width_m: f64,
    ) -> Result<Option<RoadMix>> {
        let Some(roads) = &self.roads else {
            return Ok(None);
        };
        let mut out = Vec::with_capacity(roads.len());
        for (i, r) in roads.iter().enumerate() {
            let key = format!("map.roads[{i}]");
            let (label, road) = match (&r.class, &r.road) {
                (Some(class), None) => {
                    let base = study_road.cloned().unwrap_or_default();
                    let road = RoadDescription {
                        iso8608_class: Some(class.clone()),
                        gd_n0_m3: None,
                        n0_cpm: None,
                        phi_omega0_m3: None,
                        omega0_rad_per_m: None,
                        waviness: None,
                        profile: None,
                        segment_m: None,
                        overlap: None,
                        channels: None,
                        ..base
                    }
                    .resolve(track_width_m)
                    .map_err(|e| match e {
                        Error::InvalidParameter { key: k, reason }
                            if k.ends_with("iso8608_class") =>
                        {
                            Error::invalid(format!("{key}.class"), reason)
                        }
                        other => within(&key, other),
                    })?;
                    (format!("class-{}", class.to_ascii_lowercase()), road)
                }
                (None, Some(road)) => {
                    if road.profile.is_some() {
                        return Err(Error::invalid(
                            format!("{key}.road.profile"),
                            "a measured profile is not supported in a road mix",
                        ));
                    }
                    let resolved = road.resolve(track_width_m).map_err(|e| within(&key, e))?;
                    (format!("road-{}", i + 1), resolved)
                }
                _ => return Err(Error::invalid(key, "give either `class` or a `road` table")),
            };
            out.push(MixRoad {
                label: r.label.clone().unwrap_or(label),
                road,
                weight: r.weight,
            });
        }
        RoadMix::new(out).map(Some)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key_of(e: Error) -> String {
        match e {
            Error::InvalidParameter { key, .. } => key,
            other => panic!("{other}"),
        }
    }

    fn small_study() -> Study {
        let mut s = Study::paper();
        s.speeds_mps = vec![10.0, 20.0, 30.0];
        s.report_speeds_mps = vec![10.0];
        s
    }

    #[test]
    fn aggregation_and_its_distribution_must_agree() {
        let weighted = MapDescription {
            aggregation: Some(MapAggregation::Weighted),
            ..Default::default()
        };
        assert_eq!(
            key_of(weighted.speed_source().unwrap_err()),
            "map.aggregation"
        );
        let both = MapDescription {
            speed_histogram: Some("h.csv".into()),
            drive_cycle: Some("d.csv".into()),
            ..Default::default()
        };
        assert_eq!(key_of(both.speed_source().unwrap_err()), "map.drive_cycle");
        let implied = MapDescription {
            speed_histogram: Some("h.csv".into()),
            ..Default::default()
        };
        assert_eq!(implied.aggregation(), MapAggregation::Weighted);
        assert_eq!(
            implied.speed_source().unwrap(),
            Some(SpeedSource::Histogram("h.csv"))
        );
        let with_max = MapDescription {
            aggregation: Some(MapAggregation::Max),
            ..implied
        };
        assert_eq!(
            key_of(with_max.speed_source().unwrap_err()),
            "map.speed_histogram"
        );
    }

    #[test]
    fn resolve_sets_the_grid_the_weights_and_the_aggregation() {
        let map = MapDescription {
            e_m: Some([-0.5, 0.5, 5.0]),
            f_m: Some([-0.2, 0.2, 3.0]),
            speed_histogram: Some("h.csv".into()),
            ..Default::default()
        };
        let rows = [(10.0, 1.0), (30.0, 3.0)];
        let (study, spec) = map
            .resolve(&small_study(), None, Some(SpeedTable::Histogram(&rows)))
            .unwrap();
        assert_eq!(spec.grid.len(), 15);
        assert_eq!(study.aggregation, Aggregation::WeightedMean);
        assert_eq!(study.speed_weights, Some(vec![0.25, 0.0, 0.75]));
        let bad = [(10.0, -1.0)];
        assert_eq!(
            key_of(
                map.resolve(&small_study(), None, Some(SpeedTable::Histogram(&bad)))
                    .unwrap_err()
            ),
            "speed_histogram[0].weight"
        );
        let inverted = MapDescription {
            e_m: Some([0.5, -0.5, 5.0]),
            ..Default::default()
        };
        assert_eq!(
            key_of(inverted.resolve(&small_study(), None, None).unwrap_err()),
            "map.e_m"
        );
    }

    #[test]
    fn a_class_mix_keeps_the_study_band() {
        let study_road = RoadDescription {
            band_cpm: Some([0.02, 2.0]),
            ..Default::default()
        };
        let mut map = MapDescription {
            e_m: Some([0.0, 0.0, 1.0]),
            f_m: Some([0.0, 0.0, 1.0]),
            roads: Some(vec![
                MapRoadDescription {
                    label: None,
                    class: Some("A".into()),
                    road: None,
                    weight: 3.0,
                },
                MapRoadDescription {
                    label: None,
                    class: Some("Q".into()),
                    road: None,
                    weight: 1.0,
                },
            ]),
            ..Default::default()
        };
        assert_eq!(
            key_of(
                map.resolve(&small_study(), Some(&study_road), None)
                    .unwrap_err()
            ),
            "map.roads[1].class"
        );
        map.roads.as_mut().unwrap()[1].class = Some("C".into());
        let (_, spec) = map
            .resolve(&small_study(), Some(&study_road), None)
            .unwrap();
        let mix = spec.roads.unwrap();
        assert_eq!(mix.roads().len(), 2);
        assert_eq!(mix.roads()[0].road.band_cpm, (0.02, 2.0));
        assert_eq!(mix.roads()[1].label, "class-c");
        assert_eq!(mix.fractions(), vec![0.75, 0.25]);
    }
}
