//! Custom tablets from STL/OBJ, and mesh export.

use std::path::PathBuf;

use pancoat_geometry::{
    builtin_tablets, export_mesh, import_mesh, GeometryError, ImportOptions, MeshFormat, Surface,
};

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pancoat-geometry-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

#[test]
fn stl_round_trip_keeps_geometry_and_tags() {
    let dir = temp_dir("stl");
    for builtin in builtin_tablets() {
        let tablet = builtin.build().expect("builds");
        let path = dir.join(format!("{}.stl", builtin.name));
        export_mesh(&tablet.mesh, &path, MeshFormat::Stl, 1e3).expect("writes");
        let back = import_mesh(&path, ImportOptions::default()).expect("reads back");
        assert_eq!(back.triangle_count(), tablet.mesh.triangle_count());
        assert_eq!(back.vertices.len(), tablet.mesh.vertices.len());
        let (v0, v1) = (tablet.mesh.volume(), back.volume());
        assert!((v0 - v1).abs() / v0 < 1e-5, "{v0} vs {v1}");
        let (a0, a1) = (tablet.areas(), back.tagged_areas());
        assert!(
            (a0.cap_m2 - a1.cap_m2).abs() / a0.cap_m2 < 1e-5,
            "{}: {a0:?} vs {a1:?}",
            builtin.name
        );
        assert!((a0.band_m2 - a1.band_m2).abs() / a0.band_m2 < 1e-5);
    }
}

#[test]
fn obj_export_groups_cap_and_band_and_reads_back() {
    let dir = temp_dir("obj");
    let tablet = builtin_tablets()[0].build().expect("builds");
    let path = dir.join("biconvex.obj");
    export_mesh(&tablet.mesh, &path, MeshFormat::Obj, 1e3).expect("writes");
    let text = std::fs::read_to_string(&path).expect("reads");
    let groups: Vec<&str> = text.lines().filter(|l| l.starts_with("g ")).collect();
    assert_eq!(groups, ["g cap", "g band"]);
    let cap_faces = text
        .lines()
        .skip_while(|l| *l != "g cap")
        .skip(1)
        .take_while(|l| l.starts_with("f "))
        .count();
    let expected = tablet
        .mesh
        .tags
        .iter()
        .filter(|t| **t == Surface::Cap)
        .count();
    assert_eq!(cap_faces, expected);
    let back = import_mesh(&path, ImportOptions::default()).expect("reads back");
    assert_eq!(back.tags, tablet.mesh.tags);
}

#[test]
fn ply_export_writes_every_face_with_its_tag() {
    let dir = temp_dir("ply");
    let tablet = builtin_tablets()[3].build().expect("builds");
    let path = dir.join("star.ply");
    export_mesh(&tablet.mesh, &path, MeshFormat::Ply, 1e3).expect("writes");
    let text = std::fs::read_to_string(&path).expect("reads");
    assert!(text.contains(&format!("element face {}", tablet.mesh.triangle_count())));
    let band_lines = text
        .lines()
        .filter(|l| l.starts_with("3 ") && l.ends_with(" 1"))
        .count();
    assert_eq!(
        band_lines,
        tablet
            .mesh
            .tags
            .iter()
            .filter(|t| **t == Surface::Band)
            .count()
    );
}

#[test]
fn open_stl_is_refused_with_a_clear_error() {
    let dir = temp_dir("open");
    let tablet = builtin_tablets()[1].build().expect("builds");
    let mut open = tablet.mesh.clone();
    open.triangles.pop();
    open.tags.pop();
    let path = dir.join("open.stl");
    export_mesh(&open, &path, MeshFormat::Stl, 1e3).expect("writes");
    let error = import_mesh(&path, ImportOptions::default()).expect_err("not watertight");
    assert!(
        matches!(error, GeometryError::NotWatertight { .. }),
        "{error}"
    );
    let message = error.to_string();
    assert!(
        message.contains("open.stl") && message.contains("not watertight"),
        "{message}"
    );
}

#[test]
fn flipped_triangle_and_garbage_files_are_refused() {
    let dir = temp_dir("flip");
    let tablet = builtin_tablets()[1].build().expect("builds");
    let mut flipped = tablet.mesh.clone();
    flipped.triangles[0].swap(1, 2);
    let path = dir.join("flipped.stl");
    export_mesh(&flipped, &path, MeshFormat::Stl, 1e3).expect("writes");
    let error = import_mesh(&path, ImportOptions::default()).expect_err("inconsistent");
    assert!(
        matches!(error, GeometryError::InconsistentOrientation { .. }),
        "{error}"
    );
    let garbage = dir.join("garbage.stl");
    std::fs::write(&garbage, b"solid x\nfacet nonsense\n").expect("writes");
    assert!(import_mesh(&garbage, ImportOptions::default()).is_err());
    let missing = dir.join("missing.obj");
    assert!(import_mesh(&missing, ImportOptions::default())
        .expect_err("missing")
        .to_string()
        .contains("missing.obj"));
    assert!(import_mesh(&dir.join("x.step"), ImportOptions::default()).is_err());
}
