//! Imports: CSV round trips, LIGGGHTS/LAMMPS dumps (per body and per sphere
//! with the Kabsch fit), frame mapping, malformed input.

mod common;

use std::io::Write;

use common::{header, random_frames, temp_dir, Rng};
use glam::{DQuat, DVec3};
use pancoat_geometry::clump::read_template;
use pancoat_geometry::{ClumpSphere, Pose};
use pancoat_trajectory::kabsch::fit_rigid;
use pancoat_trajectory::{
    load_trajectory, load_trajectory_with_report, save_trajectory, write_pctraj, ImportOptions,
    InputFormat, ShapeChoice, SourceFrame, TrajectoryError,
};

/// The anchors' 7-sphere flat-tablet clump (m): a centre sphere and a ring
/// of six at 2.495 mm, radius 1.52 mm.
const TABLET7: &str = "# 7-sphere clump\n0 0 0 1.52e-3\n2.495e-3 0 0 1.52e-3\n1.2475e-3 2.160733e-3 0 1.52e-3\n-1.2475e-3 2.160733e-3 0 1.52e-3\n-2.495e-3 0 0 1.52e-3\n-1.2475e-3 -2.160733e-3 0 1.52e-3\n1.2475e-3 -2.160733e-3 0 1.52e-3\n";

fn template() -> Vec<ClumpSphere> {
    read_template(TABLET7, "tablet7").expect("template")
}

/// The pose error in metres: the largest displacement of a point of the
/// tablet's bounding box (4.1 mm x 4.1 mm x 1.6 mm corners) between the two poses.
fn pose_error_m(got: &Pose, want: &Pose) -> f64 {
    let mut worst: f64 = 0.0;
    for corner in 0..8 {
        let sign = |bit: usize| if corner & (1 << bit) == 0 { -1.0 } else { 1.0 };
        let local = DVec3::new(4.1e-3 * sign(0), 4.1e-3 * sign(1), 1.6e-3 * sign(2));
        worst = worst.max((got.transform_point(local) - want.transform_point(local)).length());
    }
    worst
}

fn assert_pose_close(got: &Pose, want: &Pose, tol: f64, what: &str) {
    let dp = (got.position - want.position).length();
    // q and -q are the same rotation.
    let dq = (got.orientation - want.orientation)
        .length()
        .min((got.orientation + want.orientation).length());
    assert!(
        dp < tol && dq < tol,
        "{what}: position off {dp:e}, quaternion off {dq:e}"
    );
}

#[test]
fn native_to_csv_to_native_keeps_poses_to_1e_12() {
    let dir = temp_dir("csv-roundtrip");
    let mut rng = Rng(11);
    let frames = random_frames(&mut rng, 17, 6, false);
    let native = dir.join("a.pctraj");
    write_pctraj(&native, &header(17), &frames).expect("write");
    let (h, loaded) = load_trajectory(&native, &ImportOptions::default()).expect("load");
    let csv = dir.join("a.csv");
    save_trajectory(&csv, &h, &loaded).expect("csv");
    let options = ImportOptions {
        shape: Some(ShapeChoice::Record(Box::new(h.shapes[0].clone()))),
        ..ImportOptions::default()
    };
    let (h2, from_csv) = load_trajectory(&csv, &options).expect("csv load");
    assert_eq!(h2.tablet_count(), 17);
    let native2 = dir.join("b.pctraj");
    save_trajectory(&native2, &h2, &from_csv).expect("write again");
    let (_, back) = load_trajectory(&native2, &ImportOptions::default()).expect("reload");
    assert_eq!(back.len(), frames.len());
    for (k, (a, b)) in frames.iter().zip(&back).enumerate() {
        assert!((a.time_s - b.time_s).abs() <= 1e-12);
        for (i, (p, q)) in a.poses.iter().zip(&b.poses).enumerate() {
            assert_pose_close(q, p, 1e-12, &format!("frame {k} tablet {i}"));
        }
    }
}

#[test]
fn csv_with_extra_columns_and_shuffled_rows_is_read() {
    let dir = temp_dir("csv-extra");
    let path = dir.join("a.csv");
    std::fs::write(
        &path,
        "note,time,tablet,x,y,z,qw,qx,qy,qz\n\
         b,0.1,1,4,5,6,1,0,0,0\n\
         a,0.0,1,1,2,3,0,1,0,0\n\
         c,0.0,0,0,0,0,1,0,0,0\n\
         d,0.1,0,7,8,9,0,0,0,1\n",
    )
    .expect("test value");
    let (h, frames) = load_trajectory(&path, &ImportOptions::default()).expect("load");
    assert_eq!(h.tablet_count(), 2);
    assert_eq!(h.shapes[0].name, "flat");
    assert_eq!(frames.len(), 2);
    assert_eq!(frames[0].poses[1].position, DVec3::new(1.0, 2.0, 3.0));
    assert_eq!(
        frames[0].poses[1].orientation,
        DQuat::from_xyzw(1.0, 0.0, 0.0, 0.0)
    );
    assert_eq!(frames[1].time_s, 0.1);
    assert_eq!(frames[1].poses[0].position, DVec3::new(7.0, 8.0, 9.0));
}

fn expect_parse_error(path: &std::path::Path, options: &ImportOptions, line: usize, words: &str) {
    match load_trajectory(path, options) {
        Err(TrajectoryError::Parse {
            line: at, reason, ..
        }) => {
            assert_eq!(at, line, "{reason}");
            assert!(
                reason.contains(words),
                "`{reason}` should mention `{words}`"
            );
        }
        other => panic!("expected a parse error on line {line}, got {other:?}"),
    }
}

#[test]
fn malformed_csv_names_the_line() {
    let dir = temp_dir("csv-bad");
    let path = dir.join("bad.csv");
    let options = ImportOptions::default();
    std::fs::write(&path, "time,tablet,x,y,z,qw,qx,qy\n").expect("test value");
    expect_parse_error(&path, &options, 1, "qz");
    std::fs::write(
        &path,
        "time,tablet,x,y,z,qw,qx,qy,qz\n0,0,0,0,0,1,0,0,0\n0,1,0,zero,0,1,0,0,0\n",
    )
    .expect("test value");
    expect_parse_error(&path, &options, 3, "`y`");
    std::fs::write(
        &path,
        "time,tablet,x,y,z,qw,qx,qy,qz\n0,0,0,0,0,1,0,0,0\n0,1,0,0,0,2,0,0,0\n",
    )
    .expect("test value");
    expect_parse_error(&path, &options, 3, "norm");
    std::fs::write(
        &path,
        "time,tablet,x,y,z,qw,qx,qy,qz\n0,0,0,0,0,1,0,0,0\n0,0,1,0,0,1,0,0,0\n",
    )
    .expect("test value");
    expect_parse_error(&path, &options, 3, "twice");
    std::fs::write(
        &path,
        "time,tablet,x,y,z,qw,qx,qy,qz\n0,0,0,0,0,1,0,0,0\n0,1,0,0,0,1,0,0,0\n1,0,0,0,0,1,0,0,0\n",
    )
    .expect("test value");
    expect_parse_error(&path, &options, 4, "same tablets");
    std::fs::write(&path, "time,tablet,x,y,z,qw,qx,qy,qz\n0,0,0,0\n").expect("test value");
    expect_parse_error(&path, &options, 2, "missing");
}

#[test]
fn kabsch_recovers_random_poses_from_noisy_spheres() {
    let spheres = template();
    let centres: Vec<DVec3> = spheres.iter().map(|s| s.centre).collect();
    let mut rng = Rng(21);
    for case in 0..500 {
        let truth = rng.pose(0.05);
        let observed: Vec<DVec3> = centres
            .iter()
            .map(|c| truth.transform_point(*c) + rng.vec3(1e-9))
            .collect();
        let fit = fit_rigid(&centres, &observed).expect("fit");
        // With 1e-9 m noise on a 2.5 mm lever the rotation is only known to
        // ~4e-7 rad, so the pose is compared by where it puts the tablet.
        let error = pose_error_m(&fit.pose, &truth);
        assert!(error < 1e-8, "case {case}: pose error {error:e} m");
        assert!(
            fit.rms_residual < 2e-9,
            "case {case}: residual {}",
            fit.rms_residual
        );
        // Without noise the pose comes back to rounding.
        let exact: Vec<DVec3> = centres.iter().map(|c| truth.transform_point(*c)).collect();
        let fit = fit_rigid(&centres, &exact).expect("fit");
        assert_pose_close(&fit.pose, &truth, 1e-12, &format!("case {case}, no noise"));
    }
}

/// Writes a LIGGGHTS-style per-sphere dump of bodies at `poses` (source frame).
fn sphere_dump(
    frames: &[(u64, Vec<Pose>)],
    spheres: &[ClumpSphere],
    noise: f64,
    rng: &mut Rng,
) -> String {
    let mut out = String::new();
    for (step, poses) in frames {
        let n = poses.len() * spheres.len();
        out.push_str(&format!(
            "ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{n}\nITEM: BOX BOUNDS ff ff ff\n-0.1 0.1\n-0.1 0.1\n-0.1 0.1\nITEM: ATOMS id type mol x y z radius\n"
        ));
        for (body, pose) in poses.iter().enumerate() {
            for (k, s) in spheres.iter().enumerate() {
                let p = pose.transform_point(s.centre) + rng.vec3(noise);
                let id = body * spheres.len() + k + 1;
                out.push_str(&format!(
                    "{id} 1 {} {:.17e} {:.17e} {:.17e} {}\n",
                    body + 1,
                    p.x,
                    p.y,
                    p.z,
                    s.radius
                ));
            }
        }
    }
    out
}

#[test]
fn per_sphere_dump_gives_poses_in_the_world_frame() {
    let dir = temp_dir("dump-spheres");
    let spheres = template();
    let mut rng = Rng(31);
    // Source: drum axis x, gravity -z, centre at (0.075, 0, 0), as in the anchors.
    let centre = DVec3::new(0.075, 0.0, 0.0);
    let frames: Vec<(u64, Vec<Pose>)> = (0..3)
        .map(|k| {
            (
                k * 5000,
                (0..4)
                    .map(|_| {
                        let mut p = rng.pose(0.03);
                        p.position += centre;
                        p
                    })
                    .collect(),
            )
        })
        .collect();
    let text = sphere_dump(&frames, &spheres, 1e-9, &mut rng);
    let path = dir.join("tablets.dump.gz");
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    gz.write_all(text.as_bytes()).expect("test value");
    std::fs::write(&path, gz.finish().expect("test value")).expect("test value");
    let options = ImportOptions {
        template_spheres: Some(spheres.clone()),
        timestep_s: Some(1e-5),
        source_frame: SourceFrame {
            pan_axis: DVec3::X,
            gravity: DVec3::NEG_Z,
            pan_centre: centre,
            metres_per_unit: 1.0,
        },
        ..ImportOptions::default()
    };
    let (header, loaded, report) = load_trajectory_with_report(&path, &options).expect("import");
    assert!(report.gzip);
    assert_eq!(report.format, InputFormat::Dump);
    assert_eq!(header.shapes[0].name, "flat", "{}", report.shape_note);
    let fit = report.fit.expect("fit report");
    assert!(fit.max_rms_residual_m < 2e-9, "{fit:?}");
    // Source -> world by hand: (x, y, z) -> (y, z, x) for positions.
    let swap = DQuat::from_mat3(&glam::DMat3::from_cols(DVec3::Z, DVec3::X, DVec3::Y));
    for (k, (step, poses)) in frames.iter().enumerate() {
        assert!((loaded[k].time_s - *step as f64 * 1e-5).abs() < 1e-15);
        for (i, truth) in poses.iter().enumerate() {
            let p = truth.position - centre;
            let want = Pose {
                position: DVec3::new(p.y, p.z, p.x),
                orientation: swap * truth.orientation,
            };
            let error = pose_error_m(&loaded[k].poses[i], &want);
            assert!(error < 1e-8, "frame {k} body {i}: pose error {error:e} m");
        }
    }
}

#[test]
fn per_body_dump_with_quaternions_and_scaled_units() {
    let dir = temp_dir("dump-bodies");
    let path = dir.join("bodies.dump");
    std::fs::write(
        &path,
        "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n-50 50\n-50 50\n-50 50\n\
         ITEM: ATOMS id type x y z quat1 quat2 quat3 quat4 vx vy vz\n\
         2 1 10 20 30 0 0 0 1 1 2 3\n\
         1 1 1 2 3 1 0 0 0 0 0 0\n",
    )
    .expect("test value");
    let options = ImportOptions {
        timestep_s: Some(1e-4),
        source_frame: SourceFrame {
            metres_per_unit: 1e-3,
            ..SourceFrame::default()
        },
        shape: Some(ShapeChoice::Builtin("biconvex".into())),
        ..ImportOptions::default()
    };
    let (header, frames) = load_trajectory(&path, &options).expect("import");
    assert_eq!(header.shapes[0].name, "biconvex");
    assert_eq!(frames.len(), 1);
    assert!((frames[0].time_s - 0.01).abs() < 1e-15);
    let f = &frames[0];
    assert!((f.poses[0].position - DVec3::new(1e-3, 2e-3, 3e-3)).length() < 1e-15);
    assert!((f.poses[1].position - DVec3::new(0.01, 0.02, 0.03)).length() < 1e-15);
    assert_eq!(f.poses[1].orientation, DQuat::from_xyzw(0.0, 0.0, 1.0, 0.0));
    let v = f.velocities.as_ref().expect("velocities")[1];
    assert!((v - DVec3::new(1e-3, 2e-3, 3e-3)).length() < 1e-15);
}

#[test]
fn malformed_dumps_name_the_line() {
    let dir = temp_dir("dump-bad");
    let path = dir.join("bad.dump");
    let options = ImportOptions {
        template_spheres: Some(template()),
        timestep_s: Some(1e-5),
        format: Some(InputFormat::Dump),
        ..ImportOptions::default()
    };
    let head =
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n";
    std::fs::write(
        &path,
        format!("{head}ITEM: ATOMS id type mol x y z\n1 1 1 0 0 0\n2 1 1 0 0\n"),
    )
    .expect("test value");
    expect_parse_error(&path, &options, 11, "5 values");
    std::fs::write(
        &path,
        format!("{head}ITEM: ATOMS id type mol x y z\n1 1 1 0 0 0\n2 1 1 0 0 nan0\n"),
    )
    .expect("test value");
    expect_parse_error(&path, &options, 11, "not all numbers");
    std::fs::write(
        &path,
        format!("{head}ITEM: ATOMS id type mol x y z\n1 1 1 0 0 0\n"),
    )
    .expect("test value");
    expect_parse_error(&path, &options, 11, "cut off");
    std::fs::write(
        &path,
        format!("{head}ITEM: ATOMS id type mol x y z\n1 1 1 0 0 0\n2 1 1 0 0 0\n"),
    )
    .expect("test value");
    expect_parse_error(&path, &options, 9, "2 spheres but the template has 7");
    std::fs::write(&path, "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\nseven\n").expect("test value");
    expect_parse_error(&path, &options, 4, "atom count");
    let no_dt = ImportOptions {
        timestep_s: None,
        ..options.clone()
    };
    std::fs::write(&path, "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n0\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\nITEM: ATOMS id type mol x y z\n").expect("test value");
    expect_parse_error(&path, &no_dt, 1, "--timestep");
}

#[test]
fn spheres_out_of_template_order_are_matched_by_position() {
    let dir = temp_dir("dump-shuffled");
    let spheres = template();
    let mut rng = Rng(51);
    let truths: Vec<Pose> = (0..5).map(|_| rng.pose(0.03)).collect();
    let text = sphere_dump(&[(0, truths.clone())], &spheres, 1e-9, &mut rng);
    // Reverse the sphere rows of every body: ids stay in file order but no
    // longer follow the template.
    let lines: Vec<&str> = text.lines().collect();
    let (head, rows) = lines.split_at(9);
    let mut shuffled: Vec<String> = head.iter().map(|l| l.to_string()).collect();
    for body in rows.chunks(7) {
        let ids: Vec<&str> = body
            .iter()
            .map(|l| l.split_once(' ').expect("id").0)
            .collect();
        for (row, id) in body.iter().rev().zip(ids) {
            shuffled.push(format!("{id} {}", row.split_once(' ').expect("id").1));
        }
    }
    let path = dir.join("shuffled.dump");
    std::fs::write(&path, shuffled.join("\n") + "\n").expect("write");
    let options = ImportOptions {
        template_spheres: Some(spheres),
        timestep_s: Some(1e-5),
        ..ImportOptions::default()
    };
    let (_, frames, report) = load_trajectory_with_report(&path, &options).expect("import");
    let fit = report.fit.expect("fit");
    assert_eq!(fit.reordered_bodies, 5);
    assert!(fit.max_rms_residual_m < 2e-9, "{fit:?}");
    // The template is symmetric (hexagon), so only the centroid and the
    // tablet axis are unique.
    for (got, truth) in frames[0].poses.iter().zip(&truths) {
        assert!((got.position - truth.position).length() < 1e-8);
        let axis = |p: &Pose| p.transform_vector(DVec3::Z);
        assert!(axis(got).dot(axis(truth)).abs() > 1.0 - 1e-10);
    }
}

#[test]
fn csv_round_trip_keeps_extreme_values() {
    let dir = temp_dir("csv-extreme");
    let mut rng = Rng(61);
    let mut frames = random_frames(&mut rng, 6, 4, true);
    for frame in &mut frames {
        for pose in &mut frame.poses {
            pose.position *= [1e-300, 1e-7, 1.0, 1e20][rng.below(4)];
        }
    }
    let path = dir.join("x.csv");
    save_trajectory(&path, &header(6), &frames).expect("csv");
    let (_, back) = load_trajectory(&path, &ImportOptions::default()).expect("load");
    for (a, b) in frames.iter().zip(&back) {
        assert_eq!(a.time_s, b.time_s);
        assert_eq!(a.velocities, b.velocities);
        assert_eq!(a.angular_velocities, b.angular_velocities);
        for (p, q) in a.poses.iter().zip(&b.poses) {
            assert_eq!(p.position, q.position);
            assert!((p.orientation - q.orientation).length() < 1e-15);
        }
    }
}
