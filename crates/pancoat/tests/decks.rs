//! The decks of `pancoat export lammps|liggghts`, checked against closed
//! forms and against pancoat's own dump import (no engine needed; the
//! engines themselves run in `validation/engines/smoke.sh`, called by CI).
//!
//! The flat tablet is a cylinder of 8.03 x 3.04 mm (docs/tablets.md): its
//! mass and inertia in the decks must be the cylinder's, m = rho pi r^2 h,
//! I_axis = m r^2 / 2, I_across = m (3 r^2 + h^2) / 12 (to the polygon of
//! its mesh's rim, a few parts in a thousand).

use std::path::Path;

use glam::{DMat3, DVec3};
use pancoat::config::StudyConfig;
use pancoat::decks::{write_deck, Engine, DUMP_FILE, IMPORT_FILE, TEMPLATE_FILE};
use pancoat::study::Study;
use pancoat_geometry::ShapeName;
use pancoat_trajectory::{load_trajectory_with_report, ImportOptions};

const RADIUS_M: f64 = 4.015e-3;
const THICKNESS_M: f64 = 3.04e-3;
const DENSITY: f64 = 1300.0;

fn flat_study(count: usize) -> Study {
    let mut config = StudyConfig::default();
    config.tablets.shape = ShapeName::Flat;
    config.tablets.count = count;
    config.dem.duration_s = Some(0.5);
    Study::try_from(config).expect("the flat study is valid")
}

fn numbers(line: &str) -> Vec<f64> {
    line.split_whitespace()
        .map(|w| w.parse().expect("a number"))
        .collect()
}

/// The eigenvalues of a symmetric 3x3 matrix, ascending (the closed form
/// of Smith 1961, independent of the code under test).
fn symmetric_eigenvalues(a: DMat3) -> [f64; 3] {
    let (a11, a22, a33) = (a.x_axis.x, a.y_axis.y, a.z_axis.z);
    let (a12, a13, a23) = (a.y_axis.x, a.z_axis.x, a.z_axis.y);
    let p1 = a12 * a12 + a13 * a13 + a23 * a23;
    let q = (a11 + a22 + a33) / 3.0;
    let p2 = (a11 - q).powi(2) + (a22 - q).powi(2) + (a33 - q).powi(2) + 2.0 * p1;
    let p = (p2 / 6.0).sqrt();
    let b = (a - DMat3::from_diagonal(DVec3::splat(q))) * (1.0 / p);
    let r = (b.determinant() / 2.0).clamp(-1.0, 1.0);
    let phi = r.acos() / 3.0;
    let largest = q + 2.0 * p * phi.cos();
    let smallest = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
    [smallest, 3.0 * q - largest - smallest, largest]
}

struct Body {
    mass: f64,
    centre: DVec3,
    inertia: DMat3,
}

fn read_rigid(deck: &Path) -> Vec<Body> {
    let text = std::fs::read_to_string(deck.join("tablets.rigid")).expect("deck test");
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let count: usize = lines
        .next()
        .expect("deck test")
        .trim()
        .parse()
        .expect("deck test");
    let bodies: Vec<Body> = lines
        .map(|line| {
            let v = numbers(line);
            assert_eq!(v.len(), 20, "20 columns of fix rigid/small's infile");
            Body {
                mass: v[1],
                centre: DVec3::new(v[2], v[3], v[4]),
                inertia: DMat3::from_cols(
                    DVec3::new(v[5], v[8], v[9]),
                    DVec3::new(v[8], v[6], v[10]),
                    DVec3::new(v[9], v[10], v[7]),
                ),
            }
        })
        .collect();
    assert_eq!(bodies.len(), count);
    bodies
}

/// (molecule, centre, radius) of every sphere of `tablets.data`.
fn read_atoms(deck: &Path) -> Vec<(usize, DVec3, f64)> {
    let text = std::fs::read_to_string(deck.join("tablets.data")).expect("deck test");
    let atoms_at = text.find("Atoms # sphere").expect("deck test");
    let molecules_at = text.find("\nMolecules\n").expect("deck test");
    let atoms: Vec<Vec<f64>> = text[atoms_at..molecules_at]
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(numbers)
        .collect();
    let molecules: Vec<usize> = text[molecules_at..]
        .lines()
        .skip(2)
        .filter(|l| !l.trim().is_empty())
        .map(|l| numbers(l)[1] as usize)
        .collect();
    assert_eq!(atoms.len(), molecules.len());
    atoms
        .iter()
        .zip(molecules)
        .map(|(a, mol)| (mol, DVec3::new(a[4], a[5], a[6]), 0.5 * a[2]))
        .collect()
}

#[test]
fn lammps_deck_carries_the_cylinders_mass_and_inertia() {
    let dir = tempdir("lammps-mass");
    write_deck(&flat_study(40), Engine::Lammps, &dir).expect("deck test");
    let bodies = read_rigid(&dir);
    assert_eq!(bodies.len(), 40);
    let mass = DENSITY * std::f64::consts::PI * RADIUS_M * RADIUS_M * THICKNESS_M;
    let axial = 0.5 * mass * RADIUS_M * RADIUS_M;
    let across = mass * (3.0 * RADIUS_M * RADIUS_M + THICKNESS_M * THICKNESS_M) / 12.0;
    // ascending: across, across, axial (the disc's axis has the largest moment)
    let expected = [across, across, axial];
    for body in &bodies {
        // The mesh's rim is a polygon (0.26 % less area than its circle).
        assert!(
            (body.mass / mass - 1.0).abs() < 5e-3,
            "mass {} against {mass}",
            body.mass
        );
        let eigen = symmetric_eigenvalues(body.inertia);
        for (got, want) in eigen.iter().zip(expected) {
            assert!(
                (got / want - 1.0).abs() < 8e-3,
                "moments {eigen:?} against {expected:?}"
            );
        }
    }
}

#[test]
fn lammps_lattice_start_is_inside_the_drum_without_overlaps() {
    let dir = tempdir("lammps-lattice");
    let study = flat_study(300);
    write_deck(&study, Engine::Lammps, &dir).expect("deck test");
    let atoms = read_atoms(&dir);
    let bodies = read_rigid(&dir);
    let spheres_per_tablet = atoms.len() / bodies.len();
    assert_eq!(atoms.len(), bodies.len() * spheres_per_tablet);
    let (radius, half) = (0.0358, 0.1);
    for (_, c, r) in &atoms {
        assert!(
            c.x.hypot(c.y) + r < radius,
            "sphere at {c} outside the drum"
        );
        assert!(c.z.abs() + r < half, "sphere at {c} beyond an end");
    }
    for (i, (mol_a, a, ra)) in atoms.iter().enumerate() {
        for (mol_b, b, rb) in &atoms[i + 1..] {
            if mol_a != mol_b {
                assert!(
                    a.distance(*b) > ra + rb,
                    "tablets {mol_a} and {mol_b} overlap"
                );
            }
        }
    }
    // Each body's spheres sit about its centre of mass as the clump's do in
    // the mesh frame (whose origin is the flat tablet's centre of mass):
    // the same distances from the centre, sphere by sphere.
    let template: Vec<DVec3> = std::fs::read_to_string(dir.join(TEMPLATE_FILE))
        .expect("deck test")
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| {
            let v = numbers(l);
            DVec3::new(v[0], v[1], v[2])
        })
        .collect();
    assert_eq!(template.len(), spheres_per_tablet);
    for (index, body) in bodies.iter().enumerate() {
        let own = (atoms.iter()).filter(|(mol, _, _)| *mol == index + 1);
        for ((_, c, _), t) in own.zip(&template) {
            assert!(
                (c.distance(body.centre) - t.length()).abs() < 1e-9,
                "body {index}"
            );
        }
    }
    // The inertia turns with the spheres: the disc's axis, the direction
    // in which its spheres spread least, is the tensor's axis of largest
    // moment. And the axes point every way, as in a poured bed: the mean
    // |cos| of their angle to the vertical is 1/2 for uniform directions
    // (1 for tablets stacked flat).
    let axial = 0.5 * DENSITY * std::f64::consts::PI * RADIUS_M.powi(4) * THICKNESS_M;
    let mut mean_cos = 0.0;
    for (index, body) in bodies.iter().enumerate() {
        let own: Vec<DVec3> = (atoms.iter())
            .filter(|(mol, _, _)| *mol == index + 1)
            .map(|(_, c, _)| *c - body.centre)
            .collect();
        let axis = least_spread_direction(&own);
        let turned = body.inertia * axis;
        assert!(
            (turned - axis * axial).length() < 0.02 * axial,
            "body {index}: I a = {turned} for the disc axis {axis}"
        );
        mean_cos += axis.y.abs() / bodies.len() as f64;
    }
    assert!(
        (mean_cos - 0.5).abs() < 0.08,
        "mean |cos| {mean_cos}: not turned at random"
    );
    let script = std::fs::read_to_string(dir.join("in.pancoat")).expect("deck test");
    assert!(script.contains("tablets turned at random"));
}

/// The unit eigenvector of the smallest eigenvalue of the points' second
/// moment (power iteration on trace - C).
fn least_spread_direction(points: &[DVec3]) -> DVec3 {
    let c = points.iter().fold(DMat3::ZERO, |m, p| {
        m + DMat3::from_cols(*p * p.x, *p * p.y, *p * p.z)
    });
    let shifted = DMat3::from_diagonal(DVec3::splat(c.x_axis.x + c.y_axis.y + c.z_axis.z)) - c;
    let mut v = DVec3::new(0.3, 0.5, 0.7).normalize();
    for _ in 0..500 {
        v = (shifted * v).normalize();
    }
    v
}

/// The lattice start as a LAMMPS dump (`id type mol x y z radius`), the
/// same snapshot at each of `steps`.
fn dump_of_the_start(deck: &Path, steps: &[u64]) -> std::path::PathBuf {
    let atoms = read_atoms(deck);
    let mut dump = String::new();
    for step in steps {
        dump.push_str(&format!(
            "ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS ff ff ff\n-0.05 0.05\n-0.05 0.05\n-0.12 0.12\nITEM: ATOMS id type mol x y z radius\n",
            atoms.len()
        ));
        for (id, (mol, c, r)) in atoms.iter().enumerate() {
            dump.push_str(&format!(
                "{} 1 {mol} {:.12e} {:.12e} {:.12e} {r:e}\n",
                id + 1,
                c.x,
                c.y,
                c.z
            ));
        }
    }
    let path = deck.join(DUMP_FILE.trim_end_matches(".gz"));
    std::fs::write(&path, dump).expect("deck test");
    path
}

/// A dump of the lattice start written as LAMMPS writes one comes back
/// through the deck's `import.toml` settings as tablets at the bodies'
/// centres: the template, frame and order agree.
#[test]
fn a_dump_of_the_deck_imports_at_the_bodies_centres() {
    let dir = tempdir("lammps-import");
    write_deck(&flat_study(25), Engine::Lammps, &dir).expect("deck test");
    let bodies = read_rigid(&dir);
    let dump_path = dump_of_the_start(&dir, &[0]);
    let import = std::fs::read_to_string(dir.join(IMPORT_FILE)).expect("deck test");
    assert!(import.contains(&format!("template = \"{TEMPLATE_FILE}\"")));
    assert!(import.contains("shape = \"flat\"") && import.contains("gravity = \"-y\""));
    let options = ImportOptions {
        template_path: Some(dir.join(TEMPLATE_FILE)),
        timestep_s: Some(2.5e-5),
        ..ImportOptions::default()
    };
    let (header, frames, report) =
        load_trajectory_with_report(&dump_path, &options).expect("deck test");
    assert_eq!(header.tablet_count(), 25);
    let fit = report.fit.expect("a per-sphere dump is fitted");
    assert!(fit.max_rms_residual_m < 1e-9, "{}", fit.max_rms_residual_m);
    for (pose, body) in frames[0].poses.iter().zip(&bodies) {
        assert!(pose.position.distance(body.centre) < 1e-9);
    }
}

/// `pancoat run CONFIG --trajectory DUMP --import-config DECK/import.toml`
/// coats and reports a dump made elsewhere and names where it came from.
#[test]
fn run_with_a_trajectory_coats_and_reports_a_dump() {
    let dir = tempdir("run-trajectory");
    let deck = dir.join("deck");
    write_deck(&flat_study(400), Engine::Lammps, &deck).expect("deck test");
    let dump = dump_of_the_start(&deck, &[0, 2000, 4000, 6000]);
    let out = dir.join("results");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_pancoat"))
        .arg("run")
        .arg(deck.join("pancoat.toml"))
        .arg("--trajectory")
        .arg(&dump)
        .arg("--import-config")
        .arg(deck.join(IMPORT_FILE))
        .arg("--out")
        .arg(&out)
        .arg("--quiet")
        .status()
        .expect("pancoat runs");
    assert!(status.success());
    let results: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("results.json")).expect("results.json"),
    )
    .expect("results.json parses");
    let engine = results["provenance"]["dem_engine"]
        .as_str()
        .expect("dem_engine");
    assert!(
        engine.starts_with("imported from") && engine.ends_with("tablets.dump"),
        "{engine}"
    );
    assert_eq!(results["coating"]["tablets"].as_u64(), Some(400));
    assert_eq!(results["coating"]["frames"].as_u64(), Some(4));
    let ratio = results["coating"]["setups"][0]["thickness_ratio"].as_f64();
    assert!(ratio.is_some_and(f64::is_finite), "{ratio:?}");
    assert!(out.join("report.html").exists() && out.join("coating.json").exists());
}

#[test]
fn liggghts_deck_of_a_baffled_pan_and_lammps_refusal() {
    let mut config = StudyConfig::default();
    config.tablets.shape = ShapeName::Flat;
    config.tablets.count = 50;
    config.pan.baffles = 4;
    let study = Study::try_from(config).expect("deck test");
    let dir = tempdir("liggghts-baffled");
    let case = write_deck(&study, Engine::Liggghts, &dir)
        .expect("deck test")
        .case;
    // The free cylinder stops at the baffles' tips (8 mm from the wall).
    let tip = 0.0358 - 8e-3;
    assert!(
        (case.free_radius_m - tip).abs() < 2e-4,
        "{}",
        case.free_radius_m
    );
    let script = std::fs::read_to_string(dir.join("in.pancoat")).expect("deck test");
    let fill = script
        .lines()
        .find(|l| l.starts_with("region fill cylinder z"))
        .expect("deck test");
    let fill_radius = numbers(&fill["region fill cylinder z".len()..].replace("units box", ""))[2];
    assert!(fill_radius + case.shape.bounding_radius_m <= tip, "{fill}");
    assert!(script.contains("nparticles 50"));
    let stl = std::fs::read(dir.join("pan.stl")).expect("deck test");
    let triangles = u32::from_le_bytes(stl[80..84].try_into().expect("deck test")) as usize;
    assert_eq!(stl.len(), 84 + 50 * triangles);
    // LAMMPS takes straight baffles as rotating blocks (each a wall of its
    // own, side out), at their places round the axis, and refuses leaning
    // ones by key.
    let lammps = tempdir("lammps-baffled");
    write_deck(&study, Engine::Lammps, &lammps).expect("straight baffles are blocks");
    let script = std::fs::read_to_string(lammps.join("in.pancoat")).expect("deck test");
    let blocks: Vec<&str> = script
        .lines()
        .filter(|l| l.starts_with("region baffle_turning_"))
        .collect();
    assert_eq!(blocks.len(), 4);
    for (k, block) in blocks.iter().enumerate() {
        let v = numbers(
            &block[block.find("block").expect("a block") + 5..block.find("side").expect("side")],
        );
        assert!(
            (v[0] - tip).abs() < 1e-9 && (v[3] - v[2] - 2e-3).abs() < 1e-9,
            "{block}"
        );
        assert!(block.contains(&format!("rotate v_baffle_turning_{k} 0 0 0 0 0 1")));
        let place = script
            .lines()
            .find(|l| l.starts_with(&format!("variable baffle_turning_{k} equal")))
            .expect("the baffle's turn");
        let value = place.split_whitespace().nth(3).expect("a value");
        let offset: f64 = (value.split("2.0*PI").next().expect("its place"))
            .trim_end_matches(['+', '-'])
            .parse()
            .expect("its place");
        assert!(
            (offset - std::f64::consts::FRAC_PI_2 * k as f64).abs() < 1e-9,
            "{place}"
        );
    }
    let mut leaning = StudyConfig::default();
    leaning.tablets.count = 50;
    leaning.pan.baffles = 4;
    leaning.pan.baffle_angle_deg = 20.0;
    let leaning = Study::try_from(leaning).expect("a leaning baffle is a valid pan");
    let refused = write_deck(&leaning, Engine::Lammps, &tempdir("lammps-leaning"))
        .expect_err("LAMMPS refuses leaning baffles");
    assert!(
        format!("{refused:#}").contains("pan.baffle_angle_deg"),
        "{refused:#}"
    );
}

fn tempdir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("pancoat-decks-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("deck test");
    dir
}
