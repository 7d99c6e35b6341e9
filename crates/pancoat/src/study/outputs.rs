//! The output folder: what each command writes there, and the rule that a
//! run never overwrites an earlier run's outputs unless told to (`--force`).

use std::path::Path;

use anyhow::bail;
use pancoat_trajectory::partial_path;

use super::checkpoint::{stage_of, PipelineStage, CHECKPOINT_FILE};

/// The files `pancoat simulate` writes.
pub const SIMULATE_OUTPUTS: [&str; 3] = ["trajectory.pctraj", "diagnostics.csv", CHECKPOINT_FILE];

/// The files `pancoat run` writes (beside its CSV series).
pub const RUN_OUTPUTS: [&str; 6] = [
    "trajectory.pctraj",
    "diagnostics.csv",
    "coating.json",
    "results.json",
    "report.html",
    CHECKPOINT_FILE,
];

/// The files `pancoat coat` writes (beside its CSV series).
pub const COAT_OUTPUTS: [&str; 1] = ["coating.json"];

/// The files `pancoat sweep` writes.
pub const SWEEP_OUTPUTS: [&str; 2] = ["sweep.json", "sweep.csv"];

/// The files `pancoat reproduce` writes (beside one run folder per shape).
pub const REPRODUCE_OUTPUTS: [&str; 2] = ["reproduction.md", "reproduction.json"];

/// What `pancoat design` writes at the top of its folder (each point's
/// folder under `points/` is resumed, not claimed).
pub const DESIGN_OUTPUTS: [&str; 3] = ["results.json", "design.csv", "report.html"];

/// Refuses to write into `out` when it already holds any of `names` (or an
/// unfinished run's checkpoint), unless `force`; with `force`, a stale
/// checkpoint and partial trajectory are removed so that `pancoat resume`
/// cannot mistake them for the new run's. The error says what is there and
/// what to do.
pub fn claim_output_folder(out: &Path, names: &[&str], force: bool) -> anyhow::Result<()> {
    let checkpoint = out.join(CHECKPOINT_FILE);
    if force {
        for stale in [
            checkpoint.clone(),
            partial_path(&out.join("trajectory.pctraj")),
        ] {
            if stale.exists() {
                std::fs::remove_file(&stale).map_err(|e| {
                    anyhow::anyhow!("cannot remove {} (--force): {e}", stale.display())
                })?;
            }
        }
        return Ok(());
    }
    if checkpoint.exists() && stage_of(out) != Some(PipelineStage::Finished) {
        bail!(
            "{} holds an unfinished run ({CHECKPOINT_FILE}): continue it with `pancoat resume {}`, or give --force to start again there",
            out.display(),
            out.display()
        );
    }
    let present: Vec<&str> = names
        .iter()
        .copied()
        .filter(|name| out.join(name).exists())
        .collect();
    if !present.is_empty() {
        bail!(
            "{} already holds pancoat outputs ({}); give --force to overwrite them, or choose another --out",
            out.display(),
            present.join(", ")
        );
    }
    Ok(())
}
