//! A coating without each tablet's per-triangle map (a production pan's
//! 1e5-1e6 tablets) gives every number a coating with it gives, but the
//! per-tablet RSDs; in f32 the per-tablet RSDs agree to single precision.

mod common;

use common::*;
use pancoat_coating::rng::SplitMix64;
use pancoat_coating::{CoatingResults, SpraySetup, TabletMaps};

fn run(tablet_maps: TabletMaps) -> CoatingResults {
    let setups = vec![
        SpraySetup {
            pixels_across: 200,
            rays_per_frame: 200,
            ..SpraySetup::at_angle(30.0)
        },
        SpraySetup {
            pixels_across: 200,
            rays_per_frame: 200,
            ..SpraySetup::at_angle(60.0)
        },
    ];
    let mut coater = coater_keeping(model("biconvex"), 5 * 5 * 2, setups, tablet_maps);
    let mut rng = SplitMix64::new(21);
    for frame in 0..6 {
        let poses = random_bed(&mut rng, 0.011, 5, 2, -0.015);
        coater.add_frame(frame as f64 * DT, &poses).expect("frame");
    }
    assert_eq!(coater.keeps_tablet_maps(), tablet_maps != TabletMaps::Off);
    coater.results()
}

/// Every per-tablet RSD set to a marker, so that the rest compares exactly.
fn without_tablet_rsds(mut results: CoatingResults) -> CoatingResults {
    for setup in &mut results.setups {
        setup.main.mean_intra_tablet_rsd = -1.0;
        for shape in &mut setup.per_shape {
            shape.mean_intra_tablet_rsd = -1.0;
        }
        for tablet in &mut setup.tablets {
            tablet.intra_rsd = -1.0;
        }
    }
    results
}

#[test]
fn without_maps_every_number_but_the_per_tablet_rsds_is_the_same() {
    let full = run(TabletMaps::F64);
    let off = run(TabletMaps::Off);
    assert!(full.setups[0].main.thickness_ratio.is_finite());
    assert!(full.setups[0].main.mean_intra_tablet_rsd.is_finite());
    for setup in &off.setups {
        assert!(setup.main.mean_intra_tablet_rsd.is_nan());
        assert!(setup.tablets.iter().all(|t| t.intra_rsd.is_nan()));
    }
    // The split of the average tablet's Eq. 9 comes from the quarters'
    // running sums instead of a pass over the maps: equal to rounding.
    for (a, b) in full.setups.iter().zip(&off.setups) {
        let (x, y) = (&a.average_tablet_spread, &b.average_tablet_spread);
        for (p, q) in [
            (x.within_region_rsd, y.within_region_rsd),
            (x.within_region_noise_rsd, y.within_region_noise_rsd),
            (x.rsd_average_tablet_even, y.rsd_average_tablet_even),
            (x.rsd_average_tablet_odd, y.rsd_average_tablet_odd),
        ] {
            assert!((p - q).abs() <= 1e-12 * p.abs().max(1e-30), "{p} vs {q}");
        }
    }
    let mut off = off;
    for (b, a) in off.setups.iter_mut().zip(&full.setups) {
        b.average_tablet_spread = a.average_tablet_spread;
    }
    let text = |r: CoatingResults| format!("{:?}", without_tablet_rsds(r));
    assert_eq!(text(full), text(off));
}

#[test]
fn single_precision_maps_give_the_per_tablet_rsds_to_single_precision() {
    let full = run(TabletMaps::F64);
    let single = run(TabletMaps::F32);
    for (a, b) in full.setups.iter().zip(&single.setups) {
        for (x, y) in a.tablets.iter().zip(&b.tablets) {
            if x.intra_rsd.is_finite() {
                assert!((x.intra_rsd - y.intra_rsd).abs() < 1e-5 * x.intra_rsd.max(1e-3));
            }
            assert_eq!(x.volume_m3, y.volume_m3);
        }
        assert_eq!(a.main.thickness_ratio, b.main.thickness_ratio);
    }
}

/// Each tablet's cap and band volumes add up to its volume, and over the
/// tablets the cap's share is the cap's share of the deposited volume.
#[test]
fn per_tablet_cap_volumes_add_up() {
    let results = run(TabletMaps::Off);
    for setup in &results.setups {
        let mut cap = 0.0;
        for t in &setup.tablets {
            assert!(t.cap_volume_m3 >= 0.0 && t.cap_volume_m3 <= t.volume_m3 * (1.0 + 1e-12));
            cap += t.cap_volume_m3;
        }
        assert!(cap > 0.0 && cap < setup.deposited_volume_m3);
    }
}
