//! `pancoat run [CONFIG.toml] --out DIR`: the main job (see
//! [`pancoat::study::run`]): fill, settle and rotate the pan, coat the
//! trajectory with every spray set-up, analyse, and write `coating.json`,
//! `results.json` and `report.html`. With `--engine lammps|liggghts` the
//! DEM is the deck of `pancoat export` run by that engine in `DIR/deck`;
//! with `--trajectory FILE`, a trajectory or dump made elsewhere (a
//! cluster run of a deck) is coated and reported without a DEM.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use pancoat::config::StudyOverrides;
use pancoat::study::checkpoint::DEFAULT_CHECKPOINT_EVERY_S;
use pancoat::study::outputs::{claim_output_folder, RUN_OUTPUTS};
use pancoat::study::run::summary;
use pancoat::study::{DemOptions, RunOptions, Study};

use anyhow::bail;
use pancoat::decks::{run_deck, write_deck, Engine, IMPORT_FILE};

use crate::cli::import::ImportArgs;
use crate::cli::terminal::Terminal;
use crate::cli::{checkpoint_interval, StudyFlags};

/// Arguments of `pancoat run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Study config (TOML); default: the study's set-up (1000 biconvex
    /// tablets, Table 2, spray angles 30 and 60 degrees).
    pub config: Option<PathBuf>,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub study: StudyFlags,
    /// Independent beds (seeds `seed`, `seed + 1`, ...), each run in
    /// `DIR/replica-K`; the numbers are their mean with a standard error
    /// that holds for a rerun (overrides `replicas`).
    #[arg(long, value_name = "N")]
    pub replicas: Option<usize>,
    /// Reuse `DIR/trajectory.pctraj` when it exists instead of simulating.
    #[arg(long)]
    pub reuse_trajectory: bool,
    /// Wall seconds between checkpoints (`pancoat resume DIR` continues a
    /// killed run from the last one); 0: at every output interval.
    #[arg(long, value_name = "SECONDS", default_value_t = DEFAULT_CHECKPOINT_EVERY_S)]
    pub checkpoint_every: f64,
    /// Overwrite the outputs of an earlier run in the output folder.
    #[arg(long)]
    pub force: bool,
    /// No progress bars (for scripts).
    #[arg(long)]
    pub quiet: bool,
    /// The DEM: `builtin` (pancoat's own), or `lammps` / `liggghts`: the
    /// deck of `pancoat export` written to `DIR/deck` and run there by the
    /// engine (Debian's `lammps`, `liggghts`, `openmpi-bin`), its dump then
    /// coated and reported. A stopped engine run starts again from the
    /// start.
    #[arg(long, default_value = "builtin", value_parser = ["builtin", "lammps", "liggghts"])]
    pub engine: String,
    /// MPI ranks of `--engine lammps|liggghts` (mpirun).
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub ranks: usize,
    /// Coat and report this trajectory instead of running a DEM: a
    /// `.pctraj`, `.csv` or LAMMPS/LIGGGHTS dump (e.g. `out/tablets.dump.gz`
    /// of a deck run on a cluster, with `--import-config DECK/import.toml`).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["reuse_trajectory"])]
    pub trajectory: Option<std::path::PathBuf>,
    #[command(flatten)]
    pub import: ImportArgs,
}

/// The engine of `--engine`, `None` for the built-in DEM.
fn engine_of(name: &str) -> Option<Engine> {
    match name {
        "lammps" => Some(Engine::Lammps),
        "liggghts" => Some(Engine::Liggghts),
        _ => None,
    }
}

/// Runs `pancoat run`.
pub fn run(args: RunArgs) -> anyhow::Result<()> {
    let started = Instant::now();
    let overrides = StudyOverrides {
        replicas: args.replicas,
        ..args.study.overrides()
    };
    let study = Study::load(args.config.as_deref(), &overrides)?;
    let engine = engine_of(&args.engine);
    if args.trajectory.is_some() || engine.is_some() {
        return run_elsewhere(&args, &study, engine, started);
    }
    if args.ranks != 1 {
        bail!("--ranks {}: pancoat's own DEM runs on threads (RAYON_NUM_THREADS); --ranks is for --engine lammps|liggghts", args.ranks);
    }
    let reused = args.reuse_trajectory
        && ["trajectory.pctraj", "replica-1/trajectory.pctraj"]
            .iter()
            .any(|t| args.out.join(t).exists());
    // Reusing a trajectory is consent to coating it again in its folder.
    claim_output_folder(&args.out, &RUN_OUTPUTS, args.force || reused)?;
    let options = RunOptions {
        reuse_trajectory: args.reuse_trajectory,
        dem_engine: None,
        dem: DemOptions {
            checkpoint_every_s: Some(checkpoint_interval(args.checkpoint_every)?),
            ..DemOptions::default()
        },
    };
    let results = study.run(&args.out, &options, &mut Terminal::new(args.quiet))?;
    print!(
        "{}",
        summary(&args.out, &results, started.elapsed().as_secs_f64())
    );
    Ok(())
}

/// `pancoat run --engine lammps|liggghts` or `--trajectory FILE`: the
/// trajectory made elsewhere, converted to `DIR/trajectory.pctraj`, then
/// coated, analysed and reported as a run of the built-in engine is.
fn run_elsewhere(
    args: &RunArgs,
    study: &Study,
    engine: Option<Engine>,
    started: Instant,
) -> anyhow::Result<()> {
    if study.config().replicas > 1 {
        bail!(
            "`replicas` = {}: --engine and --trajectory give one bed; run each seed as its own run",
            study.config().replicas
        );
    }
    if args.ranks == 0 {
        bail!("--ranks 0: give 1 or more MPI ranks");
    }
    claim_output_folder(&args.out, &RUN_OUTPUTS, args.force)?;
    std::fs::create_dir_all(&args.out)?;
    let trajectory = args.out.join("trajectory.pctraj");
    let dem_engine = match (&args.trajectory, engine) {
        (Some(file), _) => {
            crate::cli::import::convert_trajectory(file, &trajectory, &args.import)?;
            format!("imported from {}", file.display())
        }
        (None, None) => bail!("give --trajectory FILE or --engine lammps|liggghts"),
        (None, Some(engine)) => {
            let deck = args.out.join("deck");
            for warning in write_deck(study, engine, &deck)?.warnings {
                eprintln!("warning: {warning}");
            }
            eprintln!(
                "running the {} deck in {} on {} rank(s)",
                engine.name(),
                deck.display(),
                args.ranks
            );
            let run = run_deck(&deck, engine, args.ranks)?;
            let mut import = args.import.clone();
            import.import_config = Some(deck.join(IMPORT_FILE));
            crate::cli::import::convert_trajectory(&run.dump, &trajectory, &import)?;
            run.description
        }
    };
    let options = RunOptions {
        reuse_trajectory: true,
        dem_engine: Some(dem_engine),
        dem: DemOptions::default(),
    };
    let results = study.run(&args.out, &options, &mut Terminal::new(args.quiet))?;
    print!(
        "{}",
        summary(&args.out, &results, started.elapsed().as_secs_f64())
    );
    Ok(())
}
