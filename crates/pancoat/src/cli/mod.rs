//! What the commands share: progress on the terminal, the import flags, and
//! the parsers of typed flag values.

pub mod import;
pub mod terminal;

use clap::builder::{PossibleValuesParser, TypedValueParser};
use pancoat_coating::SpraySide;
use pancoat_dem::Preset;

/// `--preset quick|paper`, typed.
pub fn preset_parser() -> impl TypedValueParser<Value = Preset> {
    PossibleValuesParser::new(Preset::ALL.map(Preset::name))
        .try_map(|name| Preset::from_name(&name).ok_or("not a preset"))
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
