//! The rasteriser's fill rule and the ray hierarchy against brute force.

mod common;

use common::*;
use glam::DVec3;
use pancoat_coating::image::colour::colour_to_id;
use pancoat_coating::image::id_png::{read_png_rgb, write_id_png};
use pancoat_coating::image::raster::{IdBuffer, RasterVertex, NO_ID};
use pancoat_coating::rng::SplitMix64;
use pancoat_coating::scene::bvh::{ray_triangle, Bvh};
use pancoat_coating::SpraySetup;

fn vertex(x: i64, y: i64) -> RasterVertex {
    RasterVertex {
        fixed: [x, y],
        nearness: -1.0,
    }
}

/// A jittered lattice of triangles covering more than the whole buffer,
/// with every corner on a pixel centre so that many edges and corners pass
/// exactly through pixel centres: with the top-left rule every pixel is
/// filled exactly once.
#[test]
fn shared_edges_and_vertices_are_filled_exactly_once() {
    let (width, height) = (64usize, 64usize);
    let mut rng = SplitMix64::new(4);
    let spacing = 5i64;
    let points: Vec<Vec<[i64; 2]>> = (0..20)
        .map(|i| {
            (0..20)
                .map(|k| {
                    let jitter = |rng: &mut SplitMix64| (rng.next_u64() % 3) as i64 - 1;
                    let x = (i - 2) * spacing + jitter(&mut rng);
                    let y = (k - 2) * spacing + jitter(&mut rng);
                    [x * 256 + 128, y * 256 + 128]
                })
                .collect()
        })
        .collect();
    let mut coverage = vec![0u32; width * height];
    let mut draw = |a: [i64; 2], b: [i64; 2], c: [i64; 2]| {
        let mut buffer = IdBuffer::new(width as u32, height as u32);
        buffer.fill_triangle(
            [vertex(a[0], a[1]), vertex(b[0], b[1]), vertex(c[0], c[1])],
            0,
            0.0,
        );
        for (pixel, &id) in buffer.ids.iter().enumerate() {
            coverage[pixel] += (id != NO_ID) as u32;
        }
    };
    for i in 0..19 {
        for k in 0..19 {
            let (p00, p10, p01, p11) = (
                points[i][k],
                points[i + 1][k],
                points[i][k + 1],
                points[i + 1][k + 1],
            );
            if (i + k) % 2 == 0 {
                draw(p00, p10, p11);
                draw(p00, p11, p01);
            } else {
                draw(p00, p10, p01);
                draw(p10, p11, p01);
            }
        }
    }
    let wrong: Vec<(usize, u32)> = coverage
        .iter()
        .copied()
        .enumerate()
        .filter(|&(_, c)| c != 1)
        .collect();
    assert!(
        wrong.is_empty(),
        "{} pixels not filled exactly once, e.g. {:?}",
        wrong.len(),
        &wrong[..wrong.len().min(5)]
    );
    // Back faces (clockwise) are skipped.
    let mut buffer = IdBuffer::new(width as u32, height as u32);
    buffer.fill_triangle(
        [
            vertex(128, 128),
            vertex(128, 20 * 256),
            vertex(20 * 256, 128),
        ],
        0,
        0.0,
    );
    assert!(buffer.ids.iter().all(|&id| id == NO_ID));
}

/// The depth test keeps the nearest triangle whatever the drawing order.
#[test]
fn the_nearest_triangle_wins() {
    let big = [vertex(0, 0), vertex(60 * 256, 0), vertex(0, 60 * 256)];
    let near = big.map(|v| RasterVertex {
        nearness: -0.5,
        ..v
    });
    let far = big.map(|v| RasterVertex {
        nearness: -2.0,
        ..v
    });
    for order in [[near, far], [far, near]] {
        let mut buffer = IdBuffer::new(64, 64);
        let ids = if order[0].map(|v| v.nearness) == near.map(|v| v.nearness) {
            [1, 2]
        } else {
            [2, 1]
        };
        buffer.fill_triangle(order[0], ids[0], 0.0);
        buffer.fill_triangle(order[1], ids[1], 0.0);
        assert_eq!(buffer.id_at(10, 10), 1);
    }
    // Behind the near plane (nearness above 0) nothing is drawn.
    let mut buffer = IdBuffer::new(64, 64);
    buffer.fill_triangle(big.map(|v| RasterVertex { nearness: 0.5, ..v }), 3, 0.0);
    assert_eq!(buffer.id_at(10, 10), NO_ID);
}

#[test]
fn bvh_first_hit_matches_brute_force() {
    let shape = model("star");
    let triangles: Vec<[DVec3; 3]> = (0..shape.mesh.triangle_count())
        .map(|i| shape.mesh.corners(i))
        .collect();
    let bvh = Bvh::build(triangles.clone());
    let mut rng = SplitMix64::new(1);
    let mut hits = 0;
    for _ in 0..2000 {
        let origin = DVec3::new(
            rng.next_f64() - 0.5,
            rng.next_f64() - 0.5,
            rng.next_f64() - 0.5,
        ) * 0.03;
        let target = DVec3::new(
            rng.next_f64() - 0.5,
            rng.next_f64() - 0.5,
            rng.next_f64() - 0.5,
        ) * 0.008;
        let direction = (target - origin).normalize();
        let brute = triangles
            .iter()
            .enumerate()
            .filter_map(|(j, t)| ray_triangle(origin, direction, *t, f64::INFINITY).map(|d| (d, j)))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        let fast = bvh.first_hit(origin, direction, f64::INFINITY);
        match (brute, fast) {
            (Some((d, _)), Some(hit)) => {
                hits += 1;
                assert!((d - hit.distance_m).abs() < 1e-12);
            }
            (None, None) => {}
            other => panic!("brute force and BVH disagree: {other:?}"),
        }
    }
    assert!(hits > 500, "most rays should hit ({hits})");
}

/// The PNG export uses the study's colour code: decoding every pixel
/// (Eq. 17) gives back the ID buffer.
#[test]
fn id_png_round_trips_through_the_colour_code() {
    let setup = SpraySetup {
        pixels_across: 300,
        ..SpraySetup::at_angle(60.0)
    };
    let coater = coater(model("biconvex"), 4 * 4 * 2, vec![setup]);
    let mut rng = SplitMix64::new(2);
    let poses = random_bed(&mut rng, 0.009, 4, 2, -0.015);
    let (buffer, grid) = coater.id_image(0, &poses).expect("image");
    let path = std::env::temp_dir().join(format!("pancoat-coating-id-{}.png", std::process::id()));
    write_id_png(&path, &buffer, &grid, false).expect("png");
    let (width, height, rgb) = read_png_rgb(&path).expect("read back");
    let _ = std::fs::remove_file(&path);
    assert_eq!((width, height), (buffer.width, buffer.height));
    let mut tablet_pixels = 0;
    for row in 0..height {
        for column in 0..width {
            let at = 3 * ((height - 1 - row) * width + column) as usize;
            let decoded = colour_to_id([rgb[at], rgb[at + 1], rgb[at + 2]]).unwrap_or(NO_ID);
            assert_eq!(decoded, buffer.id_at(column, row));
            tablet_pixels += (decoded != NO_ID) as usize;
        }
    }
    assert!(tablet_pixels > 1000);
}

/// Skipping tablets hidden behind nearer ones changes nothing in the image,
/// orthographic or perspective, on a deep random bed.
#[test]
fn occlusion_culling_leaves_the_image_unchanged() {
    use pancoat_coating::image::{render_frame, render_frame_without_occlusion};
    use pancoat_coating::{Projection, View};
    let scene =
        pancoat_coating::Scene::new(vec![model("biconvex")], vec![0; 6 * 6 * 5]).expect("scene");
    let mut rng = SplitMix64::new(12);
    let poses = random_bed(&mut rng, 0.0065, 6, 5, -0.012);
    for (theta, projection) in [
        (30.0, Projection::Orthographic),
        (75.0, Projection::Perspective),
    ] {
        let setup = SpraySetup {
            pixels_across: 400,
            ..SpraySetup::at_angle(theta)
        };
        let g = setup.geometry();
        let grid = setup.zone_grid();
        let view = match projection {
            Projection::Orthographic => View::Orthographic(g),
            Projection::Perspective => View::Perspective(g, 0.02),
        };
        let mut culled = IdBuffer::new(grid.width, grid.height);
        let mut reference = IdBuffer::new(grid.width, grid.height);
        render_frame(&mut culled, &grid, &view, &scene, &poses);
        render_frame_without_occlusion(&mut reference, &grid, &view, &scene, &poses);
        assert!(
            culled.ids == reference.ids,
            "theta {theta}: occlusion culling changed the image"
        );
        assert!(culled.ids.iter().filter(|&&id| id != NO_ID).count() > 10_000);
    }
}
