//! The whole pipeline through the binary on a small case: `run` writes the
//! trajectory, coating.json, results.json and a report with every figure;
//! `sweep` and `coat` read the trajectory it wrote.

use std::path::PathBuf;
use std::process::Command;

fn pancoat(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_pancoat"))
        .args(args)
        .output()
        .expect("pancoat runs")
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pancoat-pipeline-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn run_writes_every_output_and_the_report_holds_every_figure() {
    let out = temp("run");
    let out_str = out.to_str().expect("utf-8 path");
    let output = pancoat(&[
        "run",
        "--tablets",
        "80",
        "--duration",
        "0.4",
        "--out",
        out_str,
        "--quiet",
    ]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    for file in [
        "trajectory.pctraj",
        "diagnostics.csv",
        "coating.json",
        "results.json",
        "report.html",
    ] {
        assert!(out.join(file).exists(), "{file} missing");
    }
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).expect("json"))
            .expect("parses");
    let setups = results["coating"]["setups"].as_array().expect("setups");
    assert_eq!(setups.len(), 2);
    for (setup, angle) in setups.iter().zip([30.0, 60.0]) {
        assert_eq!(setup["spray_angle_deg"].as_f64(), Some(angle));
        let sprayed = setup["sprayed_volume_m3"].as_f64().expect("sprayed");
        let deposited = setup["deposited_volume_m3"].as_f64().expect("deposited");
        let missed = setup["missed_volume_m3"].as_f64().expect("missed");
        assert!(sprayed > 0.0 && ((deposited + missed) - sprayed).abs() <= 1e-9 * sprayed);
    }
    assert!(results["provenance"]["config_hash"]
        .as_str()
        .is_some_and(|h| h.len() == 16));
    // coating.json holds every key of a set-up's results but the three
    // lists that go to CSV files (and the shape's tablet count, whose key
    // the per-tablet list shares), and names those files.
    let coating: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("coating.json")).expect("json"))
            .expect("parses");
    let keys = |value: &serde_json::Value| -> std::collections::BTreeSet<String> {
        value
            .as_object()
            .expect("an object")
            .keys()
            .cloned()
            .collect()
    };
    let mut expected = keys(&setups[0]);
    for key in ["series", "average_tablet", "tablets"] {
        assert!(expected.remove(key), "results.json lacks {key}");
    }
    for key in ["series_csv", "average_tablet_csv", "tablets_csv"] {
        expected.insert(key.to_string());
    }
    assert_eq!(keys(&coating["setups"][0]), expected);
    for key in ["series_csv", "average_tablet_csv", "tablets_csv"] {
        let file = coating["setups"][1][key].as_str().expect("a file name");
        assert!(out.join(file).exists(), "{file} missing");
    }
    let html = std::fs::read_to_string(out.join("report.html")).expect("html");
    let figures = html.matches("<figure class=\"fig\"").count();
    assert!(figures >= 12, "{figures} figures");
    assert!(html.contains("data:image/png;base64,") && html.contains("<svg"));
    assert!(
        !html.contains("http://") || html.contains("http://www.w3.org"),
        "the report must open offline"
    );

    let trajectory = out.join("trajectory.pctraj");
    let trajectory = trajectory.to_str().expect("utf-8");
    let sweep = pancoat(&[
        "sweep",
        trajectory,
        "--spray-angle",
        "20:80:20",
        "--pixels",
        "100",
    ]);
    assert!(
        sweep.status.success(),
        "{}",
        String::from_utf8_lossy(&sweep.stderr)
    );
    let table = String::from_utf8_lossy(&sweep.stdout);
    assert_eq!(
        table
            .lines()
            .filter(|l| l.trim_start().starts_with(['2', '4', '6', '8']))
            .count(),
        4,
        "{table}"
    );

    let coat_out = temp("coat");
    let coat = pancoat(&[
        "coat",
        trajectory,
        "--spray-angle",
        "45",
        "--out",
        coat_out.to_str().expect("utf-8"),
    ]);
    assert!(
        coat.status.success(),
        "{}",
        String::from_utf8_lossy(&coat.stderr)
    );
    assert!(coat_out.join("coating.json").exists());
}

#[test]
fn a_nozzle_outside_the_pan_is_refused_before_any_work() {
    let dir = temp("bad");
    std::fs::create_dir_all(&dir).expect("dir");
    let config = dir.join("bad.toml");
    std::fs::write(
        &config,
        "[[spray]]\nspray_angle_deg = 30.0\nnozzle_mm = [0.0, 50.0, 0.0]\n",
    )
    .expect("write");
    let out = dir.join("out");
    let output = pancoat(&[
        "run",
        config.to_str().expect("utf-8"),
        "--out",
        out.to_str().expect("utf-8"),
        "--quiet",
    ]);
    assert_eq!(output.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("nozzle_mm"), "{stderr}");
    assert!(!out.exists(), "no work may start: {}", out.display());
}

#[test]
fn progress_reaches_a_log_as_plain_lines() {
    let out = temp("log");
    let output = pancoat(&[
        "simulate",
        "--tablets",
        "30",
        "--duration",
        "0.1",
        "--out",
        out.to_str().expect("utf-8 path"),
    ]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    // stderr is a pipe here, not a terminal: no bar, but a line per stage.
    for line in ["fill/settle: started", "rotate: started", "rotate: done in"] {
        assert!(stderr.contains(line), "no `{line}` in:\n{stderr}");
    }
    assert!(stderr.contains("estimated DEM time"), "{stderr}");
    assert!(
        !stderr.contains('\r'),
        "a bar was drawn into a log:\n{stderr}"
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_tripped_guard_stops_the_run_naming_tablet_time_cause_and_checkpoint() {
    let dir = temp("guard");
    let config = dir.join("blowup.toml");
    std::fs::create_dir_all(&dir).expect("temp dir");
    std::fs::write(
        &config,
        "[tablets]\ncount = 30\n[dem]\nduration_s = 0.3\n[dem.settle]\nmax_time_s = 0.0\n\
         [dem.guards]\nmax_overlap_ratio = 0.0001\n",
    )
    .expect("config");
    let out = dir.join("out");
    let output = pancoat(&[
        "simulate",
        config.to_str().expect("utf-8 path"),
        "--out",
        out.to_str().expect("utf-8 path"),
        "--quiet",
    ]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    for needle in [
        "the run stopped at t = ",
        "(rotate)",
        "overlaps by",
        "Rayleigh time",
        "checkpoint.json",
        "trajectory.pctraj.partial holds the",
    ] {
        assert!(stderr.contains(needle), "no `{needle}` in: {stderr}");
    }
    assert!(stderr.contains("tablet "), "{stderr}");
    // The frames before the stop stay readable; no file claims to be whole.
    assert!(!out.join("trajectory.pctraj").exists());
    let info = pancoat(&[
        "trajectory",
        "info",
        out.join("trajectory.pctraj.partial")
            .to_str()
            .expect("utf-8 path"),
    ]);
    let text = String::from_utf8_lossy(&info.stdout);
    assert!(
        info.status.success() && text.contains("checksums: all"),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Runs `pancoat ARGS` with a file-size limit of `blocks` x 512 bytes (and
/// SIGXFSZ ignored, so that a write past it fails as on a full disk).
fn pancoat_with_file_limit(blocks: u32, args: &[&str]) -> std::process::Output {
    Command::new("bash")
        .arg("-c")
        .arg(format!(
            "trap '' XFSZ; ulimit -f {blocks}; exec \"$0\" \"$@\""
        ))
        .arg(env!("CARGO_BIN_EXE_pancoat"))
        .args(args)
        .output()
        .expect("bash runs")
}

#[test]
fn a_full_disk_names_the_file_and_leaves_no_file_that_claims_to_be_whole() {
    let dir = temp("full");
    let mut failures = 0;
    for blocks in [60, 300, 450, 700] {
        let out = dir.join(format!("limit{blocks}"));
        let out_str = out.to_str().expect("utf-8 path");
        let args = [
            "run",
            "--tablets",
            "30",
            "--duration",
            "0.3",
            "--out",
            out_str,
            "--quiet",
        ];
        let output = pancoat_with_file_limit(blocks, &args);
        let stderr = String::from_utf8_lossy(&output.stderr);
        if !output.status.success() {
            failures += 1;
            assert!(
                stderr.contains(out_str),
                "{blocks}: no file named in {stderr}"
            );
            assert!(stderr.contains("File too large"), "{blocks}: {stderr}");
        }
        for entry in std::fs::read_dir(&out).expect("out") {
            let path = entry.expect("entry").path();
            let name = path
                .file_name()
                .expect("name")
                .to_string_lossy()
                .to_string();
            assert!(!name.ends_with(".tmp"), "{blocks}: {name} left behind");
            if name.ends_with(".json") {
                let text = std::fs::read_to_string(&path).expect("readable");
                assert!(
                    serde_json::from_str::<serde_json::Value>(&text).is_ok(),
                    "{blocks}: {name} is not whole"
                );
            }
            if name == "trajectory.pctraj" {
                let info = pancoat(&["trajectory", "info", path.to_str().expect("utf-8")]);
                let text = String::from_utf8_lossy(&info.stdout);
                assert!(text.contains("cut off:   no"), "{blocks}: {text}");
            }
            if name == "report.html" {
                let text = std::fs::read_to_string(&path).expect("readable");
                assert!(
                    text.ends_with("</html>\n"),
                    "{blocks}: report.html is not whole"
                );
            }
        }
    }
    assert!(failures >= 3, "the limits must stop most of the runs");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn pan_build_writes_a_binary_stl_of_the_drum_and_its_baffles() {
    let dir = temp("pan");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let stl = dir.join("pan.stl");
    let output = pancoat(&[
        "pan",
        "build",
        "--baffles",
        "4",
        "--end",
        "conical",
        "--segments",
        "64",
        "--out",
        stl.to_str().expect("utf-8 path"),
    ]);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let triangles: u64 = stdout
        .split_whitespace()
        .nth(1)
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no triangle count in {stdout}"));
    let bytes = std::fs::read(&stl).expect("written");
    assert_eq!(bytes.len() as u64, 84 + 50 * triangles);
    assert_eq!(
        u64::from(u32::from_le_bytes([
            bytes[80], bytes[81], bytes[82], bytes[83]
        ])),
        triangles
    );
    assert!(stdout.contains("4 baffles"), "{stdout}");
    let refused = pancoat(&[
        "pan",
        "build",
        "--baffles",
        "4",
        "--baffle-height-mm",
        "40",
        "--out",
        stl.to_str().expect("utf-8"),
    ]);
    let message = String::from_utf8_lossy(&refused.stderr);
    assert!(
        !refused.status.success() && message.contains("baffle height"),
        "{message}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The end points of the pieces of the pan's outline in the report's first
/// drawing of the bed in the pan, mm.
fn pan_outline_points(html: &str) -> Vec<(f64, f64)> {
    let group = html
        .split("<g class=\"pan\"")
        .nth(1)
        .unwrap_or_else(|| panic!("no drawing of the pan"));
    let path = group
        .split("<path d=\"")
        .nth(1)
        .and_then(|p| p.split('"').next())
        .unwrap_or("");
    path.split(['M', 'L'])
        .filter(|s| !s.is_empty())
        .map(|point| {
            let mut xy = point
                .split(' ')
                .map(|v| v.parse::<f64>().expect("a number"));
            (xy.next().expect("x"), xy.next().expect("y"))
        })
        .collect()
}

#[test]
fn a_baffled_pan_runs_and_its_report_draws_the_baffles() {
    let dir = temp("baffled");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let config = dir.join("baffled.toml");
    std::fs::write(
        &config,
        "[tablets]\ncount = 60\n[pan]\nbaffles = 4\nmesh_segments = 64\n[dem]\nduration_s = 0.3\n",
    )
    .expect("config");
    let out = dir.join("out");
    let output = pancoat(&[
        "run",
        config.to_str().expect("utf-8"),
        "--out",
        out.to_str().expect("utf-8"),
        "--quiet",
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let html = std::fs::read_to_string(out.join("report.html")).expect("html");
    assert!(html.contains("The bed in the pan"));
    let points = pan_outline_points(&html);
    // The drum's circle (radius 35.8 mm) and the baffles reaching in to
    // 27.8 mm: points at both radii.
    let radius = |&(x, y): &(f64, f64)| x.hypot(y);
    assert!(
        points.iter().any(|p| (radius(p) - 35.8).abs() < 0.2),
        "no wall"
    );
    let tips = points
        .iter()
        .filter(|p| (radius(p) - 27.8).abs() < 0.2)
        .count();
    assert!(tips >= 4 * 2, "{tips} points at the baffles' tips");

    // The same pan from a file (built by `pancoat pan build`, turned to
    // stand along y, in mm), read with its axis given.
    let stl = dir.join("pan.stl");
    let build = pancoat(&[
        "pan",
        "build",
        "--baffles",
        "3",
        "--segments",
        "48",
        "--out",
        stl.to_str().expect("utf-8"),
    ]);
    assert!(
        build.status.success(),
        "{}",
        String::from_utf8_lossy(&build.stderr)
    );
    let from_file = dir.join("from_file.toml");
    std::fs::write(
        &from_file,
        "[tablets]\ncount = 40\n[pan]\nmesh_file = \"pan.stl\"\nmesh_units = \"mm\"\n[dem]\nduration_s = 0.1\n",
    )
    .expect("config");
    let simulated = dir.join("simulated");
    let output = pancoat(&[
        "simulate",
        from_file.to_str().expect("utf-8"),
        "--out",
        simulated.to_str().expect("utf-8"),
        "--quiet",
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(simulated.join("trajectory.pctraj").exists());
}

#[test]
fn a_design_maps_the_best_angle_and_goes_on_where_it_stopped() {
    let out = temp("design");
    let out_str = out.to_str().expect("utf-8");
    let args = [
        "design",
        "--out",
        out_str,
        "--speeds",
        "30,10",
        "--tablets",
        "120",
        "--shapes",
        "flat",
        "--duration",
        "0.6",
        "--spray-angle",
        "20:70:10",
        "--quiet",
    ];
    let first = pancoat(&args);
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let design: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).expect("json"))
            .expect("parses");
    let points = design["points"].as_array().expect("points");
    assert_eq!(points.len(), 2);
    for point in points {
        let speed = point["spec"]["speed_rpm"].as_f64().expect("speed");
        let omega = speed * std::f64::consts::TAU / 60.0;
        let froude = point["froude_number"].as_f64().expect("Froude");
        assert!((froude - omega * omega * 0.0358 / 9.81).abs() < 1e-12);
        assert_eq!(
            point["sweep"]["points"].as_array().expect("angles").len(),
            6
        );
        // A crossing, when found, lies within the sweep and has an error.
        if let Some(angle) = point["best_angle_deg"].as_f64() {
            assert!((20.0..=70.0).contains(&angle));
            assert!(point["best_angle_uncertainty_deg"].as_f64().expect("error") > 0.0);
        }
    }
    let html = std::fs::read_to_string(out.join("report.html")).expect("html");
    assert!(
        html.contains("class=\"design-map\"")
            && html.contains("10 rpm")
            && html.contains("120 tablets")
    );
    assert!(out.join("design.csv").exists());
    // Run again with one more speed: the two points done are read back,
    // only the new one runs.
    let mut more = args.to_vec();
    more[4] = "30,10,20";
    let second = pancoat(&more);
    let stderr = String::from_utf8_lossy(&second.stderr);
    assert!(second.status.success(), "{stderr}");
    let design: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).expect("json"))
            .expect("parses");
    let points = design["points"].as_array().expect("points");
    assert_eq!(points.len(), 3);
    let reused = points
        .iter()
        .filter(|p| p["wall_s"][0].as_f64() == Some(0.0))
        .count();
    assert_eq!(reused, 2, "{stderr}");
}

/// The clump in use is written out and reported: `config --print-default`
/// names the default shape's sphere count, `shapes --json` gives every
/// shape's default count with the fit's volume error, coverage and surface
/// gaps, and `shapes --spheres N` fits every shape at N (inside the tablet,
/// closer to the surface than the default's at a larger N).
#[test]
fn the_clump_in_use_is_written_out_and_reported() {
    let printed = pancoat(&["config", "--print-default"]);
    assert!(printed.status.success());
    let text = String::from_utf8_lossy(&printed.stdout);
    let config: toml::Value = toml::from_str(&text).expect("TOML");
    let spheres = config["tablets"]["spheres"]
        .as_integer()
        .expect("spheres written");
    let shapes = pancoat(&["shapes", "--json"]);
    let rows: serde_json::Value = serde_json::from_slice(&shapes.stdout).expect("json");
    let rows = rows.as_array().expect("array");
    assert_eq!(rows.len(), 4);
    let biconvex = &rows[0];
    assert_eq!(biconvex["name"], "biconvex");
    assert_eq!(biconvex["default_spheres"].as_i64(), Some(spheres));
    for row in rows {
        assert_eq!(row["spheres"], row["default_spheres"], "{row}");
        let error = row["clump_volume_error"].as_f64().expect("volume error");
        let coverage = row["clump_coverage"].as_f64().expect("coverage");
        assert!(
            error < 0.0 && error > -0.5 && coverage > 0.5 && coverage <= 1.0,
            "{row}"
        );
        assert!(row["clump_max_deviation_mm"].as_f64().expect("max gap") > 0.0);
        assert!(row["clump_rim_recess_mm"].as_f64().is_some());
    }
    let finer = pancoat(&["shapes", "--json", "--spheres", "40"]);
    let finer: serde_json::Value = serde_json::from_slice(&finer.stdout).expect("json");
    for (coarse, fine) in rows.iter().zip(finer.as_array().expect("array")) {
        assert_eq!(fine["spheres"], 40);
        let rms = |r: &serde_json::Value| r["clump_rms_deviation_mm"].as_f64().expect("rms");
        assert!(rms(fine) < rms(coarse), "{fine} vs {coarse}");
    }
    let bad = pancoat(&["shapes", "--spheres", "0"]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("spheres"));
}
