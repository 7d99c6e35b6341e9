//! The STL and OBJ readers: the same bytes as either, then the tablet built
//! from a mesh that reads.
#![no_main]

mod common;

use libfuzzer_sys::fuzz_target;
use pancoat::geometry::{import_mesh, ClumpOptions, ImportOptions, Tablet};

fuzz_target!(|data: &[u8]| {
    for name in ["input.stl", "input.obj"] {
        let path = common::input_file(name, data);
        if let Ok(mesh) = import_mesh(&path, ImportOptions::default()) {
            let clump = ClumpOptions {
                sphere_count: 3,
                ..ClumpOptions::default()
            };
            let _ = Tablet::from_mesh("fuzz", mesh, 1300.0, clump);
        }
    }
});
