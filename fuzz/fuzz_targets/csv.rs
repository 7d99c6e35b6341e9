//! The CSV pose importer.
#![no_main]

mod common;

use libfuzzer_sys::fuzz_target;
use pancoat::trajectory::{load_trajectory_with_report, ImportOptions, InputFormat, ShapeChoice};

fuzz_target!(|data: &[u8]| {
    let path = common::input_file("input.csv", data);
    let options = ImportOptions {
        format: Some(InputFormat::Csv),
        shape: Some(ShapeChoice::Builtin("flat".into())),
        ..ImportOptions::default()
    };
    let _ = load_trajectory_with_report(&path, &options);
});
