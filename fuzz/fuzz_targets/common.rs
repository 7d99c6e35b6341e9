//! What the targets share: a file for the input, as the readers take paths.

use std::path::PathBuf;

/// Writes `data` to a file of this process named `name` (in /dev/shm when
/// there is one) and returns its path.
pub fn input_file(name: &str, data: &[u8]) -> PathBuf {
    let dir = if std::path::Path::new("/dev/shm").is_dir() {
        PathBuf::from("/dev/shm")
    } else {
        std::env::temp_dir()
    };
    let path = dir.join(format!("pancoat-fuzz-{}-{name}", std::process::id()));
    std::fs::write(&path, data).expect("the fuzz input is written");
    path
}
