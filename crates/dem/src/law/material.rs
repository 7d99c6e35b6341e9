//! Materials and their mixing per contact pair (Table 2 of the study).

use serde::{Deserialize, Serialize};

use crate::law::contact::{damping_beta, PairLaw, TangentialCap};

/// An elastic material.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Young's modulus E, Pa.
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio nu.
    pub poisson_ratio: f64,
    /// Density rho, kg/m^3.
    pub density_kg_m3: f64,
}

impl Material {
    /// The study's tablet: E 5 GPa, nu 0.3, rho 1300 kg/m^3 (Table 2).
    pub fn study_tablet() -> Self {
        Material {
            youngs_modulus_pa: 5e9,
            poisson_ratio: 0.3,
            density_kg_m3: 1300.0,
        }
    }

    /// The study's pan (steel): E 210 GPa, nu 0.3, rho 7800 kg/m^3 (Table 2).
    pub fn study_pan() -> Self {
        Material {
            youngs_modulus_pa: 210e9,
            poisson_ratio: 0.3,
            density_kg_m3: 7800.0,
        }
    }

    /// Shear modulus `G = E / (2 (1 + nu))`, Pa.
    pub fn shear_modulus_pa(&self) -> f64 {
        self.youngs_modulus_pa / (2.0 * (1.0 + self.poisson_ratio))
    }
}

/// Friction and restitution of one pair of materials.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PairCoefficients {
    /// Coulomb friction coefficient mu (>= 0).
    pub friction: f64,
    /// Coefficient of restitution e in (0, 1].
    pub restitution: f64,
}

impl PairCoefficients {
    /// The study's values: mu 0.74 and e 0.74 (Table 2).
    pub fn study() -> Self {
        PairCoefficients {
            friction: 0.74,
            restitution: 0.74,
        }
    }
}

/// Mixes two materials and the pair's coefficients into the contact law's
/// parameters: `1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2`,
/// `1/G* = 2(2-nu1)(1+nu1)/E1 + 2(2-nu2)(1+nu2)/E2` (as LIGGGHTS), and
/// `beta` from `e`; the Coulomb cap is the default
/// ([`TangentialCap::Spring`], LIGGGHTS 3.x).
pub fn mix(a: &Material, b: &Material, pair: &PairCoefficients) -> PairLaw {
    let compliance = |m: &Material| (1.0 - m.poisson_ratio * m.poisson_ratio) / m.youngs_modulus_pa;
    let shear_compliance = |m: &Material| {
        2.0 * (2.0 - m.poisson_ratio) * (1.0 + m.poisson_ratio) / m.youngs_modulus_pa
    };
    PairLaw {
        youngs_eff_pa: 1.0 / (compliance(a) + compliance(b)),
        shear_eff_pa: 1.0 / (shear_compliance(a) + shear_compliance(b)),
        friction: pair.friction,
        damping_beta: damping_beta(pair.restitution),
        tangential_cap: TangentialCap::default(),
    }
}

/// The contact laws of the two kinds of pair, after mixing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactLaws {
    /// Tablet-tablet.
    pub tablet_tablet: PairLaw,
    /// Tablet-pan.
    pub tablet_pan: PairLaw,
}

impl ContactLaws {
    /// The laws of tablets of `tablet` with each other and with a pan of
    /// `pan`, each pair with its coefficients, slipping at the Coulomb cap
    /// `cap`.
    pub fn mixed(
        tablet: &Material,
        pan: &Material,
        tablet_tablet: &PairCoefficients,
        tablet_pan: &PairCoefficients,
        cap: TangentialCap,
    ) -> Self {
        ContactLaws {
            tablet_tablet: PairLaw {
                tangential_cap: cap,
                ..mix(tablet, tablet, tablet_tablet)
            },
            tablet_pan: PairLaw {
                tangential_cap: cap,
                ..mix(tablet, pan, tablet_pan)
            },
        }
    }
}
