//! The LAMMPS deck (29 Sep 2021, Debian's `lammps`): `fix rigid/small` with
//! the bodies' true mass, centre and inertia from an infile, spheres of
//! `atom_style sphere` with molecule ids (`fix property/atom mol`), `pair
//! granular hertz/material` with `tangential mindlin` and `damping tsuji`,
//! and the exact drum as a rotating `region cylinder` (straight baffles as
//! rotating `region block`s) under `fix wall/gran/region`. Tablets start on a lattice, turned at random (see
//! [`super::lattice_start`]), and fall.
//!
//! LIGGGHTS' law in LAMMPS terms (docs/dem.md): LIGGGHTS damps the normal
//! contact with `2 sqrt(5/6) |beta| sqrt(S_n m*)`, `S_n = 2 E* a`;
//! LAMMPS' `tsuji` with `alpha(e) sqrt(m* k_n)`, `k_n = 4/3 E* a` (the
//! `pair granular` page; `alpha(e)` is Tsuji's polynomial). They agree when
//! `alpha = sqrt(5) |beta(e)|`, so the deck gives LAMMPS the restitution
//! `e'` whose `alpha(e')` is that ([`tsuji_restitution`]). LAMMPS damps the
//! tangential contact with `x_gamma,t` times the normal damping; LIGGGHTS
//! with the same law on `S_t = 8 G* a`, so `x_gamma,t = sqrt(4 G*/E*)`
//! ([`tangential_damping_ratio`]). What stays different: LAMMPS'
//! `mindlin` caps the total tangential force (pancoat's `tangential_cap =
//! "total"`), LIGGGHTS the spring alone (`"spring"`).

use std::fmt::Write as _;
use std::path::Path;

use anyhow::bail;
use pancoat_dem::Material;

use super::{lattice_start, world_inertia, write_text, DeckCase, StartOrder, INPUT_FILE};

/// The atoms and molecules of the lattice start.
pub const DATA_FILE: &str = "tablets.data";
/// The bodies' mass, centre and inertia (`fix rigid/small ... infile`).
pub const RIGID_FILE: &str = "tablets.rigid";
/// The README's lines on the engine's own files.
pub const FILES_NOTE: &str = "- `tablets.data`: the lattice start (spheres, molecule ids), `read_data`.\n- `tablets.rigid`: each body's true mass, centre and inertia tensor (`fix rigid/small ... infile`).\n";

/// Tsuji's polynomial `alpha(e)` of LAMMPS' `damping tsuji` (the
/// `pair granular` page, LAMMPS 29 Sep 2021).
pub fn tsuji_alpha(e: f64) -> f64 {
    let c = [1.2728, -4.2783, 11.087, -22.348, 27.467, -18.022, 4.8218];
    c.iter().rev().fold(0.0, |acc, k| acc * e + k)
}

/// LIGGGHTS' (and pancoat's) damping factor `|beta| = -ln e / sqrt(ln^2 e
/// + pi^2)`.
pub fn liggghts_beta(e: f64) -> f64 {
    let ln = e.ln();
    -ln / (ln * ln + std::f64::consts::PI.powi(2)).sqrt()
}

/// The restitution to give LAMMPS' `damping tsuji` so that its normal
/// damping equals LIGGGHTS' for restitution `e`: `alpha(e') = sqrt(5)
/// |beta(e)|`, by bisection on `(0, 1]` (alpha falls monotonically there).
pub fn tsuji_restitution(e: f64) -> f64 {
    let target = 5f64.sqrt() * liggghts_beta(e);
    let (mut low, mut high) = (1e-6, 1.0);
    for _ in 0..80 {
        let mid = 0.5 * (low + high);
        if tsuji_alpha(mid) > target {
            low = mid;
        } else {
            high = mid;
        }
    }
    0.5 * (low + high)
}

/// LAMMPS' `x_gamma,t` that makes its tangential damping LIGGGHTS':
/// `sqrt(S_t / S_n) = sqrt(4 G* / E*)` for the pair of materials.
pub fn tangential_damping_ratio(a: &Material, b: &Material) -> f64 {
    let e_star = 1.0
        / ((1.0 - a.poisson_ratio.powi(2)) / a.youngs_modulus_pa
            + (1.0 - b.poisson_ratio.powi(2)) / b.youngs_modulus_pa);
    let shear = |m: &Material| m.youngs_modulus_pa / (2.0 * (1.0 + m.poisson_ratio));
    let g_star = 1.0 / ((2.0 - a.poisson_ratio) / shear(a) + (2.0 - b.poisson_ratio) / shear(b));
    (4.0 * g_star / e_star).sqrt()
}

/// The Young's modulus to give `fix wall/gran/region` so that the tablet-
/// pan contact has the effective modulus `E*` of the two materials. LAMMPS
/// 29 Sep 2021 takes a wall's `hertz/material E_w nu` as `E* = E_w / (2 (1
/// - nu))` (not `(1 - nu^2)`: measured by the contact time of an undamped
/// impact, `validation/engines/lammps_moduli.py`), so `E_w = 2 (1 - nu) E*`.
pub fn wall_modulus(tablet: &Material, pan: &Material) -> f64 {
    let e_star = 1.0
        / ((1.0 - tablet.poisson_ratio.powi(2)) / tablet.youngs_modulus_pa
            + (1.0 - pan.poisson_ratio.powi(2)) / pan.youngs_modulus_pa);
    2.0 * (1.0 - tablet.poisson_ratio) * e_star
}

/// Writes the LAMMPS files of `case` into `out`; refuses pans LAMMPS'
/// region walls cannot express. Returns what the user should know.
pub fn write(case: &DeckCase, out: &Path) -> anyhow::Result<Vec<String>> {
    check_expressible(case)?;
    let (poses, order) = lattice_start(case)?;
    write_text(out, DATA_FILE, &data_file(case, &poses))?;
    write_text(out, RIGID_FILE, &rigid_file(case, &poses))?;
    write_text(out, INPUT_FILE, &input_script(case, order))?;
    Ok(match order {
        StartOrder::Random => Vec::new(),
        StartOrder::Stacked => vec![format!(
            "the pan holds {} tablets turned at random only as a loose lattice of bounding spheres, which does not fit: they start stacked (thinnest axis vertical) and the bed is ordered, caps up, until the pan has mixed it; coat from a later time, or export a longer pan",
            case.tablet_count
        )],
    })
}

/// Refuses, by key, the pans LAMMPS' region walls cannot express: it takes
/// the exact drum and straight baffles (rotating `region block`s), not mesh
/// files, shaped ends or leaning baffles (LAMMPS 29 Sep 2021 has no mesh
/// walls).
fn check_expressible(case: &DeckCase) -> anyhow::Result<()> {
    let key = if case.pan_from_file {
        Some("pan.mesh_file")
    } else if case.shaped_ends {
        Some("pan.end")
    } else if case.baffles.is_some_and(|b| b.angle_deg != 0.0) {
        Some("pan.baffle_angle_deg")
    } else {
        None
    };
    match key {
        Some(key) => bail!(
            "`{key}`: LAMMPS' deck takes the exact drum with straight baffles only (a rotating `region cylinder` and `region block`s); LAMMPS 29 Sep 2021 has no mesh walls. Use `pancoat export liggghts` (mesh walls), or flat ends and baffles parallel to the axis"
        ),
        None => Ok(()),
    }
}

/// The baffles as `region block`s, one per baffle: the box of pancoat's
/// built pan (from the wall `height` towards the axis, `thickness` wide,
/// the length less the end gaps), defined at angle 0 and turned about the
/// axis by `v_NAME_k` (its place plus the pan's turn), `side out`, each
/// with its own `fix wall/gran/region`.
fn baffle_walls(case: &DeckCase, wall: &str, name: &str, turn: &str) -> String {
    let Some(baffles) = case.baffles else {
        return String::new();
    };
    let r = case.pan_radius_m;
    let half_t = 0.5 * baffles.thickness_m;
    let half_l = 0.5 * case.pan_length_m - baffles.end_gap_m;
    let mut s = String::new();
    for k in 0..baffles.count {
        let place = std::f64::consts::TAU * k as f64 / baffles.count as f64;
        let _ = write!(
            s,
            "variable {name}_{k} equal {place:.12e}{turn}\n\
             region {name}_{k} block {x0:.9e} {x1:.9e} {y0:.9e} {y1:.9e} {z0:.9e} {z1:.9e} side out units box rotate v_{name}_{k} 0 0 0 0 0 1\n\
             fix {name}_{k} all wall/gran/region {wall} region {name}_{k}\n",
            x0 = r - baffles.height_m,
            x1 = r + half_t,
            y0 = -half_t,
            y1 = half_t,
            z0 = -half_l,
            z1 = half_l,
        );
    }
    s
}

fn unfix_baffles(case: &DeckCase, name: &str) -> String {
    let count = case.baffles.map_or(0, |b| b.count);
    (0..count).map(|k| format!("unfix {name}_{k}\n")).collect()
}

fn data_file(case: &DeckCase, poses: &[super::StartPose]) -> String {
    let (low, high) = case.box_corners();
    let spheres = case.principal_spheres();
    let per_sphere_mass = case.shape.mass_kg / spheres.len() as f64;
    let mut s = format!(
        "pancoat lattice start: {} {} tablets of {} spheres (atom_style sphere, Molecules for fix property/atom mol)\n\n{} atoms\n1 atom types\n\n{:.6e} {:.6e} xlo xhi\n{:.6e} {:.6e} ylo yhi\n{:.6e} {:.6e} zlo zhi\n\nAtoms # sphere\n\n",
        case.tablet_count,
        case.shape.name,
        spheres.len(),
        poses.len() * spheres.len(),
        low.x,
        high.x,
        low.y,
        high.y,
        low.z,
        high.z
    );
    let mut id = 0;
    for pose in poses {
        for sphere in &spheres {
            id += 1;
            let x = pose.centre + pose.orientation * sphere.centre;
            let density =
                per_sphere_mass / (4.0 / 3.0 * std::f64::consts::PI * sphere.radius.powi(3));
            let _ = writeln!(
                s,
                "{id} 1 {:.9e} {:.9e} {:.12e} {:.12e} {:.12e}",
                2.0 * sphere.radius,
                density,
                x.x,
                x.y,
                x.z
            );
        }
    }
    s.push_str("\nMolecules\n\n");
    let mut id = 0;
    for body in 1..=poses.len() {
        for _ in &spheres {
            id += 1;
            let _ = writeln!(s, "{id} {body}");
        }
    }
    s
}

fn rigid_file(case: &DeckCase, poses: &[super::StartPose]) -> String {
    let mut s = format!(
        "# pancoat bodies: ID mass xcm ycm zcm ixx iyy izz ixy ixz iyz vxcm vycm vzcm lx ly lz ixcm iycm izcm (SI, true shape of the {} tablet)\n{}\n",
        case.shape.name,
        poses.len()
    );
    for (index, pose) in poses.iter().enumerate() {
        let inertia = world_inertia(case.shape.principal_moments, pose.orientation);
        let c = pose.centre;
        let _ = writeln!(
            s,
            "{} {:.12e} {:.12e} {:.12e} {:.12e} {:.12e} {:.12e} {:.12e} {:.12e} {:.12e} {:.12e} 0 0 0 0 0 0 0 0 0",
            index + 1,
            case.shape.mass_kg,
            c.x,
            c.y,
            c.z,
            inertia.x_axis.x,
            inertia.y_axis.y,
            inertia.z_axis.z,
            inertia.y_axis.x,
            inertia.z_axis.x,
            inertia.z_axis.y
        );
    }
    s
}

/// The input script (`order`: how the lattice start's tablets are turned).
pub fn input_script(case: &DeckCase, order: StartOrder) -> String {
    let tablet = &case.tablet_material;
    let pan = &case.pan_material;
    let (tt, tp) = (&case.tablet_tablet, &case.tablet_pan);
    let largest = case.shape.sphere_radii.iter().copied().fold(0.0, f64::max);
    let ghost_cutoff = 2.0 * case.shape.bounding_radius_m + 2.0 * largest + case.skin_m;
    let (radius, half) = (case.pan_radius_m, 0.5 * case.pan_length_m);
    // The pan's turn since the start of rotation, rad, without its sign;
    // the drum and every baffle turn by it.
    let turn = format!("2.0*PI*step*dt/{:.9e}", case.period_s().abs());
    let backwards = case.speed_rpm < 0.0;
    let wall_law = |e_wall: f64| {
        format!(
            "granular hertz/material {e_wall:.6e} {e:.9} {nu} tangential mindlin NULL {xt:.9} {mu} damping tsuji",
            e = tsuji_restitution(tp.restitution),
            nu = tablet.poisson_ratio,
            xt = tangential_damping_ratio(tablet, pan),
            mu = tp.friction,
        )
    };
    let wall = wall_law(wall_modulus(tablet, pan));
    let mut s = String::new();
    let _ = write!(
        s,
        "# pancoat study as a LAMMPS deck (29 Sep 2021; config hash {hash}); run with ./run.sh [RANKS]\n\
         # frame: metres, pan axis +z through the origin, gravity -y, rotation about +z\n\
         # LIGGGHTS' damping in LAMMPS terms: restitution {ett} -> tsuji e' {ett_l:.9}, {etp} -> {etp_l:.9} (alpha(e') = sqrt(5) |beta(e)|)\n\
         variable ranks index 1\n\
         units si\n\
         atom_style sphere\n\
         atom_modify map array\n\
         boundary f f f\n\
         newton off\n\
         comm_modify vel yes cutoff {ghost:.6e}\n\
         fix prop all property/atom mol ghost yes\n\
         read_data {DATA_FILE} fix prop NULL Molecules\n\
         pair_style granular\n\
         pair_coeff * * hertz/material {et:.6e} {ett_l:.9} {nt} tangential mindlin NULL {xtt:.9} {mtt} damping tsuji\n\
         neighbor {skin:.6e} bin\n\
         neigh_modify delay 0 every 1 check yes exclude molecule/intra all\n\
         timestep {dt:e}\n\
         # gravity on each body's centre of mass (on the spheres it would also turn\n\
         # bodies whose spheres' centroid is off the centre of mass)\n\
         group no_atoms empty\n\
         fix gravity no_atoms gravity 9.81 vector 0 -1 0\n\
         fix bodies all rigid/small molecule infile {RIGID_FILE} gravity gravity\n\
         # the exact drum, at rest while the lattice start ({start}) falls and settles\n\
         region drum cylinder z 0.0 0.0 {radius:.9e} {lo:.9e} {hi:.9e} side in units box\n\
         fix walls all wall/gran/region {wall} region drum\n\
         {baffles_at_rest}\
         compute nc all contact/atom\n\
         compute ncs all reduce sum c_nc\n\
         variable contacts equal c_ncs/2\n\
         compute kinetic all ke/atom\n\
         compute bed_kinetic all reduce sum c_kinetic\n\
         thermo_style custom step time atoms c_bed_kinetic v_contacts cpu\n\
         thermo {check}\n\
         thermo_modify lost ignore norm no flush yes\n\
         run 0\n\
         {settle}\
         # rotate: t = 0 at the start of rotation, a dump every {every} steps\n\
         unfix walls\n\
         {unfix_baffles}\
         reset_timestep 0\n\
         variable turn equal {sign}{turn}\n\
         region drum_turning cylinder z 0.0 0.0 {radius:.9e} {lo:.9e} {hi:.9e} side in units box rotate v_turn 0 0 0 0 0 1\n\
         fix walls all wall/gran/region {wall} region drum_turning\n\
         {baffles_turning}\
         dump frames all custom/gz {every} out/tablets.dump.gz id type mol x y z radius\n\
         dump_modify frames sort id format float %.10g\n\
         run {rotation}\n\
         print \"PANCOAT_DONE\"\n",
        hash = case.config_hash,
        ett = tt.restitution,
        etp = tp.restitution,
        ett_l = tsuji_restitution(tt.restitution),
        etp_l = tsuji_restitution(tp.restitution),
        ghost = ghost_cutoff,
        et = tablet.youngs_modulus_pa,
        nt = tablet.poisson_ratio,
        xtt = tangential_damping_ratio(tablet, tablet),
        mtt = tt.friction,
        skin = case.skin_m,
        dt = case.time_step_s,
        lo = -half,
        hi = half,
        check = case.settle_check_steps(),
        settle = case.settle_loop("c_bed_kinetic"),
        every = case.output_every_steps,
        sign = if backwards { "-" } else { "" },
        rotation = case.rotation_steps,
        baffles_at_rest = baffle_walls(case, &wall, "baffle", ""),
        unfix_baffles = unfix_baffles(case, "baffle"),
        baffles_turning = baffle_walls(
            case,
            &wall,
            "baffle_turning",
            &format!("{}{turn}", if backwards { "-" } else { "+" }),
        ),
        start = match order {
            StartOrder::Random => "tablets turned at random",
            StartOrder::Stacked => "tablets stacked, thinnest axis vertical",
        },
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Tsuji's polynomial at the ends of its range: alpha(1) is 0 (no
    /// damping) to the polynomial's rounding, alpha(0.5) = 0.4437.
    #[test]
    fn tsuji_polynomial_values() {
        assert!(tsuji_alpha(1.0).abs() < 1e-3);
        let by_hand = 1.2728 - 4.2783 * 0.5 + 11.087 * 0.25 - 22.348 * 0.125 + 27.467 * 0.0625
            - 18.022 * 0.03125
            + 4.8218 * 0.015625;
        assert!((tsuji_alpha(0.5) - by_hand).abs() < 1e-12);
    }

    /// The mapped restitution meets its defining equation, and gives more
    /// damping (a smaller e') than the study's 0.74 taken as is, since
    /// LIGGGHTS' damping of a Hertz contact is stronger than Tsuji's fit.
    #[test]
    fn mapped_restitution_matches_liggghts_damping() {
        let e = 0.74;
        let mapped = tsuji_restitution(e);
        let beta = e.ln().abs() / (e.ln().powi(2) + std::f64::consts::PI.powi(2)).sqrt();
        assert!((tsuji_alpha(mapped) - 5f64.sqrt() * beta).abs() < 1e-9);
        assert!(mapped < e && mapped > 0.5, "{mapped}");
    }

    /// Equal materials with nu = 0.3: 4 G*/E* = 2 (1 - nu) / (2 - nu).
    #[test]
    fn tangential_ratio_of_equal_materials() {
        let m = Material {
            youngs_modulus_pa: 5e9,
            poisson_ratio: 0.3,
            density_kg_m3: 1300.0,
        };
        let expected = (2.0f64 * 0.7 / 1.7).sqrt();
        assert!((tangential_damping_ratio(&m, &m) - expected).abs() < 1e-12);
    }

    /// The study's tablet on steel: 1/E* = 0.91 (1/5e9 + 1/210e9), E* =
    /// 5.366 GPa, so E_w = 1.4 E* = 7.513 GPa.
    #[test]
    fn wall_modulus_of_the_study() {
        let tablet = Material::study_tablet();
        let pan = Material::study_pan();
        let e_w = wall_modulus(&tablet, &pan);
        assert!((e_w - 7.513e9).abs() < 0.001e9, "{e_w}");
    }
}
