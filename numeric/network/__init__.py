"""Any 2D packing: disks between fixed boundaries, their contact network and its statics.

:mod:`mumodel.numeric.network.packing` (grains, boundaries, contacts),
:mod:`mumodel.numeric.network.plain` (the plain CSV format, contacts from the geometry,
rattlers), :mod:`mumodel.numeric.network.statics` (the sparse balances and cones),
:mod:`mumodel.numeric.network.envelope` (min and max of linear quantities of the forces),
:mod:`mumodel.numeric.network.ensemble` (the force network ensemble),
:mod:`mumodel.numeric.network.study` (all of it for a script or a notebook) and
:mod:`mumodel.numeric.network.zigzag` (the paper's column as a network).
"""

QUANTITIES = ("floor", "boundaries", "contacts", "grains")
"""The named sets of quantities of an envelope: the floor load, every boundary's load, every
contact's normal force, every grain's total contact force (the sum of its contacts' normal
forces); here, without imports, for the command line's parser."""
