# %% [markdown]
# # Cap-to-band coating ratio against the spray angle
#
# Coats a trajectory at spray angles from 20 to 70 degrees and plots the
# cap-to-band thickness ratio mu_c / mu_b (the study's Eqs. 19-21) with two
# standard errors, and where it crosses 1 (caps and bands coated alike).
# The trajectory is `$PANCOAT_TRAJECTORY` (a `.pctraj` file, a CSV file or a
# LIGGGHTS/LAMMPS dump opened with `pancoat.open_trajectory`); without it, a
# small bed of 200 biconvex tablets is simulated first (about a minute).
# The same code as `ratio_vs_angle.ipynb` (`make_notebooks.py` writes it).

# %%
import os

import matplotlib

if os.environ.get("MPLBACKEND") is None and not os.environ.get("DISPLAY"):
    matplotlib.use("Agg")
import matplotlib.pyplot as plt

import pancoat

out_dir = os.environ.get("PANCOAT_EXAMPLE_OUT", ".")
trajectory = os.environ.get("PANCOAT_TRAJECTORY")
if trajectory is None:
    study = pancoat.Study.default(tablets=200, duration_s=2.0)
    trajectory = study.simulate(os.path.join(out_dir, "example-bed"), force=True)
else:
    trajectory = pancoat.open_trajectory(trajectory)
print(trajectory)

# %% [markdown]
# Every angle is coated in one pass over the frames (image method and ray
# sampler, as `pancoat coat --spray-angle ...`).

# %%
angles = list(range(20, 75, 5))
coating = pancoat.coat(trajectory, spray_angles_deg=angles)
for setup in coating.setups:
    print(f"{setup.spray_angle_deg:4.0f} deg: mu_c/mu_b = {setup.thickness_ratio:.3f}"
          f" +- {setup.thickness_ratio_stderr:.3f}")

# %%
ratios = [s.thickness_ratio for s in coating.setups]
errors = [2 * s.thickness_ratio_stderr for s in coating.setups]
fig, ax = plt.subplots(figsize=(6, 4))
ax.errorbar(angles, ratios, yerr=errors, marker="o", capsize=3, label="pancoat (2 SE)")
ax.axhline(1.0, color="grey", linestyle="--", linewidth=1)
best = pancoat.sweep(trajectory, angles).best_angle_deg
if best is not None:
    ax.axvline(best[0], color="tab:red", linewidth=1,
               label=f"ratio 1 at {best[0]:.1f} +- {best[1]:.1f} deg")
ax.set_xlabel("spray angle below the horizontal (deg)")
ax.set_ylabel("cap-to-band thickness ratio")
ax.legend()
fig.tight_layout()
fig.savefig(os.path.join(out_dir, "ratio_vs_angle.png"), dpi=120)

# %% [markdown]
# Each tablet's coat as a table (a pandas DataFrame when pandas is installed):
# the spread between tablets at 45 degrees.

# %%
tablets = coating.setups[angles.index(45)].per_tablet()
coated = tablets["visits"] > 0
print(f"{int(coated.sum())} of {len(coated)} tablets visited the spray zone")
print("cap / band mean thickness over the tablets (m):",
      tablets["cap_thickness_m"].mean(), tablets["band_thickness_m"].mean())
