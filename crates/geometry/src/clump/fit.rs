//! Choosing and placing the spheres of a clump: the envelope of the spheres
//! is made to follow the tablet's surface as closely as the count allows.
//!
//! Every sphere is inscribed: its radius is its centre's distance to the
//! surface, so it touches the surface and never sticks out. What is chosen
//! is the set of centres that minimises the mean square gap between the
//! surface and the clump (the area-weighted mean of the squared distance
//! from each surface point to the nearest sphere), over candidates on a grid
//! inside the solid:
//! 1. greedy: add the unit that removes the most squared gap per sphere;
//! 2. swaps: replace each unit in turn by the one that does best given the
//!    others, until no swap helps;
//! 3. pattern search: move each centre off the grid by halving steps while
//!    the gap shrinks.
//!
//! A tablet that is its own mirror image in its mid-plane gets a clump that
//! is too: a unit is then a sphere on the mid-plane or a mirrored pair.
//! Everything is deterministic (fixed order, ties to the lowest index).

use glam::DVec3;

use super::solid::{distance_to_triangles, is_inside};
use super::surface::SurfaceSamples;
use super::ClumpSphere;

/// One choosable unit: a sphere, or a sphere and its mirror image.
#[derive(Debug, Clone, Copy)]
pub(super) struct Unit {
    /// The centre (for a pair, the one above the mid-plane), m.
    pub centre: DVec3,
    /// The radius, m.
    pub radius: f64,
    /// Whether the unit is the sphere and its mirror image in z = 0.
    pub mirrored: bool,
}

impl Unit {
    fn size(&self) -> usize {
        1 + usize::from(self.mirrored)
    }

    fn spheres(&self) -> impl Iterator<Item = ClumpSphere> + '_ {
        let first = ClumpSphere {
            centre: self.centre,
            radius: self.radius,
        };
        let mirror = self.mirrored.then(|| ClumpSphere {
            centre: DVec3::new(self.centre.x, self.centre.y, -self.centre.z),
            radius: self.radius,
        });
        std::iter::once(first).chain(mirror)
    }

    /// The gap from `p` to this unit's nearest sphere surface (negative
    /// inside).
    fn gap(&self, p: DVec3) -> f64 {
        let direct = p.distance(self.centre);
        let gap = if self.mirrored {
            direct.min(p.distance(DVec3::new(self.centre.x, self.centre.y, -self.centre.z)))
        } else {
            direct
        };
        gap - self.radius
    }
}

/// The solid the spheres must stay in.
pub(super) struct Solid<'a> {
    /// The mesh's triangles, m.
    pub triangles: &'a [[DVec3; 3]],
    /// The smallest radius a sphere may have, m.
    pub min_radius_m: f64,
    /// Whether units are mirrored pairs (and mid-plane singles).
    pub mirror: bool,
}

impl Solid<'_> {
    /// The inscribed unit about `centre`, if it is inside the solid and its
    /// sphere is not below the smallest radius.
    pub fn unit_at(&self, centre: DVec3, mirrored: bool) -> Option<Unit> {
        if !is_inside(centre, self.triangles) {
            return None;
        }
        let radius = distance_to_triangles(centre, self.triangles);
        // A pair's spheres must not be one sphere twice.
        let apart = !mirrored || centre.z > 0.0;
        (radius >= self.min_radius_m && apart).then_some(Unit {
            centre,
            radius,
            mirrored,
        })
    }
}

/// The surface the envelope should follow, with each point's current gap.
struct Fit<'a> {
    samples: &'a SurfaceSamples,
    /// Per candidate unit, the gap from every sample point (row-major).
    gaps: Vec<f32>,
    candidates: Vec<Unit>,
}

impl<'a> Fit<'a> {
    fn new(samples: &'a SurfaceSamples, candidates: Vec<Unit>) -> Self {
        let mut gaps = Vec::with_capacity(candidates.len() * samples.points.len());
        for unit in &candidates {
            gaps.extend(samples.points.iter().map(|p| unit.gap(*p) as f32));
        }
        Fit {
            samples,
            gaps,
            candidates,
        }
    }

    fn row(&self, candidate: usize) -> &[f32] {
        let n = self.samples.points.len();
        &self.gaps[candidate * n..(candidate + 1) * n]
    }

    /// The squared gap a candidate removes from `current` (weighted).
    fn gain(&self, candidate: usize, current: &[f32]) -> f64 {
        self.row(candidate)
            .iter()
            .zip(current)
            .zip(&self.samples.weights)
            .map(|((g, c), w)| {
                let (g, c) = (g.max(0.0), *c);
                if g < c {
                    w * f64::from(c * c - g * g)
                } else {
                    0.0
                }
            })
            .sum()
    }

    /// The gaps left by the candidates `chosen` (`baseline` where none is
    /// nearer).
    fn gaps_of(&self, chosen: &[usize], baseline: &[f32]) -> Vec<f32> {
        let mut current = baseline.to_vec();
        for &c in chosen {
            for (k, g) in current.iter_mut().zip(self.row(c)) {
                *k = k.min(g.max(0.0));
            }
        }
        current
    }

    /// The best candidate of `size` spheres not in `chosen`, by gain per
    /// sphere (lowest index on ties); none when no candidate has that size.
    fn best(&self, current: &[f32], size: Option<usize>, chosen: &[usize]) -> Option<(usize, f64)> {
        let mut best: Option<(usize, f64)> = None;
        for (c, unit) in self.candidates.iter().enumerate() {
            if size.is_some_and(|s| s != unit.size()) || chosen.contains(&c) {
                continue;
            }
            let gain = self.gain(c, current) / unit.size() as f64;
            if best.is_none_or(|(_, g)| gain > g) {
                best = Some((c, gain));
            }
        }
        best
    }
}

/// Picks units of `sphere_count` spheres in all from `candidates` (greedy,
/// then swaps) and returns them.
pub(super) fn choose(
    samples: &SurfaceSamples,
    candidates: Vec<Unit>,
    sphere_count: usize,
    baseline: &[f32],
) -> Vec<Unit> {
    let fit = Fit::new(samples, candidates);
    let mut chosen: Vec<usize> = Vec::new();
    let mut spheres = 0;
    while spheres < sphere_count {
        let current = fit.gaps_of(&chosen, baseline);
        let size = (sphere_count - spheres == 1).then_some(1);
        let Some((c, _)) = fit.best(&current, size, &chosen) else {
            break;
        };
        chosen.push(c);
        spheres += fit.candidates[c].size();
    }
    for _pass in 0..20 {
        let mut improved = false;
        for slot in 0..chosen.len() {
            let others: Vec<usize> = chosen
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != slot)
                .map(|(_, c)| *c)
                .collect();
            let base = fit.gaps_of(&others, baseline);
            let own = fit.gain(chosen[slot], &base);
            let size = fit.candidates[chosen[slot]].size();
            if let Some((best, gain)) = fit.best(&base, Some(size), &chosen) {
                if gain * size as f64 > own * (1.0 + 1e-9) {
                    chosen[slot] = best;
                    improved = true;
                }
            }
        }
        if !improved {
            break;
        }
    }
    chosen.iter().map(|&c| fit.candidates[c]).collect()
}

/// Moves each unit off the grid by halving steps (from half the grid
/// spacing down to a sixteenth) along the axes whenever the weighted square
/// gap shrinks. Monotone and deterministic.
pub(super) fn refine(
    units: &mut [Unit],
    samples: &SurfaceSamples,
    solid: &Solid<'_>,
    spacing: f64,
    baseline: &[f32],
) {
    let directions = [
        DVec3::X,
        DVec3::NEG_X,
        DVec3::Y,
        DVec3::NEG_Y,
        DVec3::Z,
        DVec3::NEG_Z,
    ];
    let mut step = 0.5 * spacing;
    while step > spacing / 16.0 {
        for _sweep in 0..8 {
            let mut moved = false;
            for i in 0..units.len() {
                let others = gaps_without(units, i, samples, baseline);
                let cost = |unit: &Unit| square_gap(unit, &others, samples);
                let mut best = (units[i], cost(&units[i]));
                for d in directions {
                    // A mid-plane single stays on the mid-plane.
                    if solid.mirror && !units[i].mirrored && d.z != 0.0 {
                        continue;
                    }
                    let trial = units[i].centre + d * step;
                    if let Some(unit) = solid.unit_at(trial, units[i].mirrored) {
                        let trial_cost = cost(&unit);
                        if trial_cost < best.1 * (1.0 - 1e-12) {
                            best = (unit, trial_cost);
                        }
                    }
                }
                if best.0.centre != units[i].centre {
                    units[i] = best.0;
                    moved = true;
                }
            }
            if !moved {
                break;
            }
        }
        step *= 0.5;
    }
}

/// Per sample point, the gap to the nearest unit other than `skip`.
fn gaps_without(
    units: &[Unit],
    skip: usize,
    samples: &SurfaceSamples,
    baseline: &[f32],
) -> Vec<f64> {
    samples
        .points
        .iter()
        .zip(baseline)
        .map(|(p, b)| {
            units
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != skip)
                .map(|(_, u)| u.gap(*p).max(0.0))
                .fold(f64::from(*b), f64::min)
        })
        .collect()
}

/// The weighted sum of squared gaps with `unit` added to gaps `others`.
fn square_gap(unit: &Unit, others: &[f64], samples: &SurfaceSamples) -> f64 {
    samples
        .points
        .iter()
        .zip(others)
        .zip(&samples.weights)
        .map(|((p, o), w)| {
            let g = unit.gap(*p).max(0.0).min(*o);
            w * g * g
        })
        .sum()
}

/// The spheres of the units, in their order.
pub(super) fn spheres_of(units: &[Unit]) -> Vec<ClumpSphere> {
    units.iter().flat_map(Unit::spheres).collect()
}
