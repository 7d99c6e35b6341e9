//! The pan's sense of rotation and its drag on the bed: the wall moves as
//! `omega z x r`, a sphere at rest on the floor is carried towards +x, and a
//! tumbling bed leans to +x (the study's pan turns so that the bed rises on
//! the +x side, `docs/dem.md`).

mod common;

use glam::DVec3;
use pancoat_dem::walls::pan::Pan;
use pancoat_dem::{
    DemConfig, MaterialsConfig, PanConfig, ShapeTemplate, Simulation, SimulationSetup,
};
use pancoat_geometry::builtin_tablet;

fn pan_at_20_rpm() -> PanConfig {
    PanConfig {
        speed_rpm: 20.0,
        ..PanConfig::default()
    }
}

/// The wall's velocity is `omega z x r` with `omega = 2 pi 20 / 60` rad/s:
/// at the bottom of the pan it moves along +x, at the +x side upwards.
#[test]
fn wall_velocity_is_omega_cross_r() {
    let mut pan = Pan::from_config(&pan_at_20_rpm());
    pan.omega_rad_s = pan.target_omega_rad_s;
    let omega = 20.0 * 2.0 * std::f64::consts::PI / 60.0;
    assert!((pan.target_omega_rad_s - omega).abs() < 1e-12);
    let radius = pan.radius_m;
    for point in [
        DVec3::new(0.0, -radius, 0.0),
        DVec3::new(radius, 0.0, 0.01),
        DVec3::new(-0.3 * radius, 0.5 * radius, -0.02),
    ] {
        let expected = (omega * DVec3::Z).cross(point);
        assert!((pan.wall_velocity(point) - expected).length() < 1e-12);
    }
    let bottom = pan.wall_velocity(DVec3::new(0.0, -radius, 0.0));
    assert!(bottom.x > 0.0 && bottom.x.abs() > 1e3 * bottom.y.abs());
}

/// A sphere at rest on the floor of the pan at 20 rpm (quick preset) is
/// dragged by the wall: the sticking contact gives its centre `2/7` of the
/// wall speed `omega R` along +x (a solid sphere set rolling by a moving
/// floor), it spins about +z and it climbs the +x side.
#[test]
fn sphere_on_the_floor_is_carried_up_on_plus_x() {
    let radius = 0.0015;
    let shape = ShapeTemplate::sphere(radius, 1300.0).expect("sphere");
    let setup = SimulationSetup::single_shape(
        shape,
        0,
        pan_at_20_rpm(),
        MaterialsConfig::default(),
        DemConfig::default(),
        1,
    );
    let mut sim = Simulation::new(&setup).expect("valid");
    let floor = -setup.pan.radius_m();
    common::add(
        &mut sim,
        DVec3::new(0.0, floor + radius - 1e-6, 0.0),
        DVec3::ZERO,
        DVec3::ZERO,
    );
    sim.refresh();
    sim.run_steps(4000);
    sim.start_rotation();
    let wall_speed = sim.bed.pan.omega_rad_s * setup.pan.radius_m();
    sim.run_steps(400);
    let velocity = sim.bed.tablets.velocity[0];
    assert!(
        (velocity.x / (2.0 / 7.0 * wall_speed) - 1.0).abs() < 0.1,
        "centre speed {} vs 2/7 omega R = {}",
        velocity.x,
        2.0 / 7.0 * wall_speed
    );
    assert!(sim.bed.tablets.angular_velocity[0].z > 0.0);
    sim.run_steps(2000);
    let position = sim.bed.tablets.position[0];
    assert!(position.x > 0.5 * radius, "carried to x = {}", position.x);
    assert!(position.y > floor + radius, "climbed: y = {}", position.y);
}

/// 200 flat tablets, filled, settled and turned for 1 s at 20 rpm: the
/// bed's centre of mass lies on the +x side, by more than 2 mm.
#[test]
fn rotating_bed_leans_to_plus_x() {
    let tablet = builtin_tablet("flat")
        .expect("flat")
        .build()
        .expect("builds");
    let shape = ShapeTemplate::from_tablet(&tablet, None, 1300.0).expect("template");
    let mut setup = SimulationSetup::single_shape(
        shape,
        200,
        pan_at_20_rpm(),
        MaterialsConfig::default(),
        DemConfig::default(),
        3,
    );
    setup.dem.settle.max_time_s = 0.3;
    let mut sim = Simulation::new(&setup).expect("valid");
    sim.fill(&mut |_| {}).expect("fills");
    sim.settle(&mut |_| {}).expect("settles");
    let centre = |s: &Simulation| {
        let mass: f64 = s.bed.tablets.mass.iter().sum();
        s.bed
            .tablets
            .position
            .iter()
            .zip(&s.bed.tablets.mass)
            .map(|(x, m)| *x * *m)
            .sum::<DVec3>()
            / mass
    };
    let at_rest = centre(&sim);
    assert!(at_rest.x.abs() < 2e-3, "bed at rest is centred: {at_rest}");
    sim.start_rotation();
    sim.run_steps((1.0 / sim.model.dt_s).round() as u64);
    let turning = centre(&sim);
    assert!(
        turning.x - at_rest.x > 2e-3,
        "centre of mass {turning} (at rest {at_rest})"
    );
}
