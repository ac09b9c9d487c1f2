"""Any 2D packing: disks between fixed boundaries, their contact network and its statics.

:mod:`mumodel.numeric.network.packing` (grains, boundaries, contacts),
:mod:`mumodel.numeric.network.plain` (the plain CSV format, contacts from the geometry,
rattlers), :mod:`mumodel.numeric.network.statics` (the sparse balances and cones),
:mod:`mumodel.numeric.network.envelope` (min and max of linear quantities of the forces),
:mod:`mumodel.numeric.network.ensemble` (the force network ensemble) and
:mod:`mumodel.numeric.network.zigzag` (the paper's column as a network).
"""
