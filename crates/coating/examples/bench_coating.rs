//! Benchmark: frames per second of the image method and rays per second of
//! the ray sampler on a 1000-tablet bed (biconvex tablets on a jittered
//! lattice filling the bottom of the study's pan, randomly turned).
//!
//! `cargo run --release -p pancoat-coating --example bench_coating`

use std::time::Instant;

use glam::{DQuat, DVec3};
use pancoat_coating::image::raster::IdBuffer;
use pancoat_coating::image::{count_zone_pixels, render_frame};
use pancoat_coating::rays::{random_zone_points, trace_zone_rays};
use pancoat_coating::rng::SplitMix64;
use pancoat_coating::{Coater, CoatingOptions, Scene, ShapeModel, SpraySetup, View};
use pancoat_geometry::{builtin_tablet, Pose};
use pancoat_trajectory::PanRecord;

const PAN: PanRecord = PanRecord {
    radius_m: 0.0358,
    length_m: 0.15,
    speed_rpm: 20.0,
};

fn random_rotation(rng: &mut SplitMix64) -> DQuat {
    let (u1, u2, u3) = (rng.next_f64(), rng.next_f64(), rng.next_f64());
    pancoat_geometry::uniform_rotation(u1, u2, u3)
}

/// 1000 tablets from the bottom of the pan upwards, 6 mm apart, jittered
/// (some overlap: a benchmark scene, not a packing).
fn bed(rng: &mut SplitMix64) -> Vec<Pose> {
    let spacing = 0.006;
    let mut poses = Vec::new();
    let mut y = -PAN.radius_m + 0.004;
    while poses.len() < 1000 {
        let mut x = -PAN.radius_m;
        while x < PAN.radius_m && poses.len() < 1000 {
            let mut z = -0.5 * PAN.length_m + 0.004;
            while z < 0.5 * PAN.length_m - 0.004 && poses.len() < 1000 {
                if x.hypot(y) < PAN.radius_m - 0.004 {
                    let jitter = DVec3::new(
                        rng.next_f64() - 0.5,
                        rng.next_f64() - 0.5,
                        rng.next_f64() - 0.5,
                    ) * 0.001;
                    poses.push(Pose {
                        position: DVec3::new(x, y, z) + jitter,
                        orientation: random_rotation(rng),
                    });
                }
                z += spacing;
            }
            x += spacing;
        }
        y += spacing;
    }
    poses
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

fn main() {
    let tablet = builtin_tablet("biconvex")
        .expect("built-in")
        .build()
        .expect("builds");
    let shape = ShapeModel::new("biconvex", tablet.mesh).expect("mesh");
    println!(
        "biconvex: {} triangles; 1000 tablets",
        shape.triangle_count()
    );
    let scene = Scene::new(vec![shape], vec![0; 1000]).expect("scene");
    let mut rng = SplitMix64::new(1);
    let poses = bed(&mut rng);
    let top = poses.iter().map(|p| p.position.y).fold(f64::MIN, f64::max);
    println!("bed top at y = {:.1} mm", top * 1e3);
    for theta in [30.0, 60.0] {
        let setup = SpraySetup::at_angle(theta);
        let geometry = setup.geometry();
        let grid = setup.zone_grid();
        let mut buffer = IdBuffer::new(grid.width, grid.height);
        let mut scratch = Vec::new();
        let view = View::Orthographic(geometry);
        let times: Vec<f64> = (0..20)
            .map(|_| {
                let start = Instant::now();
                render_frame(&mut buffer, &grid, &view, &scene, &poses);
                let counts = count_zone_pixels(&buffer, &grid, &mut scratch, None);
                std::hint::black_box(counts);
                start.elapsed().as_secs_f64()
            })
            .collect();
        println!(
            "theta {theta}: image method {} x {} pixels ({} in the zone): {:.1} frames/s (median {:.2} ms)",
            grid.width,
            grid.height,
            grid.pixels_in_zone,
            1.0 / median(times.clone()),
            1e3 * median(times)
        );
        let points = random_zone_points(
            &mut rng,
            100_000,
            geometry.semi_major_m,
            geometry.semi_minor_m,
        );
        let times: Vec<f64> = (0..5)
            .map(|_| {
                let start = Instant::now();
                let hits = trace_zone_rays(&view, &scene, &poses, &points);
                std::hint::black_box(hits);
                start.elapsed().as_secs_f64()
            })
            .collect();
        println!(
            "theta {theta}: ray sampler (cylinder), 1e5 rays per frame: {:.2e} rays/s ({} threads)",
            1e5 / median(times),
            rayon::current_num_threads()
        );
    }
    // Whole coater frames: the image method and 6 + 6 rays per set-up.
    for angles in [vec![30.0], vec![30.0, 60.0]] {
        let setups = angles.iter().map(|&a| SpraySetup::at_angle(a)).collect();
        let options = CoatingOptions {
            frame_interval_s: 0.05,
            pan: Some(PAN),
            tablet_maps: Default::default(),
        };
        let mut coater = Coater::new(scene.clone(), setups, options).expect("coater");
        let start = Instant::now();
        for frame in 0..20 {
            coater
                .add_frame(frame as f64 * 0.05, &poses)
                .expect("frame");
        }
        let per_frame = start.elapsed().as_secs_f64() / 20.0;
        println!(
            "coater, {} set-up(s) per frame: {:.1} frames/s",
            angles.len(),
            1.0 / per_frame
        );
    }
}
