//! The LIGGGHTS/LAMMPS dump importer, per body (quaternions) and per sphere
//! (a 3-sphere template).
#![no_main]

mod common;

use libfuzzer_sys::fuzz_target;
use pancoat::geometry::ClumpSphere;
use glam::DVec3;
use pancoat::trajectory::{load_trajectory_with_report, ImportOptions, InputFormat, ShapeChoice};

fuzz_target!(|data: &[u8]| {
    let path = common::input_file("input.dump", data);
    let per_body = ImportOptions {
        format: Some(InputFormat::Dump),
        timestep_s: Some(1e-5),
        shape: Some(ShapeChoice::Builtin("flat".into())),
        ..ImportOptions::default()
    };
    let _ = load_trajectory_with_report(&path, &per_body);
    let template = [-1.0, 0.0, 1.0]
        .map(|x| ClumpSphere {
            centre: DVec3::new(x * 2e-3, 0.0, 0.0),
            radius: 1.5e-3,
        })
        .to_vec();
    let per_sphere = ImportOptions {
        template_spheres: Some(template),
        ..per_body
    };
    let _ = load_trajectory_with_report(&path, &per_sphere);
});
