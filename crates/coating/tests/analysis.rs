//! The analysis formulas on cases worked by hand.

use pancoat_coating::analysis::*;

#[test]
fn eq8_and_eq9_on_two_regions() {
    // Equal areas at thickness 1 and 3: mean 2, deviation 1, RSD 1/2.
    assert!((mean_thickness(&[1.0, 3.0], &[2.0, 2.0]) - 2.0).abs() < 1e-15);
    assert!((relative_standard_deviation(&[1.0, 3.0], &[2.0, 2.0]) - 0.5).abs() < 1e-15);
    // Areas 3 and 1 at thickness 0 and 4: mean 1, variance (3*1 + 1*9)/4 = 3.
    assert!((relative_standard_deviation(&[0.0, 4.0], &[3.0, 1.0]) - 3f64.sqrt()).abs() < 1e-15);
    // A uniform coat has no spread.
    assert_eq!(
        relative_standard_deviation(&[2.0; 5], &[1.0, 2.0, 3.0, 4.0, 5.0]),
        0.0
    );
}

#[test]
fn eq19_to_eq21_average_tablet_and_cap_band_means() {
    // Two tablets, [1, 2, 4] and [3, 2, 0]: summed per triangle [4, 4, 4].
    assert_eq!(average_tablet(&[4.0, 4.0, 4.0], 2), vec![2.0, 2.0, 2.0]);
    let (cap, band) = cap_band_means(&[1.0, 3.0, 5.0], &[1.0, 3.0, 2.0], &[true, true, false]);
    assert!((cap - 2.5).abs() < 1e-15 && (band - 5.0).abs() < 1e-15);
    assert!((thickness_ratio(cap, band) - 0.5).abs() < 1e-15);
    assert!((projected_area_ratio(0.5, 1.94) - 0.97).abs() < 1e-15);
}

#[test]
fn eq6_and_eq7_sample_ratios() {
    assert!((sample_ratio(194, 100) - 1.94).abs() < 1e-15);
    assert!((normalised_sample_ratio(1.94, 1.94) - 1.0).abs() < 1e-15);
}

#[test]
fn inter_tablet_cov_and_visits() {
    assert!((coefficient_of_variation(&[1.0, 3.0]) - 0.5).abs() < 1e-15);
    // Tablet 0 in the zone in frames 1, 2 and 4: two visits, three frames;
    // tablet 1 in every frame: one visit; tablet 2 never.
    let mut tally = VisitTally::new(3);
    for coated in [&[1][..], &[0, 1], &[1, 0], &[1], &[0, 1]] {
        tally.record_frame(coated);
    }
    assert_eq!((tally.visits(0), tally.frames_in_zone(0)), (2, 3));
    assert_eq!((tally.visits(1), tally.frames_in_zone(1)), (1, 5));
    assert_eq!((tally.visits(2), tally.frames_in_zone(2)), (0, 0));
}

#[test]
fn eq18_increment() {
    // 400 pixels at 1e-13 m^3/s for 0.05 s on 1 mm^2: 2e-12 m^3 over 1e-6 m^2.
    assert!((thickness_increment(400.0, 1e-13, 0.05, 1e-6) - 2e-6).abs() < 1e-18);
}

/// Two regions worked by hand: cap (area 2) at thickness 1 and 3, band
/// (area 2) at 2 and 2. Overall mean 2; Eq. 12's part is zero (both region
/// means are 2); the within-region spread is sqrt((1 + 1 + 0 + 0) / 4) / 2.
#[test]
fn within_region_spread_worked_by_hand() {
    let thickness = [1.0, 3.0, 2.0, 2.0];
    let areas = [1.0; 4];
    let is_cap = [true, true, false, false];
    let w = within_region_rsd(&thickness, &areas, &is_cap);
    assert!((w - (2.0f64 / 4.0).sqrt() / 2.0).abs() < 1e-15, "{w}");
}

/// Eq. 9^2 = Eq. 12^2 + w^2 exactly, on random coats of random regions.
#[test]
fn eq9_splits_into_eq12_and_the_within_region_spread() {
    let mut rng = pancoat_coating::rng::SplitMix64::new(5);
    for _ in 0..50 {
        let n = 40;
        let thickness: Vec<f64> = (0..n).map(|_| 0.1 + rng.next_f64()).collect();
        let areas: Vec<f64> = (0..n).map(|_| 0.5 + rng.next_f64()).collect();
        let is_cap: Vec<bool> = (0..n).map(|j| j % 3 != 0).collect();
        let (cap, band) = cap_band_means(&thickness, &areas, &is_cap);
        let cap_area: f64 = areas
            .iter()
            .zip(&is_cap)
            .filter(|(_, c)| **c)
            .map(|(a, _)| a)
            .sum();
        let band_area: f64 = areas.iter().sum::<f64>() - cap_area;
        let beta = cap_area / band_area;
        let alpha = projected_area_ratio(thickness_ratio(cap, band), beta);
        let eq9 = relative_standard_deviation(&thickness, &areas);
        let eq12 = rsd_cap_band(alpha, beta);
        let w = within_region_rsd(&thickness, &areas, &is_cap);
        assert!(
            (eq9 * eq9 - eq12 * eq12 - w * w).abs() < 1e-12,
            "{eq9} {eq12} {w}"
        );
    }
}

fn gaussian(rng: &mut pancoat_coating::rng::SplitMix64) -> f64 {
    let (u, v) = (rng.next_f64().max(1e-300), rng.next_f64());
    (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
}

/// Two half averages of a known pattern (a rim-to-centre ramp on the cap,
/// uniform band) plus independent noise of standard deviation s in each
/// half: the split recovers the pattern's within-region variance and the
/// noise of the whole average, s^2 / 2, within 5 %.
#[test]
fn half_split_separates_pattern_from_noise() {
    let n = 20_000;
    let areas = vec![1.0; n];
    let is_cap: Vec<bool> = (0..n).map(|j| j < n / 2).collect();
    let pattern: Vec<f64> = (0..n)
        .map(|j| {
            if is_cap[j] {
                0.8 + 0.4 * j as f64 / (n / 2) as f64
            } else {
                1.0
            }
        })
        .collect();
    // Within-region variance of the pattern: the cap's ramp (0.4 wide,
    // variance 0.4^2 / 12) on half the area, mean thickness 1.
    let pattern_variance = 0.5 * 0.4f64.powi(2) / 12.0;
    let s = 0.05;
    let mut rng = pancoat_coating::rng::SplitMix64::new(8);
    let even: Vec<f64> = pattern.iter().map(|p| p + s * gaussian(&mut rng)).collect();
    let odd: Vec<f64> = pattern.iter().map(|p| p + s * gaussian(&mut rng)).collect();
    let split = WithinRegionSplit::of_halves(&even, &odd, &areas, &is_cap);
    assert!(
        (split.pattern_variance / pattern_variance - 1.0).abs() < 0.05,
        "pattern {} vs {pattern_variance}",
        split.pattern_variance
    );
    assert!(
        (split.noise.powi(2) / (s * s / 2.0) - 1.0).abs() < 0.05,
        "noise {} vs {}",
        split.noise.powi(2),
        s * s / 2.0
    );
    let total = split.within.powi(2);
    assert!((total - split.pattern_variance - split.noise.powi(2)).abs() < 1e-15);
    // With the noise taken out, Eq. 9 is Eq. 12 (zero here: both region
    // means are 1) and the pattern.
    assert!((split.noise_free_rsd(0.0) - split.pattern_variance.sqrt()).abs() < 1e-15);
}

/// Batch means: a steady ratio has no error, alternating blocks give the
/// textbook value, too few frames give NaN.
#[test]
fn batch_means_standard_errors() {
    assert!(batch_means_stderr(&[2.0, 2.0, 2.0]).abs() < 1e-15);
    // Estimates 1 and 3, four of each: sample variance 8/7, over 8 blocks.
    let estimates = [1.0, 3.0, 1.0, 3.0, 1.0, 3.0, 1.0, 3.0];
    assert!((batch_means_stderr(&estimates) - (8.0f64 / 7.0 / 8.0).sqrt()).abs() < 1e-15);
    assert!(batch_means_stderr(&[1.0]).is_nan());
    let cap = vec![200u64; 80];
    let band = vec![100u64; 80];
    assert!(block_ratio_stderr(&cap, &band, 2.0, 8).abs() < 1e-12);
    // Blocks of 10 frames alternate between ratios 0.9 and 1.1 (over beta 2).
    let noisy: Vec<u64> = (0..80)
        .map(|k| if k % 20 < 10 { 180 } else { 220 })
        .collect();
    let expected = (4.0 * 2.0 * 0.1f64.powi(2) / 7.0 / 8.0).sqrt();
    assert!((block_ratio_stderr(&noisy, &band, 2.0, 8) - expected).abs() < 1e-12);
    assert!(block_ratio_stderr(&cap[..4], &band[..4], 2.0, 8).is_nan());
}

#[test]
fn power_law_fit_recovers_exponent_and_prefactor() {
    let points: Vec<(f64, f64)> = (1..50)
        .map(|i| (i as f64, 0.7 * (i as f64).powf(-0.5)))
        .collect();
    let fit = fit_power_law(&points).expect("fits");
    assert!((fit.exponent + 0.5).abs() < 1e-12 && (fit.prefactor - 0.7).abs() < 1e-12);
    assert!(fit_power_law(&points[..2]).is_none());
    // Points at t <= 0 or y <= 0 are left out, not fitted.
    let mut with_zeros = points.clone();
    with_zeros.push((0.0, 1.0));
    with_zeros.push((3.0, 0.0));
    assert_eq!(fit_power_law(&with_zeros), Some(fit));
}

#[test]
fn crossing_of_a_linear_ratio_is_found_with_propagated_uncertainty() {
    // ratio = 0.8 + 0.005 (theta - 20): crosses 1 at 60 degrees.
    let points: Vec<RatioPoint> = (0..11)
        .map(|k| 20.0 + 5.0 * k as f64)
        .map(|x| RatioPoint {
            x,
            ratio: 0.8 + 0.005 * (x - 20.0),
            stderr: 0.01,
        })
        .collect();
    let found = unit_crossings(&points);
    assert_eq!(found.len(), 1);
    assert!((found[0].x - 60.0).abs() < 1e-9);
    // At a grid point the uncertainty is one standard error over the slope.
    assert!((found[0].x_stderr - 0.01 / 0.005).abs() < 1e-9);
    assert!(unit_crossings(&points[..3]).is_empty());
    // Half-way between two points, the interpolated ratio's standard error
    // is sqrt(0.25 + 0.25) of theirs.
    let two = [
        RatioPoint {
            x: 0.0,
            ratio: 0.9,
            stderr: 0.02,
        },
        RatioPoint {
            x: 10.0,
            ratio: 1.1,
            stderr: 0.02,
        },
    ];
    let found = unit_crossings(&two);
    assert!((found[0].x - 5.0).abs() < 1e-12);
    assert!((found[0].x_stderr - 0.5f64.sqrt() * 0.02 / 0.02).abs() < 1e-12);
}

#[test]
fn iso_rsd_alphas_of_eq12_at_beta_one() {
    // At beta = 1, Eq. 12 reduces to |alpha - 1| / (alpha + 1): the level L
    // is reached at alpha = (1 + L) / (1 - L) above and (1 - L) / (1 + L) below.
    let level = 0.1;
    let above = alpha_at_rsd(1.0, level, true).expect("reached above");
    let below = alpha_at_rsd(1.0, level, false).expect("reached below");
    assert!((above - 1.1 / 0.9).abs() < 1e-12, "{above}");
    assert!((below - 0.9 / 1.1).abs() < 1e-12, "{below}");
    // RSD 0.9 would need alpha = 19: outside the plotted range.
    assert_eq!(alpha_at_rsd(1.0, 0.9, true), None);
}
