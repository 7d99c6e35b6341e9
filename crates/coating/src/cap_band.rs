//! Values kept per surface of a tablet ([`CapBand`]: cap and band) and per
//! kind of ray of the sampler ([`PerRay`]: cylinder and cone), by name
//! instead of by place in an array.

use std::ops::{Add, Index, IndexMut, Sub};

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::spray::setup::RayKind;

/// One value for the cap and one for the band of a tablet (e.g. the m_c
/// and m_b ray hits of Eq. 6). Serialised as the array `[cap, band]`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CapBand<T> {
    /// The cap's value.
    pub cap: T,
    /// The band's value.
    pub band: T,
}

impl<T> CapBand<T> {
    /// The cap's value when `is_cap`, else the band's, to change.
    pub fn surface_mut(&mut self, is_cap: bool) -> &mut T {
        if is_cap {
            &mut self.cap
        } else {
            &mut self.band
        }
    }

    /// `f` of the cap's value and of the band's.
    pub fn map<U>(self, mut f: impl FnMut(T) -> U) -> CapBand<U> {
        CapBand {
            cap: f(self.cap),
            band: f(self.band),
        }
    }
}

impl<T: Add<Output = T>> Add for CapBand<T> {
    type Output = CapBand<T>;

    fn add(self, other: CapBand<T>) -> CapBand<T> {
        CapBand {
            cap: self.cap + other.cap,
            band: self.band + other.band,
        }
    }
}

impl<T: Sub<Output = T>> Sub for CapBand<T> {
    type Output = CapBand<T>;

    fn sub(self, other: CapBand<T>) -> CapBand<T> {
        CapBand {
            cap: self.cap - other.cap,
            band: self.band - other.band,
        }
    }
}

impl<T> From<CapBand<T>> for [T; 2] {
    fn from(value: CapBand<T>) -> [T; 2] {
        [value.cap, value.band]
    }
}

impl<T> From<[T; 2]> for CapBand<T> {
    fn from([cap, band]: [T; 2]) -> CapBand<T> {
        CapBand { cap, band }
    }
}

impl<T: Serialize> Serialize for CapBand<T> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        [&self.cap, &self.band].serialize(serializer)
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for CapBand<T> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        <[T; 2]>::deserialize(deserializer).map(CapBand::from)
    }
}

/// One value for each kind of ray of the sampler ([`RayKind`]): the
/// elliptic cylinder's and the cone's (Eqs. 5-7).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PerRay<T> {
    /// The cylinder rays' value.
    pub cylinder: T,
    /// The cone rays' value.
    pub cone: T,
}

impl<T> PerRay<T> {
    /// `f` of each kind of ray.
    pub fn from_fn(mut f: impl FnMut(RayKind) -> T) -> PerRay<T> {
        PerRay {
            cylinder: f(RayKind::Cylinder),
            cone: f(RayKind::Cone),
        }
    }

    /// `f` of the cylinder's value and of the cone's.
    pub fn map<U>(self, mut f: impl FnMut(T) -> U) -> PerRay<U> {
        PerRay {
            cylinder: f(self.cylinder),
            cone: f(self.cone),
        }
    }
}

impl<T> Index<RayKind> for PerRay<T> {
    type Output = T;

    fn index(&self, kind: RayKind) -> &T {
        match kind {
            RayKind::Cylinder => &self.cylinder,
            RayKind::Cone => &self.cone,
        }
    }
}

impl<T> IndexMut<RayKind> for PerRay<T> {
    fn index_mut(&mut self, kind: RayKind) -> &mut T {
        match kind {
            RayKind::Cylinder => &mut self.cylinder,
            RayKind::Cone => &mut self.cone,
        }
    }
}

impl<T: Add<Output = T>> Add for PerRay<T> {
    type Output = PerRay<T>;

    fn add(self, other: PerRay<T>) -> PerRay<T> {
        PerRay {
            cylinder: self.cylinder + other.cylinder,
            cone: self.cone + other.cone,
        }
    }
}

impl<T: Sub<Output = T>> Sub for PerRay<T> {
    type Output = PerRay<T>;

    fn sub(self, other: PerRay<T>) -> PerRay<T> {
        PerRay {
            cylinder: self.cylinder - other.cylinder,
            cone: self.cone - other.cone,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_surface_is_picked_by_its_tag() {
        let mut hits = CapBand::<u64>::default();
        *hits.surface_mut(true) += 3;
        *hits.surface_mut(false) += 1;
        *hits.surface_mut(true) += 1;
        assert_eq!(hits, CapBand { cap: 4, band: 1 });
    }

    #[test]
    fn per_ray_values_are_indexed_by_kind() {
        let mut hits = PerRay::from_fn(|kind| kind.name().len());
        assert_eq!((hits.cylinder, hits.cone), (8, 4));
        hits[RayKind::Cone] += 1;
        assert_eq!(hits[RayKind::Cone], 5);
        assert_eq!(
            hits.map(|n| n * 2),
            PerRay {
                cylinder: 16,
                cone: 10
            }
        );
    }

    #[test]
    fn nested_counts_add_and_subtract_field_by_field() {
        let before = PerRay {
            cylinder: CapBand { cap: 1u64, band: 2 },
            cone: CapBand { cap: 3, band: 4 },
        };
        let after = PerRay {
            cylinder: CapBand { cap: 5, band: 7 },
            cone: CapBand { cap: 3, band: 10 },
        };
        let frame = after - before;
        assert_eq!(frame.cylinder, CapBand { cap: 4, band: 5 });
        assert_eq!(frame.cone, CapBand { cap: 0, band: 6 });
        assert_eq!(before + frame, after);
    }

    #[test]
    fn cap_band_serialises_as_the_array_cap_then_band() {
        let hits = CapBand {
            cap: 12u64,
            band: 5,
        };
        assert_eq!(serde_json::to_string(&hits).expect("serialises"), "[12,5]");
        let back: CapBand<u64> = serde_json::from_str("[12,5]").expect("reads back");
        assert_eq!(back, hits);
        assert_eq!(<[u64; 2]>::from(hits), [12, 5]);
    }
}
