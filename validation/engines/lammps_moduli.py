#!/usr/bin/env python3
"""Which effective moduli Debian's LAMMPS (29 Sep 2021) gives `pair granular hertz/material E e nu`
and `fix wall/gran/region granular hertz/material E_w e nu`, measured, not read: the contact time of
an undamped head-on impact (no gravity) against Hertz's closed form
t_c = 2.8683 (m*^2 / (R* E*^2 v))^(1/5) (Johnson, Contact Mechanics, eq. 11.24).
  pair: two equal spheres (r 1.5 mm, 1300 kg/m^3) meet at 2 x 0.25 m/s: m* = m/2, R* = r/2;
        expected E* = E / (2 (1 - nu^2)).
  wall: one sphere at 0.5 m/s onto a region wall: m* = m, R* = r; two candidates,
        E* = E_w / (2 (1 - nu^2)) (the wall as the particle's material) and E_w / (2 (1 - nu)).
  damping: the same pair impact with `damping tsuji` at the restitution e' the deck gives LAMMPS
        for e = 0.74 (alpha(e') = sqrt(5) |beta(e)|), against the rebound of LIGGGHTS' (and
        pancoat's) law, m* x'' = -4/3 E* sqrt(R*) x^(3/2) - 2 sqrt(5/6) |beta| sqrt(2 E* sqrt(R* x) m*) x',
        integrated here by RK4.
Prints each measured time, the candidates and which holds: pancoat's LAMMPS deck takes the wall's
modulus from the one that holds (crates/pancoat/src/decks/lammps.rs, `wall_modulus`).
usage: lammps_moduli.py WORKDIR   (needs `lmp` on PATH)"""
import math, os, subprocess, sys

work = sys.argv[1] if len(sys.argv) > 1 else "lammps-moduli"
os.makedirs(work, exist_ok=True)
r, rho, nu, dt, e = 1.5e-3, 1300.0, 0.3, 1e-8, 1e8
m = rho * 4.0 / 3.0 * math.pi * r**3
head = f"""units si
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
region box block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box
create_box 1 box
pair_style granular
pair_coeff * * hertz/material {e} 0.0 {nu} tangential linear_nohistory 0 0 damping velocity
fix move all nve/sphere
timestep {dt}
"""
pair = head + f"""create_atoms 1 single {-r - 1e-7} 0 0 units box
create_atoms 1 single {r + 1e-7} 0 0 units box
set group all diameter {2*r} density {rho}
velocity all set 0.25 0 0 units box
group right id 2
velocity right set -0.25 0 0 units box
variable inside equal (x[2]-x[1])<{2*r}
fix count all ave/time 1 1 1 v_inside file inside.txt
run 200000
"""
wall = head + f"""create_atoms 1 single 0 {-0.005 + r + 1e-7} 0 units box
set atom 1 diameter {2*r} density {rho}
velocity all set 0 -0.5 0 units box
region floor block -0.009 0.009 -0.005 0.009 -0.009 0.009 side in units box
fix wall all wall/gran/region granular hertz/material {e} 0.0 {nu} tangential linear_nohistory 0 0 damping velocity region floor
variable inside equal (y[1]+0.005)<{r}
fix count all ave/time 1 1 1 v_inside file inside.txt
run 200000
"""

def contact_time(name, deck):
    folder = os.path.join(work, name)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "in.test"), "w") as f:
        f.write(deck)
    subprocess.run(["lmp", "-in", "in.test", "-log", "log.test"], cwd=folder, check=True,
                   stdout=subprocess.DEVNULL)
    lines = open(os.path.join(folder, "inside.txt")).read().split("\n")
    return dt * sum(int(float(l.split()[1])) for l in lines if l.strip() and not l.startswith("#"))

def hertz(m_eff, r_eff, e_star, v):
    return 2.8683 * (m_eff**2 / (r_eff * e_star**2 * v)) ** 0.2

pair_t = contact_time("pair", pair)
pair_hertz = hertz(m / 2, r / 2, e / (2 * (1 - nu * nu)), 0.5)
print(f"pair: measured {pair_t:.4e} s, Hertz with E/(2(1-nu^2)) {pair_hertz:.4e} s ({100*(pair_t/pair_hertz-1):+.2f} %)")
wall_t = contact_time("wall", wall)
candidates = {"E_w/(2(1-nu^2))": e / (2 * (1 - nu * nu)), "E_w/(2(1-nu))": e / (2 * (1 - nu))}
errors = {k: wall_t / hertz(m, r, s, 0.5) - 1 for k, s in candidates.items()}
for k, err in errors.items():
    print(f"wall: measured {wall_t:.4e} s, Hertz with E* = {k}: {100*err:+.2f} %")
print("wall holds:", min(errors, key=lambda k: abs(errors[k])))

def tsuji_alpha(e):
    return 1.2728 - 4.2783*e + 11.087*e**2 - 22.348*e**3 + 27.467*e**4 - 18.022*e**5 + 4.8218*e**6

def beta(e):
    return -math.log(e) / math.sqrt(math.log(e)**2 + math.pi**2)

def mapped(e):
    low, high = 1e-6, 1.0
    for _ in range(80):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if tsuji_alpha(mid) > math.sqrt(5) * beta(e) else (low, mid)
    return 0.5 * (low + high)

def liggghts_rebound(e_cor, m_eff, r_eff, e_star, v):
    k = 4.0 / 3.0 * e_star * math.sqrt(r_eff)
    c = 2.0 * math.sqrt(5.0 / 6.0) * beta(e_cor)
    def acc(x, u):
        if x <= 0:
            return 0.0
        return (-k * x**1.5 - c * math.sqrt(2.0 * e_star * math.sqrt(r_eff * x) * m_eff) * u) / m_eff
    x, u, h = 0.0, v, 1e-9
    while True:
        k1x, k1u = u, acc(x, u)
        k2x, k2u = u + 0.5*h*k1u, acc(x + 0.5*h*k1x, u + 0.5*h*k1u)
        k3x, k3u = u + 0.5*h*k2u, acc(x + 0.5*h*k2x, u + 0.5*h*k2u)
        k4x, k4u = u + h*k3u, acc(x + h*k3x, u + h*k3u)
        x += h * (k1x + 2*k2x + 2*k3x + k4x) / 6
        u += h * (k1u + 2*k2u + 2*k3u + k4u) / 6
        if x < 0:
            return -u / v

e_study = 0.74
e_lammps = mapped(e_study)
damped = pair.replace("hertz/material {0} 0.0 {1} tangential linear_nohistory 0 0 damping velocity".format(e, nu),
                      "hertz/material {0} {1:.9f} {2} tangential linear_nohistory 0 0 damping tsuji".format(e, e_lammps, nu))
damped = damped.replace("fix count all ave/time 1 1 1 v_inside file inside.txt\n", "")
damped = damped.replace("run 200000", "run 200000\nprint \"REBOUND ${rebound}\"")
damped = damped.replace("variable inside", "variable rebound equal vx[2]/0.25\nvariable inside")
assert "damping tsuji" in damped
folder = os.path.join(work, "damped")
os.makedirs(folder, exist_ok=True)
with open(os.path.join(folder, "in.test"), "w") as f:
    f.write(damped)
subprocess.run(["lmp", "-in", "in.test", "-log", "log.test"], cwd=folder, check=True, stdout=subprocess.DEVNULL)
measured = next(float(l.split()[1]) for l in open(os.path.join(folder, "log.test")) if l.startswith("REBOUND"))
reference = liggghts_rebound(e_study, m / 2, r / 2, e / (2 * (1 - nu * nu)), 0.5)
print(f"damping: LAMMPS tsuji at e' = {e_lammps:.4f} rebounds at {measured:.4f}; LIGGGHTS' law at e = {e_study} "
      f"at {reference:.4f} ({100*(measured/reference-1):+.2f} %)")
