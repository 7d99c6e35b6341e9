//! Multi-sphere clumps fitted by algorithm to every tablet (Table 1), at
//! any count: inside the true shape, symmetric where the tablet is, closer
//! to the surface with every count, and measured by closed forms.

use glam::DVec3;
use pancoat_geometry::clump::{assess, read_template, write_template};
use pancoat_geometry::{
    builtin_tablets, fit_clump, BuiltinTablet, ClumpOptions, ShapeName, TabletMesh, TabletShape,
};

fn options(count: usize) -> ClumpOptions {
    ClumpOptions {
        sphere_count: count,
        ..ClumpOptions::default()
    }
}

fn mesh_of(name: ShapeName) -> TabletMesh {
    name.builtin().build().expect("built-in tablet builds").mesh
}

#[test]
fn default_clumps_lie_inside_and_follow_the_surface() {
    for builtin in builtin_tablets() {
        let tablet = builtin.build().expect("built-in tablet builds");
        let clump = &tablet.clump;
        println!(
            "{:9} {} spheres: volume error {:+.1} %, coverage {:.1} %, max gap {:.3} mm, rms {:.3} mm, rim {:.3} mm",
            builtin.name,
            clump.spheres.len(),
            clump.volume_error * 100.0,
            clump.coverage * 100.0,
            clump.max_surface_deviation_m * 1e3,
            clump.rms_surface_deviation_m * 1e3,
            clump.rim_recess_m * 1e3,
        );
        assert_eq!(clump.spheres.len(), builtin.spheres);
        assert!(
            clump.coverage > 0.5 && clump.coverage <= 1.0,
            "{}",
            clump.coverage
        );
        assert!(clump.volume_error < 0.0, "{}", clump.volume_error);
        assert_eq!(clump.max_protrusion_m, 0.0);
        // The converged defaults (13-19 spheres) follow the surface within
        // 0.4 mm RMS and the rim within 0.45 mm (7 spheres: 0.44-0.46 mm and
        // 0.54-0.69 mm, docs/tablets.md).
        assert!(
            clump.rms_surface_deviation_m < 0.4e-3,
            "{}",
            clump.rms_surface_deviation_m
        );
        assert!(clump.rim_recess_m < 0.45e-3, "{}", clump.rim_recess_m);
    }
}

/// A sphere inside the true flat cylinder (radius R, half-height H) has
/// |z| + r <= H and rho + r <= R: checked against the closed form, not the
/// mesh the fit used.
#[test]
fn flat_clumps_stay_inside_the_true_cylinder_at_every_count() {
    let TabletShape::FlatFaced {
        diameter_mm,
        thickness_mm,
    } = ShapeName::Flat.builtin().shape
    else {
        panic!("the flat tablet is a cylinder");
    };
    let (radius, half_height) = (diameter_mm * 0.5e-3, thickness_mm * 0.5e-3);
    let mesh = mesh_of(ShapeName::Flat);
    for count in [1, 6, 7, 13, 30] {
        let clump = fit_clump(&mesh, options(count)).expect("fits");
        assert_eq!(clump.spheres.len(), count);
        for s in &clump.spheres {
            let rho = s.centre.truncate().length();
            assert!(
                s.centre.z.abs() + s.radius <= half_height + 1e-9,
                "{count}: {s:?}"
            );
            assert!(rho + s.radius <= radius + 1e-9, "{count}: {s:?}");
            // Every sphere is inscribed: it touches a face or the band.
            let slack = (half_height - s.centre.z.abs()).min(radius - rho) - s.radius;
            assert!(
                slack < 0.02e-3,
                "{count}: sphere {s:?} is {slack:e} m clear of the surface"
            );
        }
    }
}

#[test]
fn more_spheres_follow_the_surface_more_closely() {
    for name in ShapeName::ALL {
        let mesh = mesh_of(name);
        let fits: Vec<_> = [6, 10, 19, 30]
            .map(|n| fit_clump(&mesh, options(n)).expect("fits"))
            .into();
        for pair in fits.windows(2) {
            assert!(
                pair[1].rms_surface_deviation_m < pair[0].rms_surface_deviation_m,
                "{name}: {} spheres rms {} >= {} spheres rms {}",
                pair[1].spheres.len(),
                pair[1].rms_surface_deviation_m,
                pair[0].spheres.len(),
                pair[0].rms_surface_deviation_m
            );
            assert!(pair[1].coverage > pair[0].coverage, "{name}");
        }
        if matches!(name, ShapeName::Flat | ShapeName::Biconvex) {
            // Round tablets: a ring fine enough to close the rim.
            assert!(
                fits[3].rim_recess_m < 0.15e-3,
                "{name}: {}",
                fits[3].rim_recess_m
            );
        }
    }
}

#[test]
fn symmetric_tablets_get_symmetric_clumps() {
    for name in ShapeName::ALL {
        let mesh = mesh_of(name);
        for count in [7, 12, 19] {
            let clump = fit_clump(&mesh, options(count)).expect("fits");
            for s in &clump.spheres {
                let mirror = DVec3::new(s.centre.x, s.centre.y, -s.centre.z);
                assert!(
                    clump
                        .spheres
                        .iter()
                        .any(|t| t.centre.distance(mirror) < 1e-12
                            && (t.radius - s.radius).abs() < 1e-12),
                    "{name} {count}: no mirror image of {s:?}"
                );
            }
            let again = fit_clump(&mesh, options(count)).expect("fits");
            assert_eq!(clump, again, "{name} {count}: the fit is deterministic");
        }
    }
}

#[test]
fn the_smallest_sphere_is_respected_and_bad_options_refused() {
    let mesh = mesh_of(ShapeName::Star);
    let largest = fit_clump(&mesh, options(1)).expect("one sphere").spheres[0].radius;
    for fraction in [0.5, 0.8, 0.95] {
        let clump = fit_clump(
            &mesh,
            ClumpOptions {
                min_radius_fraction: fraction,
                ..options(19)
            },
        )
        .expect("fits");
        let smallest = clump.spheres.iter().map(|s| s.radius).fold(1.0, f64::min);
        assert!(
            smallest >= fraction * largest * (1.0 - 1e-6),
            "{fraction}: {smallest} vs {largest}"
        );
    }
    for bad in [
        options(0),
        options(65),
        ClumpOptions {
            min_radius_fraction: 0.0,
            ..options(7)
        },
        ClumpOptions {
            min_radius_fraction: 1.5,
            ..options(7)
        },
    ] {
        assert!(fit_clump(&mesh, bad).is_err(), "{bad:?}");
    }
}

/// A tablet that is not its own mirror image (one face cupped, one flat)
/// is fitted without the mirror rule, still inside and close.
#[test]
fn an_asymmetric_tablet_is_fitted_too() {
    let mut mesh = mesh_of(ShapeName::Biconvex);
    for v in &mut mesh.vertices {
        if v.z < 0.0 {
            v.z = v.z.max(-1.09e-3);
        }
    }
    let tablet = pancoat_geometry::Tablet::from_mesh("half-cupped", mesh, 1300.0, options(13))
        .expect("builds");
    let clump = &tablet.clump;
    assert_eq!(clump.spheres.len(), 13);
    assert_eq!(clump.max_protrusion_m, 0.0);
    assert!(
        clump.rms_surface_deviation_m < 0.35e-3,
        "{}",
        clump.rms_surface_deviation_m
    );
    assert!(clump.coverage > 0.6, "{}", clump.coverage);
}

/// The anchors' 7-sphere clump of the flat tablet (ring of six at a = 2.495
/// mm, r = 1.52 mm, and a centre sphere) against closed forms: the rim
/// point half-way between two ring spheres is sqrt(R^2 + a^2 - 2 R a
/// cos 30) - r from the clump, and the largest gap is at the rim's corner
/// there, sqrt(R^2 + a^2 - 2 R a cos 30 + H^2) - r.
#[test]
fn the_liggghts_template_round_trips_and_is_assessed() {
    let flat: BuiltinTablet = ShapeName::Flat.builtin();
    let tablet = flat.build().expect("flat");
    let text = write_template(&tablet.clump.spheres, "flat tablet");
    let back = read_template(&text, "test").expect("parses");
    assert_eq!(back.len(), tablet.clump.spheres.len());
    for (a, b) in back.iter().zip(&tablet.clump.spheres) {
        assert!((a.centre - b.centre).length() < 1e-12 && (a.radius - b.radius).abs() < 1e-12);
    }
    let anchor = "0 0 0 1.52e-3\n2.495e-3 0 0 1.52e-3\n1.2475e-3 2.160733e-3 0 1.52e-3\n\
                  -1.2475e-3 2.160733e-3 0 1.52e-3\n-2.495e-3 0 0 1.52e-3\n\
                  -1.2475e-3 -2.160733e-3 0 1.52e-3\n1.2475e-3 -2.160733e-3 0 1.52e-3\n";
    let spheres = read_template(anchor, "anchor").expect("parses");
    let assessed = assess(&tablet.mesh, spheres, 40);
    let TabletShape::FlatFaced {
        diameter_mm,
        thickness_mm,
    } = flat.shape
    else {
        panic!("cylinder");
    };
    let (big_r, a, r, h) = (diameter_mm / 2.0, 2.495, 1.52, thickness_mm / 2.0);
    let mid = big_r * big_r + a * a - 2.0 * big_r * a * 30f64.to_radians().cos();
    let rim = mid.sqrt() - r;
    let corner = (mid + h * h).sqrt() - r;
    println!(
        "anchor clump: volume error {:+.1} %, coverage {:.1} %, rim {:.3} mm (closed form {rim:.3}), max gap {:.3} mm (corner {corner:.3})",
        assessed.volume_error * 100.0,
        assessed.coverage * 100.0,
        assessed.rim_recess_m * 1e3,
        assessed.max_surface_deviation_m * 1e3
    );
    assert!((assessed.rim_recess_m * 1e3 - rim).abs() < 0.01);
    let largest = assessed.max_surface_deviation_m * 1e3;
    assert!(
        largest <= corner + 1e-3 && largest > corner - 0.15,
        "{largest} vs {corner}"
    );
    // The spheres stick out by 1.52 - H at the faces (H = 1.518 mm), and by
    // up to the chord error of the 64-gon (R (1 - cos(pi / 64)), 5 um)
    // where a ring sphere faces the middle of a mesh facet.
    let chord = big_r * (1.0 - (std::f64::consts::PI / 64.0).cos());
    let protrusion = assessed.max_protrusion_m * 1e3;
    assert!(
        protrusion >= r - h - 1e-6 && protrusion <= r - h + chord,
        "{protrusion}"
    );
    let error = read_template("1 2 3\n", "bad.txt")
        .expect_err("three numbers")
        .to_string();
    assert!(error.contains("bad.txt, line 1"), "{error}");
}
