//! The config loader: TOML text -> StudyConfig -> a checked Study.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pancoat::config::StudyConfig;
use pancoat::study::Study;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // Paths to other files are the mesh and clump readers' to fuzz (and may
    // name a device that never ends).
    if text.contains("_file") {
        return;
    }
    if let Ok(config) = toml::from_str::<StudyConfig>(text) {
        let _ = Study::try_from(config);
    }
});
