# %% [markdown]
# # The average tablet's coat in 3D
#
# The average tablet (the study's Eq. 19: every triangle's coat thickness
# averaged over all tablets) at 30 and 60 degrees, drawn on the tablet's
# mesh with a colour scale over its own range. The trajectory is
# `$PANCOAT_TRAJECTORY`; without it, a small bed is simulated first. The
# same code as `average_tablet_3d.ipynb`. With PyVista installed,
# `pyvista.PolyData(tablet.vertices, tablet.pyvista_faces())` gives the same
# surface for an interactive view.

# %%
import os

import matplotlib

if os.environ.get("MPLBACKEND") is None and not os.environ.get("DISPLAY"):
    matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

import pancoat

out_dir = os.environ.get("PANCOAT_EXAMPLE_OUT", ".")
trajectory = os.environ.get("PANCOAT_TRAJECTORY")
if trajectory is None:
    study = pancoat.Study.default(tablets=200, duration_s=2.0)
    trajectory = study.simulate(os.path.join(out_dir, "example-bed"), force=True)
coating = pancoat.coat(trajectory, spray_angles_deg=(30, 60))

# %%
fig = plt.figure(figsize=(11, 4.5))
for k, setup in enumerate(coating.setups):
    tablet = setup.average_tablet()
    thickness_um = tablet.thickness_m * 1e6
    low, high = np.nanmin(thickness_um), np.nanmax(thickness_um)
    colours = plt.cm.viridis((thickness_um - low) / max(high - low, 1e-30))
    corners_mm = tablet.vertices[tablet.triangles] * 1e3
    ax = fig.add_subplot(1, 2, k + 1, projection="3d")
    ax.add_collection3d(Poly3DCollection(corners_mm, facecolors=colours, linewidths=0))
    extent = np.abs(tablet.vertices).max() * 1e3
    ax.set_xlim(-extent, extent)
    ax.set_ylim(-extent, extent)
    ax.set_zlim(-extent, extent)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_zlabel("z (mm)")
    ax.set_title(f"{tablet.shape}, {setup.spray_angle_deg:.0f} deg: mu_c/mu_b = {setup.thickness_ratio:.2f}")
    scale = plt.cm.ScalarMappable(cmap="viridis", norm=plt.Normalize(low, high))
    fig.colorbar(scale, ax=ax, shrink=0.6, label="mean coat (um)")
fig.subplots_adjust(left=0.0, right=0.95, bottom=0.05, top=0.9, wspace=0.15)
fig.savefig(os.path.join(out_dir, "average_tablet_3d.png"), dpi=120)
