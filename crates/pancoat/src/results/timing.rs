//! Wall-clock time per stage of a run, for the provenance (never part of a
//! physics output): which stage, typed, and a stopwatch to time it.

use std::time::Instant;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A part of a run whose wall-clock time the provenance records; written
/// in results.json and checkpoints by its [`TimedStage::name`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimedStage {
    /// The DEM: filling, settling and rotating the bed.
    Dem,
    /// Coating the trajectory: both methods, every spray set-up.
    Coating,
    /// One replica's whole run (its index from 0; named from 1).
    Replica(usize),
    /// Taking the replicas together.
    Combination,
}

impl TimedStage {
    /// Its name in results.json: `DEM`, `coating`, `replica N` (N from 1)
    /// or `combination`.
    pub fn name(self) -> String {
        match self {
            TimedStage::Dem => "DEM".into(),
            TimedStage::Coating => "coating".into(),
            TimedStage::Replica(index) => format!("replica {}", index + 1),
            TimedStage::Combination => "combination".into(),
        }
    }

    /// The stage a name stands for ([`TimedStage::name`] read back).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "DEM" => Some(TimedStage::Dem),
            "coating" => Some(TimedStage::Coating),
            "combination" => Some(TimedStage::Combination),
            _ => {
                let number: usize = name.strip_prefix("replica ")?.parse().ok()?;
                number.checked_sub(1).map(TimedStage::Replica)
            }
        }
    }
}

impl Serialize for TimedStage {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(&self.name())
    }
}

impl<'de> Deserialize<'de> for TimedStage {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let name = String::deserialize(deserializer)?;
        TimedStage::from_name(&name).ok_or_else(|| {
            serde::de::Error::custom(format!(
                "unknown stage `{name}`: expected DEM, coating, replica N or combination"
            ))
        })
    }
}

/// Wall-clock seconds per stage, in the order the stages first ran
/// (serialised as `[[name, seconds], ...]`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct StageTimes(Vec<(TimedStage, f64)>);

impl StageTimes {
    /// Adds `wall_s` to `stage` (a stage run again after a resume adds to
    /// what it took before).
    pub fn add(&mut self, stage: TimedStage, wall_s: f64) {
        match self.0.iter_mut().find(|(s, _)| *s == stage) {
            Some((_, total)) => *total += wall_s,
            None => self.0.push((stage, wall_s)),
        }
    }

    /// Adds the time since `watch` started to its stage.
    pub fn stop(&mut self, watch: Stopwatch) {
        self.add(watch.stage, watch.elapsed_s());
    }

    /// Keeps only `stage`'s time (the others are timed again).
    pub fn keep_only(&mut self, stage: TimedStage) {
        self.0.retain(|(s, _)| *s == stage);
    }

    /// Each stage with its seconds, in order.
    pub fn iter(&self) -> impl Iterator<Item = (TimedStage, f64)> + '_ {
        self.0.iter().copied()
    }

    /// The seconds of `stage`, if it ran.
    pub fn of(&self, stage: TimedStage) -> Option<f64> {
        self.iter().find(|(s, _)| *s == stage).map(|(_, t)| t)
    }
}

/// The start of a stage's timing; [`StageTimes::stop`] records it.
#[derive(Debug, Clone, Copy)]
#[must_use = "a stopwatch records nothing until StageTimes::stop takes it"]
pub struct Stopwatch {
    stage: TimedStage,
    started: Instant,
}

impl Stopwatch {
    /// Starts timing `stage` now.
    pub fn start(stage: TimedStage) -> Self {
        Stopwatch {
            stage,
            started: Instant::now(),
        }
    }

    /// Seconds since it started.
    pub fn elapsed_s(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stage_names_read_back_and_times_add_up() {
        for stage in [
            TimedStage::Dem,
            TimedStage::Coating,
            TimedStage::Replica(0),
            TimedStage::Replica(11),
            TimedStage::Combination,
        ] {
            assert_eq!(TimedStage::from_name(&stage.name()), Some(stage));
        }
        assert_eq!(TimedStage::Replica(2).name(), "replica 3");
        assert_eq!(TimedStage::from_name("replica 0"), None);
        assert_eq!(TimedStage::from_name("report"), None);

        let mut times = StageTimes::default();
        times.add(TimedStage::Dem, 2.0);
        times.add(TimedStage::Coating, 1.0);
        times.add(TimedStage::Dem, 0.5);
        let json = serde_json::to_string(&times).expect("serialises");
        assert_eq!(json, r#"[["DEM",2.5],["coating",1.0]]"#);
        let back: StageTimes = serde_json::from_str(&json).expect("reads back");
        assert_eq!(back, times);
        times.keep_only(TimedStage::Dem);
        assert_eq!(times.of(TimedStage::Dem), Some(2.5));
        assert_eq!(times.of(TimedStage::Coating), None);
        let bad = serde_json::from_str::<StageTimes>(r#"[["lunch",1.0]]"#).expect_err("unknown");
        assert!(bad.to_string().contains("unknown stage `lunch`"), "{bad}");
    }
}
