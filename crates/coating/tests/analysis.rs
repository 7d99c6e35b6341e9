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
    let tablets = [vec![1.0, 2.0, 4.0], vec![3.0, 2.0, 0.0]];
    let average = average_tablet(tablets.iter().map(|t| t.as_slice()));
    assert_eq!(average, vec![2.0, 2.0, 2.0]);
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
    assert_eq!(
        visits(&[false, true, true, false, true]),
        vec![(1, 2), (4, 1)]
    );
    assert_eq!(visits(&[true, true, true]), vec![(0, 3)]);
    assert!(visits(&[false, false]).is_empty());
}

#[test]
fn eq18_increment() {
    // 400 pixels at 1e-13 m^3/s for 0.05 s on 1 mm^2: 2e-12 m^3 over 1e-6 m^2.
    assert!((thickness_increment(400, 1e-13, 0.05, 1e-6) - 2e-6).abs() < 1e-18);
}
