//! Helpers shared by the coating tests.
#![allow(dead_code)]

use glam::{DQuat, DVec3};
use pancoat_coating::rng::SplitMix64;
use pancoat_coating::{Coater, CoatingOptions, Scene, ShapeModel, SpraySetup, TabletMaps};
use pancoat_geometry::{builtin_tablet, Pose, TabletShape};

/// Frame interval used throughout, s.
pub const DT: f64 = 0.05;

/// A built-in tablet's shape model.
pub fn model(name: &str) -> ShapeModel {
    let tablet = builtin_tablet(name)
        .expect("built-in")
        .build()
        .expect("builds");
    ShapeModel::new(name, tablet.mesh).expect("valid mesh")
}

/// The flat tablet's diameter and thickness, m.
pub fn flat_dimensions() -> (f64, f64) {
    match builtin_tablet("flat").expect("built-in").shape {
        TabletShape::FlatFaced {
            diameter_mm,
            thickness_mm,
        } => (diameter_mm * 1e-3, thickness_mm * 1e-3),
        _ => unreachable!("flat is flat-faced"),
    }
}

/// A coater for `tablets` tablets of one shape.
pub fn coater(shape: ShapeModel, tablets: usize, setups: Vec<SpraySetup>) -> Coater {
    coater_keeping(shape, tablets, setups, TabletMaps::Auto)
}

/// A coater for `tablets` tablets of one shape, keeping the per-tablet
/// maps as `tablet_maps` says.
pub fn coater_keeping(
    shape: ShapeModel,
    tablets: usize,
    setups: Vec<SpraySetup>,
    tablet_maps: TabletMaps,
) -> Coater {
    let scene = Scene::new(vec![shape], vec![0; tablets]).expect("scene");
    Coater::new(
        scene,
        setups,
        CoatingOptions {
            frame_interval_s: DT,
            pan: None,
            tablet_maps,
        },
    )
    .expect("coater")
}

/// The rotation that turns the tablet axis (local z) to world +y (up) and
/// then tilts it by `gamma` about the pan axis z: its axis then makes angle
/// gamma with the upward vertical.
pub fn tilted(gamma: f64) -> DQuat {
    DQuat::from_rotation_z(gamma) * DQuat::from_rotation_x(-std::f64::consts::FRAC_PI_2)
}

/// A uniformly random rotation (Shoemake's method).
pub fn random_rotation(rng: &mut SplitMix64) -> DQuat {
    let (u1, u2, u3) = (rng.next_f64(), rng.next_f64(), rng.next_f64());
    pancoat_geometry::uniform_rotation(u1, u2, u3)
}

/// A random bed: tablets on a jittered lattice in a slab below the nozzle
/// (centres `spacing` apart, several layers), randomly turned.
pub fn random_bed(
    rng: &mut SplitMix64,
    spacing: f64,
    per_side: usize,
    layers: usize,
    top_y: f64,
) -> Vec<Pose> {
    let mut poses = Vec::new();
    let half = (per_side as f64 - 1.0) / 2.0;
    for layer in 0..layers {
        for i in 0..per_side {
            for k in 0..per_side {
                let jitter = DVec3::new(
                    rng.next_f64() - 0.5,
                    rng.next_f64() - 0.5,
                    rng.next_f64() - 0.5,
                ) * 0.3
                    * spacing;
                let position = DVec3::new(
                    (i as f64 - half) * spacing,
                    top_y - layer as f64 * spacing,
                    (k as f64 - half) * spacing,
                ) + jitter;
                poses.push(Pose {
                    position,
                    orientation: random_rotation(rng),
                });
            }
        }
    }
    poses
}

/// Volume on the caps and on the bands of tablet `tablet` (Sum h_j A_j).
pub fn cap_band_volumes(coater: &Coater, setup: usize, tablet: usize) -> (f64, f64) {
    let scene = coater.scene();
    let shape = scene.shape_of(tablet);
    let first = scene.global_id(tablet, 0) as usize;
    let map = coater
        .thickness(setup)
        .expect("the tests keep the per-tablet maps");
    let thickness = &map[first..first + shape.triangle_count()];
    let mut volumes = (0.0, 0.0);
    for (j, h) in thickness.iter().enumerate() {
        let volume = h * shape.triangle_areas_m2[j];
        if shape.is_cap[j] {
            volumes.0 += volume;
        } else {
            volumes.1 += volume;
        }
    }
    volumes
}
