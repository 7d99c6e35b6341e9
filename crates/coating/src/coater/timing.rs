//! Where a set-up's coating time goes: [`CoatTiming`], filled stage by
//! stage by a [`StageTimer`] while a frame is sprayed. Wall-clock seconds,
//! for the progress note only: no result depends on them.

use std::time::Instant;

use crate::image::RenderTiming;

/// Seconds spent in each part of coating, summed over frames and set-ups
/// (set-ups run side by side, so the sum may exceed the wall time).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CoatTiming {
    /// The image method's rendering: culling, transform, rasterisation.
    pub render: RenderTiming,
    /// Counting the zone's pixels per triangle and depositing (Eq. 18), s.
    pub counting_s: f64,
    /// The ray sampler, s.
    pub rays_s: f64,
    /// Bed distance, nozzle clearance and the time series, s.
    pub other_s: f64,
}

impl CoatTiming {
    /// The sum of two timings.
    pub(super) fn plus(self, other: CoatTiming) -> CoatTiming {
        CoatTiming {
            render: self.render.plus(other.render),
            counting_s: self.counting_s + other.counting_s,
            rays_s: self.rays_s + other.rays_s,
            other_s: self.other_s + other.other_s,
        }
    }
}

/// A stage of spraying a frame, as [`CoatTiming`] counts it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Stage {
    /// The image method's pixels and their deposit (rendering apart).
    Counting,
    /// The ray sampler.
    Rays,
    /// Everything else: bed distance, clearance, the time series.
    Other,
}

impl Stage {
    /// The seconds of `timing` this stage adds to.
    fn seconds(self, timing: &mut CoatTiming) -> &mut f64 {
        match self {
            Stage::Counting => &mut timing.counting_s,
            Stage::Rays => &mut timing.rays_s,
            Stage::Other => &mut timing.other_s,
        }
    }
}

/// Times the stages of spraying a frame: each [`StageTimer::lap`] gives the
/// time since the previous one (or the start) to one stage, less what the
/// image method timed as rendering meanwhile ([`StageTimer::render`]).
#[derive(Debug)]
pub(super) struct StageTimer {
    timing: CoatTiming,
    last_lap: Instant,
    /// The rendering seconds of `timing` at the last lap.
    rendered_at_last_lap_s: f64,
}

impl StageTimer {
    /// A timer started now, nothing timed yet.
    pub(super) fn start() -> Self {
        StageTimer {
            timing: CoatTiming::default(),
            last_lap: Instant::now(),
            rendered_at_last_lap_s: 0.0,
        }
    }

    /// The rendering phases, for the image method to add its times to.
    pub(super) fn render(&mut self) -> &mut RenderTiming {
        &mut self.timing.render
    }

    /// Gives the time since the last lap, less the rendering timed within
    /// it, to `stage` (never less than nothing).
    pub(super) fn lap(&mut self, stage: Stage) {
        let now = Instant::now();
        let rendered_s = rendering_s(&self.timing.render);
        let elapsed_s = (now - self.last_lap).as_secs_f64();
        *stage.seconds(&mut self.timing) +=
            (elapsed_s - (rendered_s - self.rendered_at_last_lap_s)).max(0.0);
        self.last_lap = now;
        self.rendered_at_last_lap_s = rendered_s;
    }

    /// The stages' times so far.
    pub(super) fn timing(&self) -> CoatTiming {
        self.timing
    }
}

/// The seconds of all rendering phases of `render`.
fn rendering_s(render: &RenderTiming) -> f64 {
    render.culling_s + render.transform_s + render.raster_s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_lap_goes_to_its_stage_and_rendering_is_kept_apart() {
        let mut timer = StageTimer::start();
        timer.render().raster_s += 1e6;
        timer.lap(Stage::Counting);
        std::thread::sleep(std::time::Duration::from_millis(2));
        timer.lap(Stage::Rays);
        let timing = timer.timing();
        // The rendering claimed more than the lap took: counting gets none.
        assert_eq!(timing.counting_s, 0.0);
        assert_eq!(timing.render.raster_s, 1e6);
        assert!(timing.rays_s >= 2e-3, "{timing:?}");
        assert_eq!(timing.other_s, 0.0);
    }

    #[test]
    fn timings_add_field_by_field() {
        let one = CoatTiming {
            render: RenderTiming {
                culling_s: 1.0,
                transform_s: 2.0,
                raster_s: 3.0,
            },
            counting_s: 4.0,
            rays_s: 5.0,
            other_s: 6.0,
        };
        let two = one.plus(one);
        assert_eq!(two.render.raster_s, 6.0);
        assert_eq!((two.counting_s, two.rays_s, two.other_s), (8.0, 10.0, 12.0));
    }
}
