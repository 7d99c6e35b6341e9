//! The wide cone: the nozzle 12 mm above an arrangement of flat tablets, so
//! that the zone's ends are seen up to 60 degrees off the spray axis. The
//! perspective image and the cone rays are checked against a brute-force
//! ray cast written here: exact cylinders (two discs and a band, not the
//! mesh), rays from the nozzle through a fine grid of points on the zone's
//! ellipse, nearest hit over all tablets.

mod common;

use common::*;
use glam::{DQuat, DVec3};
use pancoat_coating::rng::SplitMix64;
use pancoat_coating::{Coater, Projection, SpraySetup};
use pancoat_geometry::Pose;

/// Nozzle to the zone's plane, m.
const BED_DISTANCE_M: f64 = 0.012;

fn cone_setup() -> SpraySetup {
    SpraySetup {
        image_projection: Projection::Perspective,
        bed_distance_mm: Some(BED_DISTANCE_M * 1e3),
        rays_per_frame: 200_000,
        seed: 3,
        ..SpraySetup::at_angle(90.0)
    }
}

/// What a ray from the nozzle hits first: a cap, a band, or nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Hit {
    Cap,
    Band,
}

/// Nearest hit of the ray `origin + t w` (t > 0) on a flat cylinder of
/// radius `r` and half-thickness `h` at `pose` (axis = local z), with its t.
fn hit_cylinder(origin: DVec3, w: DVec3, pose: &Pose, r: f64, h: f64) -> Option<(f64, Hit)> {
    let inverse = pose.orientation.inverse();
    let o = inverse * (origin - pose.position);
    let d = inverse * w;
    let mut best: Option<(f64, Hit)> = None;
    let mut keep = |t: f64, hit: Hit| {
        if t > 0.0 && best.is_none_or(|(b, _)| t < b) {
            best = Some((t, hit));
        }
    };
    for face in [h, -h] {
        if d.z != 0.0 {
            let t = (face - o.z) / d.z;
            let p = o + t * d;
            if p.x * p.x + p.y * p.y <= r * r {
                keep(t, Hit::Cap);
            }
        }
    }
    let a = d.x * d.x + d.y * d.y;
    let b = o.x * d.x + o.y * d.y;
    let c = o.x * o.x + o.y * o.y - r * r;
    let disc = b * b - a * c;
    if a > 0.0 && disc >= 0.0 {
        for t in [(-b - disc.sqrt()) / a, (-b + disc.sqrt()) / a] {
            if (o.z + t * d.z).abs() <= h {
                keep(t, Hit::Band);
            }
        }
    }
    best
}

/// Fractions of the zone (uniform on its plane) whose ray from the nozzle
/// first hits a cap and a band, from `n` x `n/2` grid points in the
/// ellipse's bounding box. The spray points down (-y), the zone's major
/// axis is the pan axis z, its minor axis `z x d` = +x.
fn brute_force_fractions(poses: &[Pose], n: usize) -> (f64, f64) {
    let (radius, half) = {
        let (d, t) = flat_dimensions();
        (d / 2.0, t / 2.0)
    };
    let (a, b) = (0.020, 0.010);
    let direction = DVec3::NEG_Y;
    let (major, minor) = (DVec3::Z, DVec3::Z.cross(direction));
    let (mut cap, mut band, mut total) = (0u64, 0u64, 0u64);
    for i in 0..n {
        for k in 0..n / 2 {
            let x = -a + (i as f64 + 0.5) * 2.0 * a / n as f64;
            let y = -b + (k as f64 + 0.5) * 2.0 * b / (n / 2) as f64;
            if (x / a).powi(2) + (y / b).powi(2) > 1.0 {
                continue;
            }
            total += 1;
            let w = (BED_DISTANCE_M * direction + x * major + y * minor).normalize();
            let nearest = poses
                .iter()
                .filter_map(|p| hit_cylinder(DVec3::ZERO, w, p, radius, half))
                .min_by(|p, q| p.0.total_cmp(&q.0));
            match nearest {
                Some((_, Hit::Cap)) => cap += 1,
                Some((_, Hit::Band)) => band += 1,
                None => {}
            }
        }
    }
    (cap as f64 / total as f64, band as f64 / total as f64)
}

/// The engine's fractions: image (cap and band pixels over the zone's
/// pixels) and cone rays (cap and band hits over the rays cast).
fn engine_fractions(poses: &[Pose]) -> ((f64, f64), (f64, f64)) {
    let mut coater: Coater = coater(model("flat"), poses.len(), vec![cone_setup()]);
    coater.add_frame(0.0, poses).expect("frame");
    let result = &coater.results().setups[0];
    let pixel_volume = result.setup.volume_rate_per_pixel_m3_s * DT;
    let zone = result.pixels_in_zone as f64 * pixel_volume;
    let (mut cap, mut band) = (0.0, 0.0);
    for tablet in 0..poses.len() {
        let (c, b) = cap_band_volumes(&coater, 0, tablet);
        cap += c;
        band += b;
    }
    let [cap_rays, band_rays] = result.main.cone_hits_cap_band;
    let rays = result.setup.rays_per_frame as f64;
    (
        (cap / zone, band / zone),
        (cap_rays as f64 / rays, band_rays as f64 / rays),
    )
}

/// Image fractions within 1 % of the brute force (relative), ray fractions
/// within 4 binomial standard errors of it.
fn assert_agree(what: &str, poses: &[Pose]) {
    let (cap, band) = brute_force_fractions(poses, 1600);
    let ((image_cap, image_band), (ray_cap, ray_band)) = engine_fractions(poses);
    assert!(
        cap > 0.05 && band > 0.02,
        "{what}: a weak case: {cap} {band}"
    );
    for (name, got, want) in [("cap", image_cap, cap), ("band", image_band, band)] {
        assert!(
            (got / want - 1.0).abs() < 0.01,
            "{what}: image {name} fraction {got:.5} vs brute force {want:.5}"
        );
    }
    for (name, got, want) in [("cap", ray_cap, cap), ("band", ray_band, band)] {
        let sigma = (want * (1.0 - want) / 200_000.0).sqrt();
        assert!(
            (got - want).abs() < 4.0 * sigma,
            "{what}: cone-ray {name} fraction {got:.5} vs brute force {want:.5} (sigma {sigma:.5})"
        );
    }
}

/// Five tablets along the zone's major axis, tilted every way, the outer
/// ones seen 55-60 degrees off the spray axis.
#[test]
fn tilted_tablets_across_the_wide_cone_match_a_brute_force_cast() {
    let mut rng = SplitMix64::new(11);
    let poses: Vec<Pose> = [-18.0, -9.0, 0.0, 9.0, 18.0]
        .iter()
        .enumerate()
        .map(|(k, &z_mm)| Pose {
            position: DVec3::new(
                [-4.0, 3.0, 0.0, -2.0, 4.0][k] * 1e-3,
                -0.0135 - 0.0005 * k as f64,
                z_mm * 1e-3,
            ),
            orientation: random_rotation(&mut rng),
        })
        .collect();
    assert_agree("tilted tablets", &poses);
}

/// A plane of 5 x 3 face-up tablets 3 mm below the zone's plane: the outer
/// ones show their bands to the nozzle, the near ones hide parts of their
/// neighbours.
#[test]
fn a_plane_of_tablets_under_the_wide_cone_matches_a_brute_force_cast() {
    let (diameter, thickness) = flat_dimensions();
    let pitch = diameter + 0.6e-3;
    let face_up = DQuat::from_rotation_x(-std::f64::consts::FRAC_PI_2);
    let mut poses = Vec::new();
    for i in -2..=2 {
        for k in -1..=1 {
            poses.push(Pose {
                position: DVec3::new(
                    k as f64 * pitch,
                    -(BED_DISTANCE_M + 0.003 + thickness / 2.0),
                    i as f64 * pitch,
                ),
                orientation: face_up,
            });
        }
    }
    assert_agree("plane of tablets", &poses);
}
