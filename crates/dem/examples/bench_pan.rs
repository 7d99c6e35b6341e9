//! Sphere-steps per second on the study's case: 1000 flat tablets of 7
//! spheres (the LIGGGHTS anchor template) in the 35.8 mm x 150 mm pan at
//! 20 rpm, filled and settled at the quick preset's stiffness, then timed
//! while rotating with 1 and 2 threads (medians of several repeats). With
//! `--spheres`, 7000 loose spheres of the template's radius instead (the
//! anchors' `liggghts_spheres` case).
//!
//! ```text
//! cargo run --release -p pancoat-dem --example bench_pan -- \
//!     [--steps N] [--repeats N] [--dt S] [--stiffness X] [--skin F] [--inner-share F] [--spheres] \
//!     [--tablets N] [--state FILE] [--threads 1,2] [--walls exact|mesh] \
//!     [--baffles N] [--segments N]
//! ```
//!
//! `--walls mesh` times the pan as a triangle mesh of the same cylinder
//! (`--segments` facets round, default 128), `--baffles N` with N straight
//! baffles (8 mm high, 2 mm thick; a mesh pan).
//!
//! `--shape NAME` times a built-in tablet with its own fitted clump instead
//! of the flat tablet with the anchor template. `--tablets N` runs N bodies in a pan scaled by `(N / 1000)^(1/3)` (the
//! same fill); `--state FILE` keeps the carried-over bed in FILE and reads
//! it back on the next run; `--threads 1,2` lists the thread counts.
//! `--inner-share` sets `dem.inner_skin_share` of the timed steps (0: every
//! listed pair tested at every step).
//! `--stiffness` (default: the quick preset's 1e-3) is the factor on the
//! Young's moduli of the timed rotation; 1 is the study's E 5 GPa / 210 GPa,
//! reached from the settled bed by `Simulation::carry_over` (stiffness
//! ramped in steps of 10). `--dt` (default: the quick preset's 2.5e-5 s) is
//! the timed time step; the study's is 1e-6 s. Each thread count prints one
//! line `pancoat case=.. threads=.. wall_s=.. cpu_s=.. sphere_steps_per_s=..
//! contacts=..` (medians; contacts sampled every 1000 steps).

use std::time::Instant;

use pancoat_dem::{
    DemConfig, MaterialsConfig, PanConfig, ShapeTemplate, Simulation, SimulationSetup,
};
use pancoat_geometry::clump::read_template;
use pancoat_geometry::{builtin_tablet, ClumpSphere};

const TEMPLATE: &str = "0 0 0 1.52e-3
2.495e-3 0 0 1.52e-3
1.2475e-3 2.160733e-3 0 1.52e-3
-1.2475e-3 2.160733e-3 0 1.52e-3
-2.495e-3 0 0 1.52e-3
-1.2475e-3 -2.160733e-3 0 1.52e-3
1.2475e-3 -2.160733e-3 0 1.52e-3
";

/// The command line.
#[derive(Debug)]
struct Options {
    steps: u64,
    repeats: usize,
    dt_s: Option<f64>,
    stiffness: Option<f64>,
    skin: Option<f64>,
    inner_share: Option<f64>,
    spheres: bool,
    state: Option<std::path::PathBuf>,
    threads: Vec<usize>,
    scale: Option<usize>,
    shape: Option<String>,
    mesh: bool,
    baffles: usize,
    segments: Option<usize>,
}

fn options() -> Result<Options, String> {
    let mut options = Options {
        steps: 2000,
        repeats: 3,
        dt_s: None,
        stiffness: None,
        skin: None,
        inner_share: None,
        spheres: false,
        state: None,
        threads: vec![1, 2],
        scale: None,
        shape: None,
        mesh: false,
        baffles: 0,
        segments: None,
    };
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        if flag == "--spheres" {
            options.spheres = true;
            continue;
        }
        let value = args.next().ok_or_else(|| format!("{flag} needs a value"))?;
        let number = |v: &str| {
            v.parse::<f64>()
                .map_err(|_| format!("{flag} {v}: not a number"))
        };
        match flag.as_str() {
            "--steps" => options.steps = number(&value)? as u64,
            "--repeats" => options.repeats = (number(&value)? as usize).max(1),
            "--dt" => options.dt_s = Some(number(&value)?),
            "--stiffness" => options.stiffness = Some(number(&value)?),
            "--skin" => options.skin = Some(number(&value)?),
            "--inner-share" => options.inner_share = Some(number(&value)?),
            "--state" => options.state = Some(value.into()),
            "--tablets" => options.scale = Some(number(&value)? as usize),
            "--shape" => options.shape = Some(value),
            "--walls" => {
                options.mesh = match value.as_str() {
                    "mesh" => true,
                    "exact" => false,
                    _ => return Err(format!("--walls {value}: use exact or mesh")),
                }
            }
            "--baffles" => options.baffles = number(&value)? as usize,
            "--segments" => options.segments = Some(number(&value)? as usize),
            "--threads" => {
                options.threads = value
                    .split(',')
                    .map(|v| number(v).map(|n| (n as usize).max(1)))
                    .collect::<Result<_, _>>()?
            }
            _ => return Err(format!("unknown option {flag}")),
        }
    }
    Ok(options)
}

/// User plus system CPU time of this process so far, s (Linux
/// `/proc/self/stat`, in USER_HZ = 100 ticks per second); `NaN` elsewhere.
fn cpu_seconds() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return f64::NAN;
    };
    let after_name = stat.rsplit(')').next().unwrap_or("");
    let fields: Vec<&str> = after_name.split_whitespace().collect();
    let ticks = |k: usize| fields.get(k).and_then(|f| f.parse::<f64>().ok());
    match (ticks(11), ticks(12)) {
        (Some(user), Some(system)) => (user + system) / 100.0,
        _ => f64::NAN,
    }
}

/// The process's peak resident memory, MB (Linux `/proc/self/status`
/// `VmHWM`); `NaN` elsewhere.
fn peak_rss_mb() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|line| line.strip_prefix("VmHWM:"))
        .and_then(|rest| {
            rest.trim()
                .trim_end_matches("kB")
                .trim()
                .parse::<f64>()
                .ok()
        })
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

/// One timed run: wall s, CPU s, mean contacts.
fn timed_run(sim: &mut Simulation, steps: u64) -> (f64, f64, f64) {
    let (mut wall, mut contacts, mut samples) = (0.0, 0.0, 0.0);
    let cpu_start = cpu_seconds();
    let mut done = 0;
    while done < steps {
        let chunk = (steps - done).min(1000);
        let t0 = Instant::now();
        sim.run_steps(chunk);
        wall += t0.elapsed().as_secs_f64();
        done += chunk;
        contacts += sim.diagnostics().contacts as f64;
        samples += 1.0;
    }
    (wall, cpu_seconds() - cpu_start, contacts / samples)
}

/// Fills and settles `setup` at its own stiffness, then carries the bed
/// over to `timed`'s stiffness and time step.
fn carried_over_bed(
    setup: &SimulationSetup,
    timed: &SimulationSetup,
) -> Result<Simulation, Box<dyn std::error::Error>> {
    let mut sim = Simulation::new(setup)?;
    let started = Instant::now();
    sim.fill(&mut |_| {})?;
    let settled = sim.settle(&mut |_| {})?;
    sim.carry_over(timed, &mut |_| {})?;
    eprintln!(
        "filled, settled ({settled}) and carried over to stiffness x{} in {:.1} s wall, {:.2} s simulated, {} steps",
        timed.dem.stiffness(),
        started.elapsed().as_secs_f64(),
        sim.bed.time_s,
        sim.bed.step_count
    );
    Ok(sim)
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let options = options()?;
    let materials = MaterialsConfig::default();
    let spheres: Vec<ClumpSphere> = read_template(TEMPLATE, "tablet7")?;
    let (shape, count, case) = if options.spheres {
        let sphere = ShapeTemplate::sphere(spheres[0].radius, materials.tablet.density_kg_m3)?;
        (sphere, 7000, "spheres")
    } else {
        let name = options.shape.as_deref().unwrap_or("flat");
        let tablet = builtin_tablet(name)
            .ok_or("no such built-in tablet")?
            .build()?;
        // The anchor template for the flat tablet, else the tablet's own
        // fitted clump (as `pancoat simulate` uses).
        let template = options.shape.is_none().then_some(spheres.as_slice());
        let clump = ShapeTemplate::from_tablet(&tablet, template, materials.tablet.density_kg_m3)?;
        (clump, 1000, "tablets")
    };
    // `--tablets N`: N bodies in a pan scaled by (N / base)^(1/3) in
    // radius and length, so the fill (and the bed's depth over the pan's
    // size) stays that of the base case.
    let (count, pan) = match options.scale {
        Some(tablets) => {
            let factor = (tablets as f64 / count as f64).cbrt();
            let base = PanConfig::default();
            let pan = PanConfig {
                radius_mm: base.radius_mm * factor,
                length_mm: base.length_mm * factor,
                ..base
            };
            (tablets.max(1), pan)
        }
        None => (count, PanConfig::default()),
    };
    let pan = PanConfig {
        walls: options.mesh.then_some(pancoat_dem::WallModel::Mesh),
        baffles: options.baffles,
        mesh_segments: options.segments.unwrap_or(pan.mesh_segments),
        ..pan
    };
    let walls = match (options.baffles, pan.wall_model()) {
        (0, pancoat_dem::WallModel::Exact) => "exact".to_string(),
        (0, pancoat_dem::WallModel::Mesh) => format!("mesh{}", pan.mesh_segments),
        (n, _) => format!("mesh{}+{n}baffles", pan.mesh_segments),
    };
    let mut dem = DemConfig::default();
    if let Some(skin) = options.skin {
        dem.skin_fraction = Some(skin);
    }
    let setup = SimulationSetup::single_shape(shape, count, pan, materials, dem, 1);
    let mut timed = setup.clone();
    timed.dem.stiffness_scale = options.stiffness;
    timed.dem.time_step_s = options.dt_s;
    let cached = options.state.as_ref().filter(|path| path.exists());
    let mut sim = match cached {
        Some(path) => {
            // The whole state is serialised (forces and pair list included),
            // so the read bed steps on exactly as the saved one would.
            let sim: Simulation = serde_json::from_slice(&std::fs::read(path)?)?;
            eprintln!("read the carried-over bed from {}", path.display());
            sim
        }
        None => {
            let sim = carried_over_bed(&setup, &timed)?;
            if let Some(path) = &options.state {
                std::fs::write(path, serde_json::to_vec(&sim)?)?;
            }
            sim
        }
    };
    if let (Some(skin), Some(_)) = (options.skin, cached) {
        // A read bed keeps its own skin unless told otherwise.
        let max_radius = sim.bed.spheres.radius.iter().copied().fold(0.0, f64::max);
        sim.model.dem.skin_fraction = Some(skin);
        sim.bed.neighbours.skin_m = skin * max_radius;
    }
    if options.inner_share.is_some() {
        sim.model.dem.inner_skin_share = options.inner_share;
    }
    sim.start_rotation();
    let builds_before = sim.bed.neighbours.builds;
    sim.run_steps(options.steps);
    let warmup_builds = sim.bed.neighbours.builds - builds_before;
    let sphere_count = sim.bed.spheres.len() as f64;
    for &threads in &options.threads {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()?;
        let runs: Vec<(f64, f64, f64)> = (0..options.repeats)
            .map(|_| {
                let mut copy = sim.clone();
                pool.install(|| timed_run(&mut copy, options.steps))
            })
            .collect();
        let wall = median(runs.iter().map(|r| r.0).collect());
        let cpu = median(runs.iter().map(|r| r.1).collect());
        let contacts = median(runs.iter().map(|r| r.2).collect());
        println!(
            "pancoat case={case} walls={walls} tablets={count} threads={threads} wall_s={wall:.3} cpu_s={cpu:.3} sphere_steps_per_s={:.4e} contacts={contacts:.0} steps={} repeats={} peak_rss_mb={:.1}",
            sphere_count * options.steps as f64 / wall,
            options.steps,
            options.repeats,
            peak_rss_mb()
        );
    }
    eprintln!(
        "time step {:e} s, stiffness x{}, {} spheres, {} listed pairs, {warmup_builds} rebuilds in {} warm-up steps",
        sim.model.dt_s,
        timed.dem.stiffness(),
        sim.bed.spheres.len(),
        sim.bed.neighbours.pairs.len(),
        options.steps,
    );
    Ok(())
}
