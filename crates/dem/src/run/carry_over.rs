//! A settled bed carried over to another set-up: the same tablets, in the
//! same places, run at another stiffness, time step, speed, friction or
//! tangential law. This is how runs that differ in one parameter start from
//! the same bed (e.g. the quick preset against the study's stiffness).
//!
//! A bed settled at a low stiffness holds overlaps that are far too deep for
//! a stiffer contact (the static Hertz overlap scales as `E^(-2/3)`), so the
//! stiffness is raised in steps of at most [`STIFFNESS_STEP`], the time step
//! shrinking as `E^(-1/2)` to keep the same share of the Rayleigh time, with
//! the pan at rest and the bed allowed to settle after each step (the
//! settling criterion of `dem.settle`, at least [`RELAX_TIME_S`] and at most
//! `dem.settle.max_time_s` per step).

use crate::error::DemError;
use crate::run::simulation::{skin_m, Simulation, SimulationSetup, Stage};

/// The largest factor on the moduli in one step of the stiffness ramp.
pub const STIFFNESS_STEP: f64 = 10.0;

/// The shortest relaxation after each step of the ramp, s.
pub const RELAX_TIME_S: f64 = 0.02;

/// How often the settling criterion is checked while relaxing, s.
const RELAX_CHECK_INTERVAL_S: f64 = 0.01;

impl Simulation {
    /// Takes this settled bed over to `setup`: checks that the tablets and the
    /// pan are the same, ramps the stiffness to `setup`'s (see the module
    /// doc), then adopts `setup`'s laws, time step, DEM settings and pan
    /// speed. The pan is left at rest; call [`Simulation::start_rotation`].
    /// `on_interval` is called every output interval of the ramp.
    pub fn carry_over(
        &mut self,
        setup: &SimulationSetup,
        on_interval: &mut dyn FnMut(&Simulation),
    ) -> Result<(), DemError> {
        let time_scales = setup.validate()?;
        self.check_same_bed(setup)?;
        let (from, to) = (self.model.dem.stiffness(), setup.dem.stiffness());
        let mut stiffness = from;
        self.bed.pan.omega_rad_s = 0.0;
        self.model.dem.settle = setup.dem.settle;
        while stiffness < to {
            stiffness = (stiffness * STIFFNESS_STEP).min(to);
            self.model.laws = setup.contact_laws(stiffness);
            self.model.dt_s = setup.dem.time_step() * (to / stiffness).sqrt();
            self.relax(on_interval)?;
        }
        self.model.laws = setup.contact_laws(to);
        self.model.dt_s = setup.dem.time_step();
        self.model.dem = setup.dem;
        self.adopt_skin();
        self.model.time_scales = time_scales;
        self.bed.pan.target_omega_rad_s = setup.pan.omega_rad_s();
        if to < from {
            self.relax(on_interval)?;
        }
        self.refresh();
        Ok(())
    }

    /// Takes the skin of the current DEM settings (it may depend on the
    /// time step); the next step rebuilds the lists with it.
    fn adopt_skin(&mut self) {
        let skin_m = skin_m(&self.model.dem, &self.model.shapes);
        if skin_m != self.bed.neighbours.skin_m {
            self.bed.neighbours.skin_m = skin_m;
            self.bed.neighbours.reference.clear();
        }
    }

    /// Settles at the current laws and time step: at least
    /// [`RELAX_TIME_S`], then until the settling criterion holds or
    /// `dem.settle.max_time_s` has passed; the guards are checked after
    /// every check interval ([`crate::run::guard`]).
    fn relax(&mut self, on_interval: &mut dyn FnMut(&Simulation)) -> Result<(), DemError> {
        self.drivers.stage = Stage::Settle;
        self.refresh();
        let interval_steps = (RELAX_CHECK_INTERVAL_S / self.model.dt_s).ceil().max(1.0) as u64;
        let min_steps = (RELAX_TIME_S / self.model.dt_s).ceil() as u64;
        let max_steps =
            ((self.model.dem.settle.max_time_s / self.model.dt_s).ceil() as u64).max(min_steps);
        let mut steps = 0;
        while steps < max_steps {
            self.run_observed(interval_steps, on_interval);
            steps += interval_steps;
            self.check_guards(None).map_err(|v| self.blowup(v))?;
            if steps >= min_steps && self.is_settled() {
                break;
            }
        }
        Ok(())
    }

    /// Refuses a set-up whose tablets or pan differ from this bed's.
    fn check_same_bed(&self, setup: &SimulationSetup) -> Result<(), DemError> {
        if !self.drivers.pending.is_empty() {
            return Err(DemError::BedNotFilled {
                pending: self.drivers.pending.len(),
            });
        }
        if setup.tablet_shapes.len() != self.bed.tablets.len() {
            return Err(DemError::BedCountDiffers {
                bed: self.bed.tablets.len(),
                config: setup.tablet_shapes.len(),
            });
        }
        let same_shapes = setup.shapes.len() == self.model.shapes.len()
            && setup.shapes.iter().zip(&self.model.shapes).all(|(a, b)| {
                a.sphere_radii == b.sphere_radii
                    && a.sphere_offsets == b.sphere_offsets
                    && a.mass_kg == b.mass_kg
                    && a.principal_moments == b.principal_moments
            });
        if !same_shapes {
            return Err(DemError::BedTabletsDiffer);
        }
        let pan = setup.pan_at_rest()?;
        if pan.radius_m != self.bed.pan.radius_m
            || pan.length_m != self.bed.pan.length_m
            || pan.mesh != self.bed.pan.mesh
        {
            return Err(DemError::BedPanDiffers {
                bed_radius_mm: self.bed.pan.radius_m * 1e3,
                bed_length_mm: self.bed.pan.length_m * 1e3,
                radius_mm: setup.pan.radius_mm,
                length_mm: setup.pan.length_mm,
            });
        }
        Ok(())
    }
}
