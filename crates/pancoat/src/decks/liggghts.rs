//! The LIGGGHTS 3.8 deck: `fix particletemplate/multisphere` with the
//! clump in its principal frame and the true shape's mass and inertia
//! (`mass`, `inertia_tensor`, `use_density`: LIGGGHTS then takes the
//! template's centre of mass at its origin, `src/fix_template_multisphere.cpp`,
//! `post_create`), `fix multisphere`, `pair gran model hertz tangential
//! history` (the law of pancoat's `tangential_cap = "spring"`), the pan as
//! `fix mesh/surface` + `fix wall/gran` turned by `fix move/mesh rotate`,
//! insertion by `fix insert/rate/region` in waves.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{bail, Context};
use pancoat_dem::TangentialCap;
use pancoat_geometry::clump::write_template;
use pancoat_geometry::io::write_pan_stl;

use super::{prime_at_least, write_text, DeckCase, INPUT_FILE};

/// The clump template the deck reads (principal frame).
pub const CLUMP_FILE: &str = "tablet.multisphere";
/// The pan mesh the deck reads (metres, pancoat's frame).
pub const PAN_FILE: &str = "pan.stl";
/// The README's lines on the engine's own files.
pub const FILES_NOTE: &str = "- `tablet.multisphere`: the clump in its principal frame (centre of mass at the origin), metres.\n- `pan.stl`: the pan's walls (metres), turned by `fix move/mesh`.\n";

/// Writes the LIGGGHTS files of `case` into `out`; returns what the user
/// should know (nothing yet).
pub fn write(case: &DeckCase, out: &Path) -> anyhow::Result<Vec<String>> {
    if case.tangential_cap != TangentialCap::Spring {
        bail!(
            "`dem.tangential_cap` = \"total\": LIGGGHTS 3.8's `tangential history` caps the spring alone; export with `tangential_cap = \"spring\"` (the default) or use `pancoat export lammps`"
        );
    }
    let clump = write_template(
        &case.principal_spheres(),
        &format!(
            "pancoat clump of the {} tablet, principal frame (centre of mass at the origin), x y z r in metres",
            case.shape.name
        ),
    );
    write_text(out, CLUMP_FILE, &clump)?;
    let pan_path = out.join(PAN_FILE);
    write_pan_stl(&case.pan_mesh, &pan_path, 1.0)
        .with_context(|| format!("cannot write {}", pan_path.display()))?;
    write_text(out, INPUT_FILE, &input_script(case))?;
    Ok(Vec::new())
}

/// The input script.
pub fn input_script(case: &DeckCase) -> String {
    let (low, high) = case.box_corners();
    let tablet = &case.tablet_material;
    let pan = &case.pan_material;
    let (tt, tp) = (&case.tablet_tablet, &case.tablet_pan);
    let moments = case.shape.principal_moments;
    let spheres = case.shape.sphere_radii.len();
    let density = tablet.density_kg_m3;
    let seed = |k: u64| prime_at_least(10_007 + (case.seed % 100_000) * 307 + k * 100_003);
    let insert_radius = case.free_radius_m - 1.02 * case.shape.bounding_radius_m;
    let insert_half = 0.5 * case.pan_length_m - 1.02 * case.shape.bounding_radius_m;
    let wave_steps = ((case.settle.batch_fall_time_s / case.time_step_s).round() as u64).max(1);
    // A wave inserts at most what random sequential addition of bounding
    // spheres fits in the region at a quarter of its volume.
    let region_volume = std::f64::consts::PI * insert_radius.powi(2) * 2.0 * insert_half;
    let bound_volume = 4.0 / 3.0 * std::f64::consts::PI * case.shape.bounding_radius_m.powi(3);
    let wave_capacity =
        ((0.25 * region_volume / bound_volume) as usize).clamp(1, case.tablet_count);
    let mut s = String::new();
    let _ = write!(
        s,
        "# pancoat study as a LIGGGHTS 3.8 deck (config hash {hash}); run with ./run.sh [RANKS]\n\
         # frame: metres, pan axis +z through the origin, gravity -y, rotation about +z\n\
         variable ranks index 1\n\
         atom_style sphere\n\
         atom_modify map array sort 0 0\n\
         boundary f f f\n\
         newton off\n\
         communicate single vel yes\n\
         units si\n\
         hard_particles yes\n\
         region domain block {lx:.6e} {hx:.6e} {ly:.6e} {hy:.6e} {lz:.6e} {hz:.6e} units box\n\
         create_box 2 domain\n\
         neighbor {skin:.6e} bin\n\
         neigh_modify delay 0\n\
         # materials: type 1 tablet, type 2 pan (Young's moduli x the config's stiffness factor)\n\
         fix m1 all property/global youngsModulus peratomtype {et:.6e} {ep:.6e}\n\
         fix m2 all property/global poissonsRatio peratomtype {nt} {np}\n\
         fix m3 all property/global coefficientRestitution peratomtypepair 2 {ett} {etp} {etp} {etp}\n\
         fix m4 all property/global coefficientFriction peratomtypepair 2 {mtt} {mtp} {mtp} {mtp}\n\
         pair_style gran model hertz tangential history\n\
         pair_coeff * *\n\
         timestep {dt:e}\n\
         fix gravity all gravity 9.81 vector 0.0 -1.0 0.0\n\
         fix pan all mesh/surface file {PAN_FILE} type 2\n\
         fix walls all wall/gran model hertz tangential history mesh n_meshes 1 meshes pan\n\
         # the tablet: {spheres} spheres, the true shape's mass and inertia (principal frame)\n\
         fix tablet all particletemplate/multisphere {s1} atom_type 1 density constant {density} nspheres {spheres} ntry 1000000 &\n\
         \x20   spheres file {CLUMP_FILE} scale 1.0 type 1 &\n\
         \x20   mass {mass:.9e} inertia_tensor {ixx:.9e} 0 0 {iyy:.9e} 0 {izz:.9e} use_density\n\
         fix tablets all particledistribution/discrete {s2} 1 tablet 1.0\n\
         # fill: waves of random non-overlapping tablets in the free cylinder ({per} at most each), each falling {fall} s\n\
         region fill cylinder z 0.0 0.0 {ir:.6e} {iz0:.6e} {iz1:.6e} units box\n\
         fix fill all insert/rate/region seed {s3} distributiontemplate tablets nparticles {count} particlerate {rate:.6e} &\n\
         \x20   insert_every {wave} overlapcheck yes all_in yes vel constant 0.0 0.0 0.0 orientation random region fill ntry_mc 10000\n\
         fix bodies all multisphere\n\
         compute nc all contact/atom\n\
         compute ncs all reduce sum c_nc\n\
         variable contacts equal c_ncs/2\n\
         fix ts all check/timestep/gran {check} 0.1 0.1\n\
         thermo_style custom step time atoms ke f_ts[1] f_ts[2] v_contacts cpu\n\
         thermo {check}\n\
         thermo_modify lost ignore norm no flush yes\n\
         run 1\n\
         variable tablets_in equal atoms/{spheres}\n\
         variable fill_wave loop {waves}\n\
         label fill_loop\n\
         run {wave}\n\
         if \"${{tablets_in}} >= {count}\" then \"jump SELF fill_done\"\n\
         next fill_wave\n\
         jump SELF fill_loop\n\
         label fill_done\n\
         unfix fill\n\
         {settle}\
         # rotate: t = 0 at the start of rotation, a dump every {every} steps\n\
         reset_timestep 0\n\
         fix turn all move/mesh mesh pan rotate origin 0.0 0.0 0.0 axis 0.0 0.0 {axis_z} period {period:.9e}\n\
         dump frames all custom {every} out/tablets.dump id type mol x y z radius\n\
         dump_modify frames sort id format \"%d %d %d %.10g %.10g %.10g %.10g\"\n\
         run {rotation}\n\
         print \"PANCOAT_DONE\"\n",
        hash = case.config_hash,
        lx = low.x,
        hx = high.x,
        ly = low.y,
        hy = high.y,
        lz = low.z,
        hz = high.z,
        skin = case.skin_m,
        et = tablet.youngs_modulus_pa,
        ep = pan.youngs_modulus_pa,
        nt = tablet.poisson_ratio,
        np = pan.poisson_ratio,
        ett = tt.restitution,
        etp = tp.restitution,
        mtt = tt.friction,
        mtp = tp.friction,
        dt = case.time_step_s,
        s1 = seed(1),
        s2 = seed(2),
        s3 = seed(3),
        mass = case.shape.mass_kg,
        ixx = moments.x,
        iyy = moments.y,
        izz = moments.z,
        fall = case.settle.batch_fall_time_s,
        per = wave_capacity,
        ir = insert_radius,
        iz0 = -insert_half,
        iz1 = insert_half,
        wave = wave_steps,
        rate = wave_capacity as f64 / (wave_steps as f64 * case.time_step_s),
        count = case.tablet_count,
        check = case.settle_check_steps(),
        settle = case.settle_loop("ke"),
        every = case.output_every_steps,
        period = case.period_s().abs(),
        axis_z = if case.speed_rpm < 0.0 { "-1.0" } else { "1.0" },
        waves = case.tablet_count + 100,
        rotation = case.rotation_steps,
    );
    s
}
