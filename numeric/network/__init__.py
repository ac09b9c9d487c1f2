"""Any 2D packing: disks between fixed boundaries, their contact network and its statics.

:mod:`.packing` (grains, boundaries, contacts), :mod:`.statics` (the sparse balances and
cones), :mod:`.envelope` (min and max of linear quantities of the forces), :mod:`.zigzag` (the
paper's column as a network).
"""
