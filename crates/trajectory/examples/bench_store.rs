//! Times the `.pctraj` store at the study's size (1200 frames of 1000
//! tablets): `cargo run --release -p pancoat-trajectory --example bench_store`.
//! Prints the file size and medians; not run by tests.

use std::time::Instant;

use glam::{DQuat, DVec3};
use pancoat_geometry::Pose;
use pancoat_trajectory::{
    builtin_shape_record, Frame, TrajectoryHeader, TrajectoryReader, TrajectoryWriter,
};

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (tablets, frames) = (1000usize, 1200usize);
    let header = TrajectoryHeader {
        pancoat_version: env!("CARGO_PKG_VERSION").into(),
        config_hash: String::new(),
        seed: 0,
        shapes: vec![builtin_shape_record("flat")?],
        tablet_shapes: vec![0; tablets],
        pan: None,
        frame_interval_s: 0.05,
        source: "bench_store".into(),
    };
    let path = std::env::temp_dir().join("pancoat-bench-store.pctraj");
    let poses: Vec<Pose> = (0..tablets)
        .map(|i| Pose {
            position: DVec3::new(i as f64 * 1e-4, -0.02, 0.0),
            orientation: DQuat::from_rotation_z(i as f64),
        })
        .collect();
    let start = Instant::now();
    let mut writer = TrajectoryWriter::create(&path, &header)?;
    for k in 0..frames {
        let frame = Frame {
            time_s: 0.05 * k as f64,
            poses: poses.clone(),
            velocities: None,
            angular_velocities: None,
        };
        writer.append(&frame)?;
    }
    writer.finish()?;
    let write_s = start.elapsed().as_secs_f64();
    let size = std::fs::metadata(&path)?.len();
    let mut reader = TrajectoryReader::open(&path)?;
    let mut times = Vec::new();
    for k in 0..200 {
        let index = (k * 7919) % frames;
        let t = Instant::now();
        let frame = reader.read_frame(index)?;
        times.push(t.elapsed().as_secs_f64());
        assert_eq!(frame.poses.len(), tablets);
    }
    println!("{frames} frames x {tablets} tablets: {:.1} MB, write {:.2} s, random read_frame median {:.3} ms", size as f64 / 1e6, write_s, median(times) * 1e3);
    std::fs::remove_file(&path)?;
    Ok(())
}
