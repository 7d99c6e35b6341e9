//! The same input and seed give the same numbers whatever the thread count.

mod common;

use common::*;
use pancoat_coating::rng::SplitMix64;
use pancoat_coating::{CoatingResults, Projection, SpraySetup};

fn run() -> CoatingResults {
    let setups = vec![
        SpraySetup {
            pixels_across: 300,
            rays_per_frame: 5000,
            seed: 3,
            ..SpraySetup::at_angle(30.0)
        },
        SpraySetup {
            pixels_across: 300,
            rays_per_frame: 5000,
            image_projection: Projection::Perspective,
            ..SpraySetup::at_angle(60.0)
        },
    ];
    let mut coater = coater(model("ellipse"), 4 * 4 * 2, setups);
    let mut rng = SplitMix64::new(8);
    for frame in 0..3 {
        let poses = random_bed(&mut rng, 0.009, 4, 2, -0.015);
        coater.add_frame(frame as f64 * DT, &poses).expect("frame");
    }
    coater.results()
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let pool = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool")
    };
    let one = pool(1).install(run);
    let four = pool(4).install(run);
    let text = |r: &CoatingResults| format!("{r:?}");
    assert_eq!(text(&one), text(&four));
    assert!(
        one.setups[0]
            .main
            .cylinder_hits_cap_band
            .iter()
            .sum::<u64>()
            > 0
    );
}
