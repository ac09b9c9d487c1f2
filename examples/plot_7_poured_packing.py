"""
Pour a 2D packing, draw its force chains, and bound its floor load
==================================================================

The zigzag is one contact network; any packing of disks is another. Here a rigid-body engine
(pymunk) pours 80 disks into a box, and the package asks of the result what it asks of the
paper's column: which floor loads do the balances of every grain and Coulomb's cones allow,
and where does the engine's own equilibrium fall among them? The engine's forces are data to
check, not the truth: many force configurations hold the same packing.
"""

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Circle

from mumodel.numeric.network.envelope import boundary_load, floor_boundary, network_envelope
from mumodel.numeric.network.pour import PourSpec, pour
from mumodel.numeric.network.statics import network_system
from mumodel.numeric.paper import EQUATION_NUMBERS

# %%
# Pour
# ----
# 80 grains, radii 20 % polydisperse, in a box 8 mean diameters wide, friction 0.5 at every
# contact. The engine steps until the kinetic energy per grain is below 5e-13 m g d; the same
# seed gives the same packing, byte for byte.

poured = pour(PourSpec(grains=80, width=8.0, polydispersity=0.2, mu=0.5, seed=7))
net = poured.network
print(f"settled: {poured.settled} after {poured.steps} steps")
print(f"{net.grains} grains, {net.contacts} contacts, weight {net.mass.sum():.2f} g")

# %%
# The engine's force chains
# -------------------------
# One segment per contact, from a grain's centre to the other body, as wide as its normal
# force: the chains carry the weight to the floor and the walls.

fig, ax = plt.subplots(figsize=(4.0, 4.5))
scale = 3.0 / float(poured.normal.max())
for k, (i, j) in enumerate(net.pair):
    start = net.xy[i]
    end = net.xy[j] if j >= 0 else start + net.radius[i] * net.normals()[k]
    ax.plot(*np.c_[start, end], color="0.15", lw=0.3 + scale * poured.normal[k])
for (x, y), r in zip(net.xy, net.radius, strict=True):
    ax.add_patch(Circle((x, y), r, fill=False, lw=0.4, color="C0"))
ax.set_aspect("equal")
ax.set_xlim(-0.2, 8.2)
ax.set_ylim(-0.2, float(net.xy[:, 1].max() + 1))
ax.set_title("the engine's force chains (width: normal force)", fontsize="small")

# %%
# The envelope of the floor load
# ------------------------------
# Every grain's two force balances (the network form of the paper's force balances, whose
# equation number the script prints from the paper's table) and its moment balance, and
# Coulomb's cone ``|T| <= mu N`` at every contact: the floor load's minimum and maximum are two
# linear programmes (HiGHS). The engine's floor load must lie between them.

floor = floor_boundary(net)
env = network_envelope(network_system(net, torque=True), [boundary_load(net, floor)])
engine = float(poured.normal[net.boundary_contacts(floor)].sum())
print(f"the zigzag's force balances: the paper's eq. ({EQUATION_NUMBERS['eq2']})")
print(f"floor load: envelope [{env.lower[0]:.2f}, {env.upper[0]:.2f}] g ({env.status_max[0]})")
print(f"the engine's floor load: {engine:.2f} g, the grains' weight: {net.mass.sum():.2f} g")
print(f"inside the envelope: {env.lower[0] - 1e-6 <= engine <= env.upper[0] + 1e-6}")
plt.show()
