//! The bad-input corpus (`tests/bad-input/`, listed in its `expected.txt`):
//! every file gives its expected error, with exit status 1, naming the file;
//! none panics, and none allocates for what a header claims (each runs
//! under a 2 GB address-space limit). Also a `.pctraj` cut and corrupted at
//! many offsets.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The corpus folder.
fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/bad-input")
}

/// `pancoat ARGS` in `dir`, under a 2 GB address-space limit.
fn pancoat_limited(dir: &Path, args: &[String]) -> Output {
    Command::new("bash")
        .arg("-c")
        .arg("ulimit -v 2000000; exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_pancoat"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("bash runs")
}

/// A run that ended with an error, not a panic nor a signal.
fn assert_refused(output: &Output, what: &str) -> String {
    let stderr = String::from_utf8_lossy(&output.stderr).to_string();
    assert_eq!(output.status.code(), Some(1), "{what}: {stderr}");
    assert!(!stderr.contains("panicked"), "{what}: {stderr}");
    assert!(
        stderr.lines().any(|l| l.starts_with("error: ")),
        "{what}: {stderr}"
    );
    stderr
}

#[test]
fn every_corpus_file_gives_its_error() {
    let dir = corpus();
    let manifest = std::fs::read_to_string(dir.join("expected.txt")).expect("expected.txt");
    let mut listed = Vec::new();
    for line in manifest
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
    {
        let parts: Vec<&str> = line.split(" | ").collect();
        let [file, arguments, expected] = parts[..] else {
            panic!("expected.txt: `{line}` is not FILE | ARGUMENTS | EXPECTED");
        };
        listed.push(file.to_string());
        let args: Vec<String> = arguments
            .split_whitespace()
            .map(|a| {
                if a == "FILE" {
                    file.to_string()
                } else {
                    a.to_string()
                }
            })
            .collect();
        let stderr = assert_refused(&pancoat_limited(&dir, &args), file);
        let stem = Path::new(file).file_name().expect("name").to_string_lossy();
        assert!(
            stderr.contains(stem.as_ref()),
            "{file}: the error does not name the file: {stderr}"
        );
        for part in expected.split(" && ") {
            assert!(stderr.contains(part), "{file}: no `{part}` in: {stderr}");
        }
    }
    // Every file of the corpus is listed.
    for kind in ["config", "csv", "dump", "mesh"] {
        for entry in std::fs::read_dir(dir.join(kind)).expect("corpus folder") {
            let name = format!(
                "{kind}/{}",
                entry.expect("entry").file_name().to_string_lossy()
            );
            assert!(listed.contains(&name), "{name} is not in expected.txt");
        }
    }
}

/// A small valid `.pctraj` (3 tablets, 4 frames) in `dir`.
fn small_trajectory(dir: &Path) -> PathBuf {
    let mut csv = String::from("time,tablet,x,y,z,qw,qx,qy,qz\n");
    for frame in 0..4 {
        for tablet in 0..3 {
            let t = f64::from(frame) * 0.05;
            let x = f64::from(tablet) * 0.01 - 0.01;
            csv.push_str(&format!("{t},{tablet},{x},-0.02,0,1,0,0,0\n"));
        }
    }
    let source = dir.join("small.csv");
    std::fs::write(&source, csv).expect("csv");
    let path = dir.join("small.pctraj");
    let output = Command::new(env!("CARGO_BIN_EXE_pancoat"))
        .arg("trajectory")
        .arg("convert")
        .arg(&source)
        .arg(&path)
        .args(["--shape", "flat"])
        .output()
        .expect("converts");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    path
}

#[test]
fn a_trajectory_cut_or_corrupted_anywhere_is_reported_not_panicked_on() {
    let dir = std::env::temp_dir().join(format!("pancoat-bad-pctraj-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    let whole = std::fs::read(small_trajectory(&dir)).expect("written");
    let len = whole.len();
    // Offsets: every byte of the preamble, then a spread over the header and
    // the frames, and the ends of each frame.
    let mut offsets: Vec<usize> = (0..40).collect();
    offsets.extend((40..len).step_by((len / 97).max(1)));
    offsets.extend([len - 1, len - 2, len - 57, len - 200]);
    let cut = dir.join("cut.pctraj");
    let flipped = dir.join("flipped.pctraj");
    let info = |path: &Path| {
        pancoat_limited(
            &dir,
            &[
                "trajectory".into(),
                "info".into(),
                path.display().to_string(),
            ],
        )
    };
    let coat = |path: &Path| {
        pancoat_limited(
            &dir,
            &[
                "coat".into(),
                path.display().to_string(),
                "--out".into(),
                dir.join("coat").display().to_string(),
                "--pixels".into(),
                "50".into(),
                "--force".into(),
            ],
        )
    };
    for &at in &offsets {
        std::fs::write(&cut, &whole[..at]).expect("cut");
        let output = info(&cut);
        // A cut after a whole frame is a shorter, readable trajectory.
        if output.status.code() != Some(0) {
            let stderr = assert_refused(&output, &format!("cut at {at}"));
            assert!(stderr.contains("cut.pctraj"), "cut at {at}: {stderr}");
        } else {
            let text = String::from_utf8_lossy(&output.stdout);
            assert!(text.contains("cut off:"), "cut at {at}: {text}");
        }
        let mut damaged = whole.clone();
        damaged[at] ^= 0x5a;
        std::fs::write(&flipped, &damaged).expect("flipped");
        for (what, output) in [("info", info(&flipped)), ("coat", coat(&flipped))] {
            let context = format!("{what} of a byte flipped at {at}");
            if output.status.code() == Some(0) {
                // Only a damaged frame may be read past: info reports it.
                let text = String::from_utf8_lossy(&output.stdout);
                assert!(
                    what == "info" && text.contains("corrupt frames"),
                    "{context}: {text}"
                );
            } else {
                let stderr = assert_refused(&output, &context);
                assert!(stderr.contains("flipped.pctraj"), "{context}: {stderr}");
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
