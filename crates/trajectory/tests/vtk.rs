//! ParaView export: the VTU/PVD files parsed back as XML and checked for
//! element counts, connectivity, offsets, types and cell data.

mod common;

use common::{check_triangle_cells, data_array, header, points, random_frames, temp_dir, Rng};
use pancoat_geometry::Surface;
use pancoat_trajectory::vtk::{VtkSeriesWriter, VtuEncoding};

#[test]
fn ascii_vtu_series_has_the_right_structure() {
    series_structure(VtuEncoding::Ascii, 1e-15);
}

#[test]
fn zlib_binary_vtu_series_has_the_right_structure() {
    // Points are float32 in binary files: ~4e-9 m at 5 cm.
    series_structure(VtuEncoding::ZlibBinary, 1e-8);
}

fn series_structure(encoding: VtuEncoding, point_tolerance_m: f64) {
    let dir = temp_dir(&format!("vtk-{encoding:?}"));
    let tablets = 3;
    let h = header(tablets);
    let mesh = &h.shapes[0].mesh;
    let mut rng = Rng(41);
    let frames = random_frames(&mut rng, tablets, 2, false);
    let mut series =
        VtkSeriesWriter::create_encoded(&dir, "tablets", &h, encoding).expect("create");
    let thickness: Vec<Vec<f64>> = (0..tablets)
        .map(|t| {
            (0..mesh.triangles.len())
                .map(|k| 1e-6 * (t * 1000 + k) as f64)
                .collect()
        })
        .collect();
    let first = series
        .write_frame(&h, &frames[0], Some(&thickness))
        .expect("frame 0");
    series.write_frame(&h, &frames[1], None).expect("frame 1");
    let pvd = series.finish().expect("pvd");

    let text = std::fs::read_to_string(&first).expect("test value");
    let doc = roxmltree::Document::parse(&text).expect("well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.attribute("type"), Some("UnstructuredGrid"));
    let (n_points, n_cells) = check_triangle_cells(&doc);
    assert_eq!(n_points, tablets * mesh.vertices.len());
    assert_eq!(n_cells, tablets * mesh.triangles.len());
    // Points are the mesh vertices moved to each tablet's pose.
    let xyz = points(&doc);
    for t in 0..tablets {
        for (k, v) in mesh.vertices.iter().enumerate() {
            let want = frames[0].poses[t].transform_point(*v);
            let at = 3 * (t * mesh.vertices.len() + k);
            let got = glam::DVec3::new(xyz[at], xyz[at + 1], xyz[at + 2]);
            assert!(
                (got - want).length() < point_tolerance_m,
                "tablet {t} vertex {k}"
            );
        }
    }
    let ids = data_array(&doc, "tablet_id");
    let surfaces = data_array(&doc, "surface");
    let coating = data_array(&doc, "coating_thickness_m");
    assert_eq!(
        (ids.len(), surfaces.len(), coating.len()),
        (n_cells, n_cells, n_cells)
    );
    let caps = mesh.tags.iter().filter(|t| **t == Surface::Cap).count();
    assert_eq!(
        surfaces.iter().filter(|s| **s == 0.0).count(),
        tablets * caps
    );
    assert_eq!(
        surfaces.iter().filter(|s| **s == 1.0).count(),
        tablets * (mesh.tags.len() - caps)
    );
    for t in 0..tablets {
        assert_eq!(
            ids.iter().filter(|i| **i == t as f64).count(),
            mesh.triangles.len()
        );
    }
    assert_eq!(coating[mesh.triangles.len() + 5], 1e-6 * 1005.0);

    let second = std::fs::read_to_string(dir.join("tablets_00001.vtu")).expect("test value");
    let doc = roxmltree::Document::parse(&second).expect("test value");
    assert!(!doc
        .descendants()
        .any(|n| n.attribute("Name") == Some("coating_thickness_m")));

    // The pan: 72 segments, wall and two end discs.
    let pan_text = std::fs::read_to_string(dir.join("tablets_pan.vtu")).expect("test value");
    let pan = roxmltree::Document::parse(&pan_text).expect("test value");
    assert_eq!(check_triangle_cells(&pan), (2 * 72 + 2, 4 * 72));
    let radius = points(&pan)
        .chunks(3)
        .take(144)
        .map(|p| (p[0] * p[0] + p[1] * p[1]).sqrt())
        .fold(0.0f64, f64::max);
    assert!((radius - 0.0358).abs() < point_tolerance_m);

    let pvd_text = std::fs::read_to_string(pvd).expect("test value");
    let pvd = roxmltree::Document::parse(&pvd_text).expect("test value");
    let sets: Vec<_> = pvd
        .descendants()
        .filter(|n| n.has_tag_name("DataSet"))
        .collect();
    assert_eq!(sets.len(), 4, "2 frames x (tablets + pan)");
    assert_eq!(sets[2].attribute("timestep"), Some("0.05"));
    assert_eq!(sets[2].attribute("file"), Some("tablets_00001.vtu"));
    assert_eq!(sets[3].attribute("file"), Some("tablets_pan.vtu"));
}

#[test]
fn wrong_thickness_length_is_refused() {
    let dir = temp_dir("vtk-bad");
    let h = header(1);
    let mut rng = Rng(42);
    let frames = random_frames(&mut rng, 1, 1, false);
    let mut series = VtkSeriesWriter::create(&dir, "t", &h).expect("create");
    let error = series
        .write_frame(&h, &frames[0], Some(&[vec![0.0; 3]]))
        .expect_err("3 values");
    assert!(error.to_string().contains("one per triangle"), "{error}");
}
