//! The LIGGGHTS fixture: a real `fix multisphere` dump of the anchors' case
//! (1000 flat tablets of 7 spheres, drum axis x, gravity -z, dt 1e-5, dumps
//! every 5000 steps), imported and converted to VTK.

mod common;

use std::path::PathBuf;

use common::{check_triangle_cells, data_array, flat_shape, temp_dir};
use pancoat_trajectory::vtk::VtkSeriesWriter;
use pancoat_trajectory::{
    load_trajectory_with_report, ImportOptions, PanRecord, ShapeChoice, SourceFrame,
};

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

fn options(shape: Option<ShapeChoice>) -> ImportOptions {
    ImportOptions {
        template_path: Some(fixture("tablet7.multisphere")),
        timestep_s: Some(1e-5),
        source_frame: SourceFrame {
            pan_axis: glam::DVec3::X,
            gravity: glam::DVec3::NEG_Z,
            ..SourceFrame::default()
        },
        shape,
        pan: Some(PanRecord {
            radius_m: 0.0358,
            length_m: 0.150,
            speed_rpm: 20.0,
        }),
        ..ImportOptions::default()
    }
}

#[test]
fn liggghts_multisphere_dump_imports_and_converts_to_vtk() {
    let dump = fixture("liggghts_tablets7_3frames.dump.gz");
    if !dump.exists() || !fixture("tablet7.multisphere").exists() {
        println!(
            "SKIPPED: the LIGGGHTS fixture {} (and tablet7.multisphere beside it) is not there yet",
            dump.display()
        );
        return;
    }
    // Default shape: the nearest built-in to the template, which must be `flat`.
    let (header, frames, report) =
        load_trajectory_with_report(&dump, &options(None)).expect("import");
    assert_eq!(header.shapes[0].name, "flat", "{}", report.shape_note);
    assert_eq!(frames.len(), 3);
    let tablets = header.tablet_count();
    assert!(tablets > 0);
    // Dumps every 5000 steps of 1e-5 s: frames 0.05 s apart.
    for pair in frames.windows(2) {
        assert!(
            (pair[1].time_s - pair[0].time_s - 0.05).abs() < 1e-9,
            "{} -> {}",
            pair[0].time_s,
            pair[1].time_s
        );
    }
    // LIGGGHTS keeps the clumps rigid: the fit residual is rounding only.
    let fit = report.fit.expect("per-sphere fit");
    println!(
        "{tablets} tablets; fit residual max {:e} m, mean {:e} m",
        fit.max_rms_residual_m, fit.mean_rms_residual_m
    );
    // The dump prints 6 significant digits (~1e-8 m on these coordinates).
    assert!(fit.max_rms_residual_m < 2e-7, "{fit:?}");
    assert_eq!(
        fit.reordered_bodies, 0,
        "LIGGGHTS writes the spheres in template order"
    );
    assert_eq!(tablets, 1000);
    // Times: TIMESTEP 0, 5000, 10000 at 1e-5 s.
    for (frame, want) in frames.iter().zip([0.0, 0.05, 0.10]) {
        assert!((frame.time_s - want).abs() < 1e-12);
    }
    // Mean tablet centre per frame from the fixture's README (LIGGGHTS
    // frame, 6 digits), mapped by hand: LIGGGHTS (x, y, z) -> pancoat (y, z, x).
    let readme_means = [
        [0.000197, 0.015165, -0.012920],
        [0.000233, 0.014736, -0.013071],
        [0.000239, 0.013840, -0.013827],
    ];
    for (frame, [x, y, z]) in frames.iter().zip(readme_means) {
        let mean = frame.poses.iter().map(|p| p.position).sum::<glam::DVec3>() / tablets as f64;
        let want = glam::DVec3::new(y, z, x);
        assert!(
            (mean - want).length() < 2e-6,
            "mean centre {mean} vs {want}"
        );
        assert!(mean.x > 0.0, "the bed leans to +x, where the wall rises");
    }
    check_orientations_against_raw_spheres(&dump, &frames[0].poses);
    // Every tablet centroid inside the drum (radius 35.8 mm, length 150 mm)
    // and the bed below the axis (gravity -y in pancoat's frame).
    for frame in &frames {
        let mut mean_y = 0.0;
        for pose in &frame.poses {
            let p = pose.position;
            assert!((p.x * p.x + p.y * p.y).sqrt() < 0.0358, "{p}");
            assert!(p.z.abs() < 0.075, "{p}");
            // The tablet axis is a unit vector after the fit.
            assert!((pose.orientation.length() - 1.0).abs() < 1e-12);
            mean_y += p.y / tablets as f64;
        }
        assert!(
            mean_y < -0.005,
            "bed centroid y = {mean_y} m should be below the axis"
        );
    }
    // VTK export, with a coarse flat mesh to keep the files small.
    let (header, frames, _) = load_trajectory_with_report(
        &dump,
        &options(Some(ShapeChoice::Record(Box::new(flat_shape())))),
    )
    .expect("import");
    let dir = temp_dir("liggghts-vtk");
    let mut series = VtkSeriesWriter::create(&dir, "tablets", &header).expect("series");
    for frame in &frames {
        series.write_frame(&header, frame, None).expect("frame");
    }
    series.finish().expect("pvd");
    let triangles = header.shapes[0].mesh.triangles.len();
    for k in 0..3 {
        let text =
            std::fs::read_to_string(dir.join(format!("tablets_{k:05}.vtu"))).expect("test value");
        let doc = roxmltree::Document::parse(&text).expect("XML");
        let (_, cells) = check_triangle_cells(&doc);
        assert_eq!(cells, tablets * triangles);
        assert_eq!(data_array(&doc, "tablet_id").len(), cells);
    }
    assert!(dir.join("tablets.pvd").exists() && dir.join("tablets_pan.vtu").exists());
}

/// The README's independent recipe: within body m the first atom is the
/// centre sphere; template x points to the second atom, template z (disc
/// axis) is normalize(s1 x s2) of the first two ring spheres.
fn check_orientations_against_raw_spheres(
    dump: &std::path::Path,
    poses: &[pancoat_geometry::Pose],
) {
    use std::io::Read;
    let mut text = String::new();
    flate2::read::GzDecoder::new(std::fs::File::open(dump).expect("fixture"))
        .read_to_string(&mut text)
        .expect("gzip");
    let rows: Vec<glam::DVec3> = text
        .lines()
        .skip(9)
        .take(7000)
        .map(|l| {
            let v: Vec<f64> = l
                .split_whitespace()
                .map(|x| x.parse().expect("number"))
                .collect();
            glam::DVec3::new(v[3], v[4], v[5])
        })
        .collect();
    let to_pancoat = |v: glam::DVec3| glam::DVec3::new(v.y, v.z, v.x);
    for body in (0..1000).step_by(37) {
        let centre = rows[7 * body];
        let (s1, s2) = (rows[7 * body + 1] - centre, rows[7 * body + 2] - centre);
        let x_axis = to_pancoat(s1.normalize());
        let z_axis = to_pancoat(s1.cross(s2).normalize());
        let pose = &poses[body];
        let got_x = pose.transform_vector(glam::DVec3::X);
        let got_z = pose.transform_vector(glam::DVec3::Z);
        assert!(
            got_x.angle_between(x_axis) < 2e-4,
            "body {body}: x axis off by {} rad",
            got_x.angle_between(x_axis)
        );
        assert!(
            got_z.angle_between(z_axis) < 2e-4,
            "body {body}: z axis off by {} rad",
            got_z.angle_between(z_axis)
        );
        assert!(
            (pose.position - to_pancoat(centre)).length() < 2e-7,
            "body {body}"
        );
    }
}

/// The streamed conversion (one snapshot in memory at a time) writes
/// exactly the frames the in-memory import reads, into a `.pctraj` that is
/// only renamed into place when whole.
#[test]
fn streamed_dump_conversion_equals_the_in_memory_import() {
    let dump = fixture("liggghts_tablets7_3frames.dump.gz");
    if !dump.exists() {
        println!("SKIPPED: the LIGGGHTS fixture is not there");
        return;
    }
    let options = options(None);
    let (header, frames, _) = load_trajectory_with_report(&dump, &options).expect("import");
    let out = temp_dir("streamed").join("streamed.pctraj");
    let (streamed_header, count, report) =
        pancoat_trajectory::stream_dump_to_pctraj(&dump, &options, &out).expect("streams");
    assert_eq!(count, frames.len());
    assert!(report.fit.is_some_and(|fit| fit.per_sphere));
    assert_eq!(streamed_header.tablet_shapes, header.tablet_shapes);
    assert_eq!(streamed_header.frame_interval_s, header.frame_interval_s);
    assert!(!out.with_file_name("streamed.pctraj.partial").exists());
    let mut reader = pancoat_trajectory::TrajectoryReader::open(&out).expect("opens");
    let read = reader.read_all().expect("reads");
    assert_eq!(read.len(), frames.len());
    for (got, want) in read.iter().zip(&frames) {
        assert_eq!(got.time_s, want.time_s);
        assert_eq!(got.poses, want.poses);
    }
}
