//! Config fixtures: every file in `tests/configs/good` is accepted, every
//! config of the bad-input corpus (`tests/bad-input/config` at the
//! repository root) is refused before any work with the error its first line
//! (`# error: ...`) names.

use std::path::{Path, PathBuf};
use std::process::Command;

fn fixtures(kind: &str) -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = match kind {
        "bad" => root.join("../../tests/bad-input/config"),
        _ => root.join("tests/configs").join(kind),
    };
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("fixture folder")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

fn check(path: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_pancoat"))
        .args(["config", "--check"])
        .arg(path)
        .output()
        .expect("pancoat runs")
}

#[test]
fn good_configs_are_accepted() {
    let files = fixtures("good");
    assert!(files.len() >= 5);
    for path in files {
        let output = check(&path);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(output.status.success(), "{}: {stderr}", path.display());
        let stdout = String::from_utf8_lossy(&output.stdout);
        assert!(stdout.contains("[[spray]]"), "{}", path.display());
    }
}

#[test]
fn bad_configs_are_refused_with_the_named_error() {
    let files = fixtures("bad");
    assert!(files.len() >= 10);
    for path in files {
        let text = std::fs::read_to_string(&path).expect("readable");
        let expected = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("# error: "))
            .unwrap_or_else(|| panic!("{}: first line must be `# error: ...`", path.display()));
        let output = check(&path);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(
            output.status.code(),
            Some(1),
            "{}: {stderr}",
            path.display()
        );
        assert!(
            stderr.contains(expected),
            "{}: expected `{expected}` in: {stderr}",
            path.display()
        );
        assert!(stderr.contains("error:"), "{stderr}");
        let name = path.file_name().and_then(|n| n.to_str()).expect("name");
        assert!(!stderr.contains("panicked"), "{name} panicked: {stderr}");
    }
}
