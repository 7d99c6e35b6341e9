//! The `.pctraj` reader: open, then read every frame.
#![no_main]

mod common;

use libfuzzer_sys::fuzz_target;
use pancoat::trajectory::TrajectoryReader;

fuzz_target!(|data: &[u8]| {
    let path = common::input_file("input.pctraj", data);
    if let Ok(mut reader) = TrajectoryReader::open(&path) {
        for k in 0..reader.frame_count() {
            let _ = reader.read_frame(k);
        }
        let _ = reader.truncation();
    }
});
