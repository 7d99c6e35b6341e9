//! A `pancoat run` killed (SIGKILL) while filling, while rotating and while
//! coating, then continued with `pancoat resume`, writes what the
//! uninterrupted run writes: every file byte for byte, but for the
//! wall-clock measurements that differ between any two runs (the
//! `steps_per_s` column of diagnostics.csv, `stage_wall_s` in results.json,
//! the report's wall-time rows, the same in the final checkpoint) and the
//! folder's own path.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// A crowded small pan, so that filling takes several batches, each falling
/// for several output intervals; fine images, so that coating takes a while.
const STUDY: &str = "[tablets]\nshape = \"flat\"\ncount = 130\n[pan]\nradius_mm = 20.0\nlength_mm = 50.0\n\
[dem]\nduration_s = 0.6\n[dem.settle]\nbatch_fall_time_s = 0.5\n\
[[spray]]\nspray_angle_deg = 30\npixels_across = 1600\n[[spray]]\nspray_angle_deg = 60\npixels_across = 1600\n";

fn pancoat() -> Command {
    Command::new(env!("CARGO_BIN_EXE_pancoat"))
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pancoat-resume-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn start_run(config: &Path, out: &Path) -> Child {
    pancoat()
        .arg("run")
        .arg(config)
        .arg("--out")
        .arg(out)
        .args(["--checkpoint-every", "0", "--quiet"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("pancoat starts")
}

/// The study of `config` run into `out` without a stop, the reference.
fn run_uninterrupted(config: &Path, out: &Path) {
    let status = start_run(config, out).wait().expect("pancoat runs");
    assert!(status.success());
}

/// `pancoat resume out`, checkpointing at every interval.
fn resume(out: &Path) -> std::process::Output {
    pancoat()
        .arg("resume")
        .arg(out)
        .args(["--checkpoint-every", "0", "--quiet"])
        .output()
        .expect("pancoat resumes")
}

/// The checkpoint's stage and, in the DEM, the engine's stage and the
/// frames written.
fn checkpoint_state(out: &Path) -> Option<(String, String, u64)> {
    let text = std::fs::read_to_string(out.join("checkpoint.json")).ok()?;
    let json: serde_json::Value = serde_json::from_str(&text).ok()?;
    let stage = json["stage"].as_str()?.to_string();
    let dem_stage = json["dem"]["simulation"]["drivers"]["stage"]
        .as_str()
        .unwrap_or("")
        .to_string();
    let frames = json["dem"]["trajectory_frames"].as_u64().unwrap_or(0);
    Some((stage, dem_stage, frames))
}

/// Runs the study into `out` and kills it once `reached` holds of its
/// checkpoint; panics if the run ends first.
fn kill_when(config: &Path, out: &Path, reached: impl Fn(&str, &str, u64) -> bool) {
    kill_when_in(config, out, out, reached);
}

/// As [`kill_when`], watching the checkpoint in `watched` (a replica's
/// folder).
fn kill_when_in(
    config: &Path,
    out: &Path,
    watched: &Path,
    reached: impl Fn(&str, &str, u64) -> bool,
) {
    let mut child = start_run(config, out);
    let started = Instant::now();
    loop {
        if let Some((stage, dem, frames)) = checkpoint_state(watched) {
            if reached(&stage, &dem, frames) {
                child.kill().expect("SIGKILL");
                let _ = child.wait();
                return;
            }
        }
        if let Ok(Some(status)) = child.try_wait() {
            panic!("the run ended ({status}) before the kill point");
        }
        assert!(
            started.elapsed() < Duration::from_secs(300),
            "no kill point in 5 minutes"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
}

/// `text` with what legitimately differs between two runs masked.
fn masked(name: &str, text: &str, dir: &Path) -> String {
    let text = text.replace(&dir.display().to_string(), "DIR");
    match name {
        "diagnostics.csv" => text
            .lines()
            .map(|l| l.rsplit_once(',').map_or(l, |(head, _)| head))
            .collect::<Vec<_>>()
            .join("\n"),
        "results.json" => {
            let mut json: serde_json::Value = serde_json::from_str(&text).expect("json");
            json["provenance"]["stage_wall_s"] = serde_json::Value::Null;
            json.to_string()
        }
        "checkpoint.json" => {
            let mut json: serde_json::Value = serde_json::from_str(&text).expect("json");
            json["stage_wall_s"] = serde_json::Value::Null;
            json.to_string()
        }
        "report.html" => {
            let mut out = String::new();
            let mut rest = text.as_str();
            while let Some(at) = rest.find(" (wall)</th><td>") {
                let end = rest[at..].find("</td>").map_or(rest.len(), |e| at + e);
                let value_end = rest[end..].find("</td>").map_or(rest.len(), |e| end + e);
                out.push_str(&rest[..at]);
                out.push_str(" (wall)</th><td>");
                rest = &rest[value_end..];
            }
            out.push_str(rest);
            out
        }
        _ => text,
    }
}

fn assert_same_outputs(reference: &Path, resumed: &Path, what: &str) {
    let mut names: Vec<String> = std::fs::read_dir(reference)
        .expect("reference folder")
        .map(|e| e.expect("entry").file_name().to_string_lossy().to_string())
        .collect();
    names.sort();
    assert!(names.len() >= 8, "{names:?}");
    for name in &names {
        let (a, b) = (reference.join(name), resumed.join(name));
        if a.is_dir() {
            assert_same_outputs(&a, &b, &format!("{what}, {name}"));
            continue;
        }
        let (a, b) = (
            std::fs::read(&a).expect("reference file"),
            std::fs::read(&b).unwrap_or_else(|_| panic!("{what}: {name} missing after resume")),
        );
        if name.ends_with(".pctraj") {
            assert!(a == b, "{what}: {name} differs");
            continue;
        }
        let (a, b) = (String::from_utf8_lossy(&a), String::from_utf8_lossy(&b));
        assert!(
            masked(name, &a, reference) == masked(name, &b, resumed),
            "{what}: {name} differs"
        );
    }
    let mut extra: Vec<String> = std::fs::read_dir(resumed)
        .expect("resumed folder")
        .map(|e| e.expect("entry").file_name().to_string_lossy().to_string())
        .filter(|n| !names.contains(n))
        .collect();
    extra.sort();
    assert!(extra.is_empty(), "{what}: left behind {extra:?}");
}

#[test]
fn a_killed_run_resumed_writes_what_the_uninterrupted_run_writes() {
    let root = temp("root");
    let config = root.join("study.toml");
    std::fs::write(&config, STUDY).expect("config");
    let reference = root.join("reference");
    run_uninterrupted(&config, &reference);
    type Point = fn(&str, &str, u64) -> bool;
    let points: [(&str, Point); 3] = [
        ("filling", |stage, dem, _| stage == "dem" && dem == "fill"),
        ("rotating", |stage, dem, frames| {
            stage == "dem" && dem == "rotate" && frames >= 4
        }),
        ("coating", |stage, _, _| stage == "coating"),
    ];
    for (what, reached) in points {
        let out = root.join(what);
        kill_when(&config, &out, reached);
        let resumed = resume(&out);
        assert!(
            resumed.status.success(),
            "{what}: {}",
            String::from_utf8_lossy(&resumed.stderr)
        );
        // It continued from the checkpoint, not from the start.
        let said = String::from_utf8_lossy(&resumed.stderr);
        let continued = match what {
            "filling" => {
                said.contains("continuing the DEM at t = ") && said.contains("(fill, 0 frames")
            }
            "rotating" => said.contains("(rotate, ") && !said.contains("(rotate, 0 frames"),
            _ => said.contains("from its coating stage") && !said.contains("continuing the DEM"),
        };
        assert!(continued, "{what}: {said}");
        assert_same_outputs(&reference, &out, what);
    }
    // A finished run has nothing to continue, and its folder is not
    // overwritten without --force.
    let again = pancoat()
        .arg("resume")
        .arg(&reference)
        .output()
        .expect("runs");
    assert!(String::from_utf8_lossy(&again.stderr).contains("nothing to continue"));
    let over = pancoat()
        .arg("run")
        .arg(&config)
        .arg("--out")
        .arg(&reference)
        .output()
        .expect("runs");
    let message = String::from_utf8_lossy(&over.stderr);
    assert!(
        !over.status.success() && message.contains("--force"),
        "{message}"
    );
    let _ = std::fs::remove_dir_all(&root);
}

/// A study of three replicas killed in the second replica's rotation and
/// resumed: the first replica is read again, the second continued, the
/// third run, and every file of the folder and of each replica's is what
/// the uninterrupted study writes.
#[test]
fn a_study_of_replicas_resumes_at_the_replica_it_was_in() {
    let root = temp("replicas");
    let config = root.join("study.toml");
    let study = "replicas = 3\n[tablets]\nshape = \"flat\"\ncount = 60\n[pan]\nradius_mm = 20.0\nlength_mm = 60.0\n\
[dem]\nduration_s = 0.4\n[[spray]]\nspray_angle_deg = 45\npixels_across = 200\n";
    std::fs::write(&config, study).expect("config");
    let reference = root.join("reference");
    run_uninterrupted(&config, &reference);
    let out = root.join("killed");
    kill_when_in(
        &config,
        &out,
        &out.join("replica-2"),
        |stage, dem, frames| stage == "dem" && dem == "rotate" && frames >= 3,
    );
    assert!(
        !out.join("replica-3").exists(),
        "killed before the third replica"
    );
    let resumed = resume(&out);
    let said = String::from_utf8_lossy(&resumed.stderr);
    assert!(resumed.status.success(), "{said}");
    assert!(
        said.contains("continuing the DEM at t = ") && said.contains("(rotate, "),
        "{said}"
    );
    assert_same_outputs(&reference, &out, "replicas");
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("coating.json")).expect("coating.json"),
    )
    .expect("json");
    let setup = &json["setups"][0];
    let replicas: Vec<f64> = setup["thickness_ratio_replicas"]
        .as_array()
        .expect("each replica's ratio")
        .iter()
        .map(|v| v.as_f64().expect("number"))
        .collect();
    assert_eq!(replicas.len(), 3);
    let mean = replicas.iter().sum::<f64>() / 3.0;
    assert!((setup["thickness_ratio"].as_f64().expect("mean") - mean).abs() < 1e-12);
    assert!(setup["thickness_ratio_between_replica_stderr"]
        .as_f64()
        .is_some());
    assert!(setup["thickness_ratio_stderr"].as_f64().is_some());
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn a_checkpoint_of_another_version_or_an_edited_config_is_refused() {
    let root = temp("refused");
    let out = root.join("run");
    let status = pancoat()
        .args([
            "simulate",
            "--tablets",
            "20",
            "--duration",
            "0.1",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .status()
        .expect("runs");
    assert!(status.success());
    let path = out.join("checkpoint.json");
    let text = std::fs::read_to_string(&path).expect("checkpoint");
    let mut json: serde_json::Value = serde_json::from_str(&text).expect("json");
    json["stage"] = "dem".into();
    json["pancoat_version"] = "0.0.1".into();
    std::fs::write(&path, json.to_string()).expect("written");
    let refused = pancoat().arg("resume").arg(&out).output().expect("runs");
    let message = String::from_utf8_lossy(&refused.stderr);
    assert!(
        message.contains("pancoat 0.0.1") && message.contains("this is pancoat"),
        "{message}"
    );
    json["pancoat_version"] = env!("CARGO_PKG_VERSION").into();
    json["config"]["seed"] = 99.into();
    std::fs::write(&path, json.to_string()).expect("written");
    let refused = pancoat().arg("resume").arg(&out).output().expect("runs");
    let message = String::from_utf8_lossy(&refused.stderr);
    assert!(message.contains("edited"), "{message}");
    let _ = std::fs::remove_dir_all(&root);
}
