//! Multi-sphere clumps fitted by algorithm to every tablet (Table 1).

use pancoat_geometry::clump::{assess, read_template, write_template};
use pancoat_geometry::{builtin_tablets, fit_clump, ClumpOptions};

#[test]
fn default_clumps_lie_inside_and_cover_most_of_the_tablet() {
    for builtin in builtin_tablets() {
        let tablet = builtin.build().expect("built-in tablet builds");
        let clump = &tablet.clump;
        println!(
            "{:9} {} spheres: clump volume {:.2} mm^3, volume error {:+.1} %, coverage {:.1} %",
            builtin.name,
            clump.spheres.len(),
            clump.clump_volume_m3 * 1e9,
            clump.volume_error * 100.0,
            clump.coverage * 100.0
        );
        assert!((6..=14).contains(&clump.spheres.len()));
        assert!(
            clump.coverage > 0.5 && clump.coverage <= 1.0,
            "{}",
            clump.coverage
        );
        assert!(
            clump.volume_error < 0.0 && clump.volume_error > -0.5,
            "{}",
            clump.volume_error
        );
        let (lo, hi) = tablet.mesh.bounds();
        let slack = 1e-9;
        for s in &clump.spheres {
            assert!(s.radius > 0.0);
            assert!((s.centre - glam::DVec3::splat(s.radius))
                .cmpge(lo - slack)
                .all());
            assert!((s.centre + glam::DVec3::splat(s.radius))
                .cmple(hi + slack)
                .all());
        }
    }
}

#[test]
fn more_spheres_cover_more() {
    let tablet = builtin_tablets()[0].build().expect("biconvex");
    let mut last = 0.0;
    for count in [1, 4, 8, 14] {
        let clump = fit_clump(
            &tablet.mesh,
            ClumpOptions {
                sphere_count: count,
                grid_cells: 32,
            },
        )
        .expect("fits");
        assert!(
            clump.coverage >= last,
            "{count}: {} < {last}",
            clump.coverage
        );
        last = clump.coverage;
    }
    assert!(fit_clump(
        &tablet.mesh,
        ClumpOptions {
            sphere_count: 0,
            grid_cells: 32
        }
    )
    .is_err());
}

#[test]
fn the_liggghts_template_round_trips_and_is_assessed() {
    let flat = builtin_tablets()[1].build().expect("flat");
    let text = write_template(&flat.clump.spheres, "flat tablet");
    let back = read_template(&text, "test").expect("parses");
    assert_eq!(back.len(), flat.clump.spheres.len());
    for (a, b) in back.iter().zip(&flat.clump.spheres) {
        assert!((a.centre - b.centre).length() < 1e-12 && (a.radius - b.radius).abs() < 1e-12);
    }
    // The anchors' 7-sphere clump of the same flat tablet (8.03 x 3.04 mm).
    let anchor = "0 0 0 1.52e-3\n2.495e-3 0 0 1.52e-3\n1.2475e-3 2.160733e-3 0 1.52e-3\n\
                  -1.2475e-3 2.160733e-3 0 1.52e-3\n-2.495e-3 0 0 1.52e-3\n\
                  -1.2475e-3 -2.160733e-3 0 1.52e-3\n1.2475e-3 -2.160733e-3 0 1.52e-3\n";
    let spheres = read_template(anchor, "anchor").expect("parses");
    let assessed = assess(&flat.mesh, spheres, 40);
    println!(
        "anchor clump: volume error {:+.1} %, coverage {:.1} %",
        assessed.volume_error * 100.0,
        assessed.coverage * 100.0
    );
    assert!(flat.clump.coverage > assessed.coverage - 0.05);
    let error = read_template("1 2 3\n", "bad.txt")
        .expect_err("three numbers")
        .to_string();
    assert!(error.contains("bad.txt, line 1"), "{error}");
}
