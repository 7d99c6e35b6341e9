//! Replicas taken together: the combined standard error against closed
//! forms and against synthetic replicas of a known spread.

use glam::{DQuat, DVec3};
use pancoat_coating::analysis::replicas::{combine, combine_results};
use pancoat_coating::rng::SplitMix64;
use pancoat_coating::{Coater, CoatingOptions, CoatingResults, Scene, ShapeModel, SpraySetup};
use pancoat_geometry::{builtin_tablet, Pose};

#[test]
fn equal_errors_give_the_larger_of_scatter_and_batch_means() {
    // Scatter above the runs' own errors: sample variance 0.01, s = 0.01,
    // so tau^2 = 0.01 - 0.0001 and the error is sd / sqrt(3).
    let stat = combine(&[1.0, 1.1, 0.9], &[0.01; 3]);
    assert!((stat.mean - 1.0).abs() < 1e-12);
    assert!((stat.between_replica_variance - 0.0099).abs() < 1e-12);
    assert!((stat.stderr - (0.01f64 / 3.0).sqrt()).abs() < 1e-12);
    assert!((stat.between_replica_stderr - (0.01f64 / 3.0).sqrt()).abs() < 1e-12);
    assert!((stat.within_replica_stderr - 0.01 / 3f64.sqrt()).abs() < 1e-12);
    assert_eq!(stat.replicas, vec![1.0, 1.1, 0.9]);
    // Replicas closer than their errors: no between-replica variance, the
    // batch means' error of the mean.
    let close = combine(&[1.0, 1.001, 0.999], &[0.05; 3]);
    assert_eq!(close.between_replica_variance, 0.0);
    assert!((close.stderr - 0.05 / 3f64.sqrt()).abs() < 1e-12);
    assert!(close.between_replica_stderr < close.stderr);
}

#[test]
fn one_replica_keeps_its_own_error_and_gaps_are_left_out() {
    let one = combine(&[0.9], &[0.02]);
    assert_eq!(one.mean, 0.9);
    assert_eq!(one.stderr, 0.02);
    assert!(one.between_replica_stderr.is_nan());
    let gap = combine(&[1.0, f64::NAN, 1.2], &[0.01, 0.01, f64::NAN]);
    assert!((gap.mean - 1.1).abs() < 1e-12);
    assert_eq!(gap.replicas.len(), 3);
    // A replica without an error of its own: the sample variance is tau^2.
    assert!((gap.between_replica_variance - 0.02).abs() < 1e-12);
}

fn normal(rng: &mut SplitMix64) -> f64 {
    let (u, v) = (rng.next_f64().max(1e-300), rng.next_f64());
    (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
}

/// Replicas y_i = mu + b_i + e_i with a bed-to-bed spread tau = 0.04 and
/// runs' own errors s_i of 0.01-0.025, drawn 20,000 times: the combined
/// error squared averages the true variance of the mean, tau^2 is found,
/// and mu +- 2 SE covers mu about as often as a t-interval of 3 degrees of
/// freedom does (86 %), where the runs' batch-means errors alone cover it
/// far less often.
#[test]
fn synthetic_replicas_of_a_known_spread() {
    let (mu, tau) = (1.0, 0.04);
    let errors = [0.01, 0.015, 0.02, 0.025];
    let n = errors.len() as f64;
    let true_variance = (errors.iter().map(|s| s * s).sum::<f64>() + n * tau * tau) / (n * n);
    let mut rng = SplitMix64::new(7);
    let trials = 20_000;
    let (mut variance_sum, mut tau2_sum, mut covered, mut covered_within) = (0.0, 0.0, 0, 0);
    for _ in 0..trials {
        let values: Vec<f64> = errors
            .iter()
            .map(|s| mu + tau * normal(&mut rng) + s * normal(&mut rng))
            .collect();
        let stat = combine(&values, &errors);
        variance_sum += stat.stderr * stat.stderr;
        tau2_sum += stat.between_replica_variance;
        covered += usize::from((stat.mean - mu).abs() <= 2.0 * stat.stderr);
        covered_within += usize::from((stat.mean - mu).abs() <= 2.0 * stat.within_replica_stderr);
    }
    let mean_variance = variance_sum / trials as f64;
    let mean_tau2 = tau2_sum / trials as f64;
    let coverage = covered as f64 / trials as f64;
    let coverage_within = covered_within as f64 / trials as f64;
    println!(
        "variance {mean_variance:.3e} (true {true_variance:.3e}), tau^2 {mean_tau2:.3e} (true {:.3e}), coverage {coverage:.3} (batch means alone {coverage_within:.3})",
        tau * tau
    );
    assert!(
        (mean_variance / true_variance - 1.0).abs() < 0.08,
        "{mean_variance} vs {true_variance}"
    );
    assert!((mean_tau2 / (tau * tau) - 1.0).abs() < 0.1, "{mean_tau2}");
    assert!(coverage > 0.82 && coverage < 0.95, "{coverage}");
    assert!(coverage_within < 0.65, "{coverage_within}");
}

fn coat(positions: &[DVec3], tilt_rad: f64) -> CoatingResults {
    let tablet = builtin_tablet("flat")
        .expect("flat")
        .build()
        .expect("builds");
    let shape = ShapeModel::new("flat", tablet.mesh).expect("model");
    let scene = Scene::new(vec![shape], vec![0; positions.len()]).expect("scene");
    let setup = SpraySetup {
        pixels_across: 200,
        rays_per_frame: 20,
        ..SpraySetup::at_angle(60.0)
    };
    let options = CoatingOptions {
        frame_interval_s: 0.05,
        pan: None,
        tablet_maps: Default::default(),
    };
    let mut coater = Coater::new(scene, vec![setup], options).expect("coater");
    for frame in 0..6 {
        let turn = DQuat::from_rotation_x(tilt_rad * (1.0 + frame as f64));
        let poses: Vec<Pose> = positions
            .iter()
            .map(|p| Pose {
                position: *p,
                orientation: turn,
            })
            .collect();
        coater
            .add_frame(0.05 * frame as f64, &poses)
            .expect("frame");
    }
    coater.results()
}

#[test]
fn coatings_of_replicas_combine_into_their_mean() {
    let positions = [
        DVec3::new(0.018, -0.012, 0.0),
        DVec3::new(0.012, -0.02, 0.004),
    ];
    let runs = [
        coat(&positions, 0.3),
        coat(&positions, 0.9),
        coat(&positions, 1.4),
    ];
    let combined = combine_results(&runs, &[1, 2, 3]).expect("combines");
    let setup = &combined.setups[0];
    let stats = setup.replicas.as_ref().expect("replica statistics");
    let ratios: Vec<f64> = runs
        .iter()
        .map(|r| r.setups[0].main.thickness_ratio)
        .collect();
    assert!(ratios.iter().all(|r| r.is_finite()));
    let mean = ratios.iter().sum::<f64>() / 3.0;
    assert!((setup.main.thickness_ratio - mean).abs() < 1e-12);
    assert_eq!(stats.thickness_ratio.replicas, ratios);
    assert_eq!(stats.seeds, vec![1, 2, 3]);
    assert_eq!(
        setup.uncertainty.thickness_ratio_stderr,
        stats.thickness_ratio.stderr
    );
    assert_eq!(setup.tablets.len(), 6);
    // The average tablet over all replicas' tablets (Eq. 19), per triangle.
    for j in [0, 100, 500] {
        let expected = runs
            .iter()
            .map(|r| r.setups[0].average_tablet.thickness_m[j])
            .sum::<f64>()
            / 3.0;
        assert!(
            (setup.average_tablet.thickness_m[j] - expected).abs()
                <= 1e-12 * expected.abs().max(1e-30)
        );
    }
    // Ray hits pooled.
    let hits: u64 = runs
        .iter()
        .map(|r| r.setups[0].main.cylinder_hits_cap_band[0])
        .sum();
    assert_eq!(setup.main.cylinder_hits_cap_band[0], hits);
    assert_eq!(setup.series.time_s.len(), 6);
    assert!(combine_results(&[], &[]).is_err());
}

/// The average tablet's pattern variance over replicas: the mean of theirs,
/// and the error of that mean, which falls as 1 / sqrt(n) (not the mean of
/// the replicas' own errors, which would not shrink with more replicas).
#[test]
fn the_pattern_variance_of_replicas_is_known_to_their_combined_error() {
    let positions = [DVec3::new(0.018, -0.012, 0.0)];
    let run = coat(&positions, 0.5);
    let with_pattern = |patterns: &[f64], stderr: f64| -> Vec<CoatingResults> {
        patterns
            .iter()
            .map(|&p| {
                let mut r = run.clone();
                r.setups[0]
                    .average_tablet_spread
                    .within_region_pattern_variance = p;
                r.setups[0]
                    .average_tablet_spread
                    .within_region_pattern_variance_stderr = stderr;
                r
            })
            .collect()
    };
    let spread_of = |runs: &[CoatingResults]| {
        combine_results(runs, &[1, 2, 3, 4])
            .expect("combines")
            .setups[0]
            .average_tablet_spread
    };
    // Four replicas that agree within their own errors (1e-4 each): the
    // error of the mean is 1e-4 / sqrt(4).
    let close = spread_of(&with_pattern(&[1.0e-3, 1.01e-3, 0.99e-3, 1.0e-3], 1e-4));
    assert!((close.within_region_pattern_variance - 1.0e-3).abs() < 1e-15);
    assert!((close.within_region_pattern_variance_stderr - 5e-5).abs() < 1e-12);
    // Four that scatter more (sample variance 0.08e-6 / 3): sd / sqrt(4).
    let apart = spread_of(&with_pattern(&[1.0e-3, 1.2e-3, 0.8e-3, 1.0e-3], 1e-4));
    let expected = (0.08e-6f64 / 3.0).sqrt() / 2.0;
    assert!(
        (apart.within_region_pattern_variance_stderr - expected).abs() < 1e-12,
        "{} vs {expected}",
        apart.within_region_pattern_variance_stderr
    );
}
