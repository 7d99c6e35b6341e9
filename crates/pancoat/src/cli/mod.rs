//! What the commands share: progress on the terminal, the import flags, and
//! the parsers of typed flag values.

pub mod import;
pub mod terminal;

use anyhow::{bail, Context};
use clap::builder::{PossibleValuesParser, TypedValueParser};
use pancoat_coating::SpraySide;
use pancoat_dem::Preset;

/// `--preset quick|paper`, typed.
pub fn preset_parser() -> impl TypedValueParser<Value = Preset> {
    PossibleValuesParser::new(Preset::ALL.map(Preset::name))
        .try_map(|name| Preset::from_name(&name).ok_or("not a preset"))
}

/// The flags that replace a study config's values, shared by `pancoat run`
/// and `pancoat export lammps|liggghts`.
#[derive(Debug, clap::Args)]
pub struct StudyFlags {
    /// `quick` (reduced stiffness; the default) or `paper` (E 5 GPa, dt
    /// 1e-6 s, 60 s, as the study; hours).
    #[arg(long, value_parser = preset_parser())]
    pub preset: Option<Preset>,
    /// Number of tablets (overrides `tablets.count`).
    #[arg(long)]
    pub tablets: Option<usize>,
    /// Rotating time, s (overrides `dem.duration_s`).
    #[arg(long, value_name = "SECONDS")]
    pub duration: Option<f64>,
    /// Seed of the random filling (overrides `seed`).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Spheres in the tablet's clump (overrides `tablets.spheres`).
    #[arg(long, value_name = "N")]
    pub spheres: Option<usize>,
}

impl StudyFlags {
    /// The config's values these flags replace (the others kept).
    pub fn overrides(&self) -> pancoat::config::StudyOverrides {
        pancoat::config::StudyOverrides {
            preset: self.preset,
            tablet_count: self.tablets,
            duration_s: self.duration,
            seed: self.seed,
            spheres: self.spheres,
            ..Default::default()
        }
    }
}

/// `--tablet-maps auto|f64|f32|off`, typed.
pub fn tablet_maps_parser() -> impl TypedValueParser<Value = pancoat_coating::TabletMaps> {
    use pancoat_coating::TabletMaps;
    PossibleValuesParser::new(["auto", "f64", "f32", "off"])
        .try_map(|name| TabletMaps::from_name(&name).ok_or("not a tablet map choice"))
}

/// `--side rising|falling`, typed.
pub fn side_parser() -> impl TypedValueParser<Value = SpraySide> {
    PossibleValuesParser::new(SpraySide::ALL.map(SpraySide::name))
        .try_map(|name| SpraySide::from_name(&name).ok_or("not a side"))
}

/// `--checkpoint-every SECONDS`, checked: finite and not negative.
pub fn checkpoint_interval(seconds: f64) -> anyhow::Result<f64> {
    if !(seconds >= 0.0 && seconds.is_finite()) {
        anyhow::bail!(
            "--checkpoint-every {seconds} is out of range: give the wall seconds between checkpoints, 0 or more"
        );
    }
    Ok(seconds)
}

/// Parses `START:STOP:STEP` (inclusive of STOP within rounding) or a single
/// number, in degrees.
pub fn parse_angles(spec: &str) -> anyhow::Result<Vec<f64>> {
    let parts: Vec<&str> = spec.split(':').collect();
    let number = |s: &str| -> anyhow::Result<f64> {
        s.trim()
            .parse::<f64>()
            .with_context(|| format!("--spray-angle {spec}: `{s}` is not a number"))
    };
    let angles = match parts.as_slice() {
        [one] => vec![number(one)?],
        [start, stop, step] => {
            let (start, stop, step) = (number(start)?, number(stop)?, number(step)?);
            if step.is_nan() || step <= 0.0 || stop < start {
                bail!("--spray-angle {spec}: need START <= STOP and STEP > 0");
            }
            let count = ((stop - start) / step + 1e-9).floor() as usize + 1;
            if count > 200 {
                bail!("--spray-angle {spec}: {count} angles; at most 200 in one sweep");
            }
            (0..count).map(|k| start + k as f64 * step).collect()
        }
        _ => bail!("--spray-angle {spec}: expected START:STOP:STEP (degrees) or one angle"),
    };
    if let Some(bad) = angles.iter().find(|a| !(0.0..=90.0).contains(*a)) {
        bail!("--spray-angle {spec}: {bad} is out of range: allowed 0 to 90 degrees");
    }
    Ok(angles)
}
