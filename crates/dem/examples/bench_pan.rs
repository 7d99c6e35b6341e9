//! Sphere-steps per second on the study's case: 1000 flat tablets of 7
//! spheres (the LIGGGHTS anchor template) in the 35.8 mm x 150 mm pan at
//! 20 rpm, filled and settled at reduced stiffness, then timed while
//! rotating with 1 and 2 threads (medians of several repeats).
//!
//! `cargo run --release -p pancoat-dem --example bench_pan -- [STEPS] [REPEATS] [DT_S] [SKIN]`
//!
//! `DT_S` (default: the quick preset's 2.5e-5 s) is the time step of the
//! timed rotation; 1e-6 s is the study's (the bed keeps the quick preset's
//! stiffness either way). `SKIN` is the Verlet skin over the sphere radius
//! (default 0.3).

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

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let steps: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(2000);
    let repeats: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(3);
    let timed_dt: Option<f64> = args.get(3).and_then(|s| s.parse().ok());
    let skin: Option<f64> = args.get(4).and_then(|s| s.parse().ok());
    let tablet = builtin_tablet("flat").ok_or("no flat tablet")?.build()?;
    let spheres: Vec<ClumpSphere> = read_template(TEMPLATE, "tablet7")?;
    let materials = MaterialsConfig::default();
    let shape =
        ShapeTemplate::from_tablet(&tablet, Some(&spheres), materials.tablet.density_kg_m3)?;
    let mut dem = DemConfig::default();
    if let Some(skin) = skin {
        dem.skin_fraction = skin;
    }
    let setup = SimulationSetup::single_shape(shape, 1000, PanConfig::default(), materials, dem, 1);
    let mut sim = Simulation::new(&setup)?;
    let started = Instant::now();
    sim.fill(&mut |_| {})?;
    let settled = sim.settle(&mut |_| {});
    eprintln!(
        "filled and settled ({settled}) in {:.1} s wall, {:.2} s simulated, {} steps",
        started.elapsed().as_secs_f64(),
        sim.time_s,
        sim.step_count
    );
    sim.start_rotation();
    if let Some(dt) = timed_dt {
        sim.dt_s = dt.min(sim.dt_s);
    }
    let builds_before = sim.neighbours.builds;
    sim.run_steps(steps);
    let warmup_builds = sim.neighbours.builds - builds_before;
    let spheres_count = sim.spheres.len() as f64;
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()?;
        let mut rates: Vec<f64> = (0..repeats)
            .map(|_| {
                let mut copy = sim.clone();
                pool.install(|| {
                    let t0 = Instant::now();
                    copy.run_steps(steps);
                    spheres_count * steps as f64 / t0.elapsed().as_secs_f64()
                })
            })
            .collect();
        rates.sort_by(f64::total_cmp);
        let median = rates[rates.len() / 2];
        println!(
            "threads {threads}: {median:.3e} sphere-steps/s (median of {repeats} x {steps} steps), {:.2} x LIGGGHTS' 5.8e6",
            median / 5.8e6
        );
    }
    println!(
        "time step {:e} s, {} spheres, {} listed pairs, {} contacts, {warmup_builds} rebuilds in {steps} warm-up steps",
        sim.dt_s,
        sim.spheres.len(),
        sim.neighbours.pairs.len(),
        sim.diagnostics().contacts,
    );
    Ok(())
}
