"""Uniform sampling of polytopes: the force network ensemble of the column.

:mod:`.polytope` (the polytope in the coordinates of its affine hull, boundedness, interior),
:mod:`.rounding` (the maximum-volume-ellipsoid frame), :mod:`.hitandrun` (the chains),
:mod:`.hopsy_chains` (the optional engine), :mod:`.chains` (worker processes), :mod:`.run`
(chains until the reported statistics converge), :mod:`.diagnostics`
(R-hat, ESS, Monte Carlo standard errors) and :mod:`.fne` (the admissible forces of a
:class:`~mumodel.numeric.envelope.StaticProblem`).
"""
