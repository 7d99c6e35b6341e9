//! The study's four default tablets (Table 1, Section 3.1) meet its numbers.

use pancoat_geometry::{builtin_tablets, Surface, STUDY_VOLUME_M3};

#[test]
fn every_default_tablet_has_the_study_volume_beta_and_size() {
    for builtin in builtin_tablets() {
        let tablet = builtin.build().expect("built-in tablet builds");
        let volume_error = (tablet.mass.volume_m3 - STUDY_VOLUME_M3) / STUDY_VOLUME_M3;
        let beta = tablet.areas().cap_band_ratio();
        let beta_error = (beta - builtin.study_beta) / builtin.study_beta;
        println!(
            "{:9} volume {:.2} mm^3 ({:+.3} %), beta {:.4} vs {} ({:+.3} %), {} triangles",
            builtin.name,
            tablet.mass.volume_m3 * 1e9,
            volume_error * 100.0,
            beta,
            builtin.study_beta,
            beta_error * 100.0,
            tablet.mesh.triangle_count()
        );
        assert!(
            volume_error.abs() < 0.005,
            "{}: volume off by {volume_error}",
            builtin.name
        );
        assert!(
            beta_error.abs() < 0.01,
            "{}: beta off by {beta_error}",
            builtin.name
        );
        assert!(
            builtin.shape.largest_dimension_mm() <= 10.0,
            "{}",
            builtin.name
        );
        let thickness = builtin.shape.thickness_mm();
        assert!(
            (3.0..=4.0).contains(&thickness),
            "{}: thickness {thickness}",
            builtin.name
        );
        let mass_mg = tablet.mass.mass_kg * 1e6;
        assert!(
            (mass_mg - 200.0).abs() < 1.0,
            "{}: mass {mass_mg} mg",
            builtin.name
        );
    }
}

#[test]
fn every_default_mesh_is_closed_and_tags_split_the_area() {
    for builtin in builtin_tablets() {
        let tablet = builtin.build().expect("built-in tablet builds");
        tablet
            .mesh
            .check_closed(builtin.name)
            .expect("closed and outward");
        assert!(tablet.mesh.volume() > 0.0);
        let areas = tablet.areas();
        let total = tablet.mesh.surface_area();
        assert!((areas.cap_m2 + areas.band_m2 - total).abs() < 1e-12 * total.max(1.0));
        assert_eq!(tablet.mesh.tags.len(), tablet.mesh.triangle_count());
        assert!(
            tablet.mesh.tags.contains(&Surface::Cap) && tablet.mesh.tags.contains(&Surface::Band)
        );
        // Centroid at the origin, axis along z: the mesh is symmetric in z.
        assert!(tablet.mass.centroid.length() < 1e-12);
        let (lo, hi) = tablet.mesh.bounds();
        assert!((lo.z + hi.z).abs() < 1e-12);
    }
}

#[test]
fn band_normals_are_horizontal_and_cap_normals_point_away_from_the_midplane() {
    for builtin in builtin_tablets() {
        let tablet = builtin.build().expect("built-in tablet builds");
        for t in 0..tablet.mesh.triangle_count() {
            let n = tablet.mesh.triangle_normal(t);
            let centre = tablet.mesh.corners(t).iter().copied().sum::<glam::DVec3>() / 3.0;
            match tablet.mesh.tags[t] {
                Surface::Band => assert!(n.z.abs() < 1e-9, "{} band normal {n}", builtin.name),
                Surface::Cap => assert!(n.z * centre.z > 0.0, "{} cap normal {n}", builtin.name),
            }
        }
    }
}

#[test]
fn shape_names_parse_their_aliases_and_name_the_built_ins() {
    use pancoat_geometry::ShapeName;
    for name in ShapeName::ALL {
        assert_eq!(name.as_str().parse::<ShapeName>(), Ok(name));
        assert_eq!(name.builtin().name, name.as_str());
        assert_eq!(name.builtin().shape_name, name);
    }
    assert_eq!("Flat-Faced".parse::<ShapeName>(), Ok(ShapeName::Flat));
    assert_eq!("oval".parse::<ShapeName>(), Ok(ShapeName::Ellipse));
    assert_eq!("rounded_star".parse::<ShapeName>(), Ok(ShapeName::Star));
    let error = "capsule".parse::<ShapeName>().expect_err("not a tablet");
    assert!(
        error.to_string().contains("biconvex, flat, ellipse, star"),
        "{error}"
    );
    // Table 1 and the caption of Fig. 11.
    assert_eq!(
        ShapeName::ALL.map(ShapeName::study_beta),
        [1.94, 1.323, 1.257, 1.143]
    );
}
