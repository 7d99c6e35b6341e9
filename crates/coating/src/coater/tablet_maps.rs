//! Each tablet's thickness per triangle (h_ij of Eq. 13, summed over frames
//! by Eq. 18), kept as the run needs it: in f64, in f32, or not at all.
//!
//! The map takes tablets x triangles values: 17 MB for the study's 1000
//! biconvex tablets (2176 triangles) in f64, 17 GB at a production pan's
//! 1e6. What needs it: each tablet's intra-tablet RSD (Eq. 9 per tablet),
//! their mean, and the report's pictures of the coated bed. What does not:
//! the average tablet (Eq. 19, summed per shape), the cap and band means,
//! every ratio, the inter-tablet CoV (per-tablet volumes), the split of the
//! average tablet's Eq. 9 (summed per quarter of each shape's tablets), the
//! visits. So a run without maps gives every number but the per-tablet RSDs.

use std::borrow::Cow;

use serde::{Deserialize, Serialize};

/// How the coater keeps each tablet's per-triangle thickness.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TabletMaps {
    /// `f64` while the map takes at most [`AUTO_MAP_BYTES`], else `off`.
    #[default]
    Auto,
    /// In f64 whatever its size.
    F64,
    /// In f32: half the memory; a tablet's RSD to about 1e-6 relative.
    F32,
    /// None: per-tablet RSDs are not computed (`NaN`), the bed pictures
    /// are not drawn.
    Off,
}

/// The largest map `auto` keeps (1 GiB: 61,000 biconvex tablets in f64).
pub const AUTO_MAP_BYTES: usize = 1 << 30;

impl TabletMaps {
    /// Its name in configs and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            TabletMaps::Auto => "auto",
            TabletMaps::F64 => "f64",
            TabletMaps::F32 => "f32",
            TabletMaps::Off => "off",
        }
    }

    /// The choice of a name (see [`TabletMaps::name`]).
    pub fn from_name(name: &str) -> Option<TabletMaps> {
        [
            TabletMaps::Auto,
            TabletMaps::F64,
            TabletMaps::F32,
            TabletMaps::Off,
        ]
        .into_iter()
        .find(|m| m.name() == name)
    }

    /// What `auto` becomes for `values` map entries (`f64` or `off`); the
    /// others stay.
    pub fn resolved(self, values: usize) -> TabletMaps {
        match self {
            TabletMaps::Auto if values.saturating_mul(8) <= AUTO_MAP_BYTES => TabletMaps::F64,
            TabletMaps::Auto => TabletMaps::Off,
            other => other,
        }
    }
}

/// The map itself, per global triangle ID.
#[derive(Debug, Clone)]
pub(crate) enum TabletThickness {
    Double(Vec<f64>),
    Single(Vec<f32>),
    Off,
}

impl TabletThickness {
    /// An empty map of `values` entries as `maps` (already resolved) asks.
    pub(crate) fn new(maps: TabletMaps, values: usize) -> Self {
        match maps.resolved(values) {
            TabletMaps::F32 => TabletThickness::Single(vec![0.0; values]),
            TabletMaps::Off => TabletThickness::Off,
            TabletMaps::Auto | TabletMaps::F64 => TabletThickness::Double(vec![0.0; values]),
        }
    }

    /// Adds `increment` (m) to entry `id`.
    pub(crate) fn add(&mut self, id: usize, increment: f64) {
        match self {
            TabletThickness::Double(h) => h[id] += increment,
            TabletThickness::Single(h) => h[id] += increment as f32,
            TabletThickness::Off => {}
        }
    }

    /// Whether the map is kept.
    pub(crate) fn is_kept(&self) -> bool {
        !matches!(self, TabletThickness::Off)
    }

    /// Entries `first..first + count` in f64, borrowed from an f64 map
    /// (`None` without a map).
    pub(crate) fn range(&self, first: usize, count: usize) -> Option<Cow<'_, [f64]>> {
        match self {
            TabletThickness::Double(h) => Some(Cow::Borrowed(&h[first..first + count])),
            TabletThickness::Single(h) => Some(Cow::Owned(
                h[first..first + count]
                    .iter()
                    .map(|&v| f64::from(v))
                    .collect(),
            )),
            TabletThickness::Off => None,
        }
    }

    /// The whole map in f64 (`None` without a map).
    pub(crate) fn all(&self) -> Option<Vec<f64>> {
        match self {
            TabletThickness::Double(h) => Some(h.clone()),
            TabletThickness::Single(h) => Some(h.iter().map(|&v| f64::from(v)).collect()),
            TabletThickness::Off => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn auto_keeps_small_maps_and_drops_large_ones() {
        assert_eq!(TabletMaps::Auto.resolved(2176 * 1000), TabletMaps::F64);
        assert_eq!(TabletMaps::Auto.resolved(2176 * 1_000_000), TabletMaps::Off);
        assert_eq!(TabletMaps::F32.resolved(usize::MAX), TabletMaps::F32);
        for m in [
            TabletMaps::Auto,
            TabletMaps::F64,
            TabletMaps::F32,
            TabletMaps::Off,
        ] {
            assert_eq!(TabletMaps::from_name(m.name()), Some(m));
        }
    }

    #[test]
    fn single_precision_map_adds_as_f32() {
        let mut map = TabletThickness::new(TabletMaps::F32, 3);
        map.add(1, 0.25);
        map.add(1, 0.5);
        assert_eq!(map.range(0, 3).as_deref(), Some(&[0.0, 0.75, 0.0][..]));
        let mut off = TabletThickness::new(TabletMaps::Off, 3);
        off.add(1, 1.0);
        assert!(off.range(0, 3).is_none());
    }
}
