"""A packing in a script or a notebook: read it, bound its forces, sample them.

The same steps as ``mumodel network`` (which calls these functions): :func:`read_packing`
reads a folder in any of the formats the command reads (the plain format, a LAMMPS/LIGGGHTS
2D run, PeGS2 output; contacts found from the geometry where none are given, rattlers set
aside), :meth:`PackingStudy.from_csv` the plain format's files under any names;
:class:`PackingStudy` holds it and answers :meth:`~PackingStudy.envelope` (the
minimum and maximum of the floor load, of every boundary's load, of every contact's normal
force or of every grain's total contact force) and :meth:`~PackingStudy.sample` (the force
network ensemble), with or without the moment balance and rolling resistance.

Examples
--------
>>> import tempfile
>>> from mumodel.numeric.network.packing import Boundary, Network
>>> from mumodel.numeric.network.plain import write_plain
>>> floor = Boundary((0.0, 0.0), (0.0, 1.0), 0.0, name="floor")
>>> walls = [floor, Boundary((-1.0, 0.0), (1.0, 0.0), 0.0, name="left"),
...          Boundary((1.0, 0.0), (-1.0, 0.0), 0.0, name="right")]
>>> net = Network.build([(0.0, 1.0, 1.0, 2.0)], walls, [(0, -1), (0, -2), (0, -3)])
>>> with tempfile.TemporaryDirectory() as folder:
...     _ = write_plain(net, folder)
...     study = PackingStudy.from_folder(folder)
>>> env = study.envelope("floor", torque=True)  # frictionless: the floor carries the weight
>>> env.lower.tolist(), env.upper.tolist()
([2.0], [2.0])
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass
from pathlib import Path

from mumodel.numeric.errors import ParameterError
from mumodel.numeric.network import QUANTITIES
from mumodel.numeric.network.ensemble import NetworkRun, network_polytope, sample_network
from mumodel.numeric.network.envelope import (
    NetworkEnvelope,
    Quantity,
    boundary_load,
    contact_normal,
    floor_boundary,
    grain_total,
    network_envelope,
)
from mumodel.numeric.network.foreign import read_lammps, read_pegs2
from mumodel.numeric.network.packing import MU_DEFAULT, Network
from mumodel.numeric.network.plain import (
    GAP_DEFAULT,
    Packing2D,
    read_csv_files,
    read_plain,
)
from mumodel.numeric.network.statics import NetworkSystem, network_system
from mumodel.numeric.sampling.run import RunSpec
from mumodel.numeric.text_files import present

__all__ = ["QUANTITIES", "PackingStudy", "quantities", "read_packing"]


def read_packing(
    folder: str | os.PathLike[str],
    mu: float = MU_DEFAULT,
    density: float = 1.0,
    gap: float | None = None,
) -> Packing2D:
    """The packing in ``folder``: a LAMMPS/LIGGGHTS run when it holds ``atoms.dump``, PeGS2
    output when it holds ``particle_positions.txt``, else the plain format (``mu``: grain
    contacts without their own; ``density``: grains without a mass; ``gap``: contacts found
    from the geometry, in mean radii, default :data:`~.plain.GAP_DEFAULT`)."""
    if not isinstance(folder, (str, os.PathLike)):
        raise ParameterError(f"folder must be a path (got {type(folder).__name__})")
    root = Path(folder)
    g = GAP_DEFAULT if gap is None else gap
    if present(root / "atoms.dump"):  # a folder or a broken link of that name is refused
        return read_lammps(root, mu=mu, density=density, gap=g)
    if present(root / "particle_positions.txt"):
        return read_pegs2(root, mu=mu, density=density)
    return read_plain(root, mu=mu, density=density, gap=g)


def quantities(net: Network, which: str) -> list[Quantity]:
    """The quantities named ``which`` (one of :data:`QUANTITIES`)."""
    if which == "floor":
        return [boundary_load(net, floor_boundary(net))]
    if which == "boundaries":
        return [boundary_load(net, b) for b in range(len(net.boundaries))]
    if which == "contacts":
        return [contact_normal(net, k) for k in range(net.contacts)]
    if which == "grains":
        return [grain_total(net, g) for g in range(net.grains)]
    raise ParameterError(f"quantity must be one of {', '.join(QUANTITIES)} (got {which!r})")


@dataclass(frozen=True)
class PackingStudy:
    """A packing read from files (:func:`read_packing`) and the questions it answers."""

    packing: Packing2D

    @classmethod
    def from_folder(
        cls,
        folder: str | os.PathLike[str],
        mu: float = MU_DEFAULT,
        density: float = 1.0,
        gap: float | None = None,
    ) -> PackingStudy:
        """Read ``folder`` (:func:`read_packing`)."""
        return cls(read_packing(folder, mu, density, gap))

    @classmethod
    def from_csv(
        cls,
        grains: str | os.PathLike[str],
        boundaries: str | os.PathLike[str],
        contacts: str | os.PathLike[str] | None = None,
        mu: float = MU_DEFAULT,
        density: float = 1.0,
        gap: float | None = None,
    ) -> PackingStudy:
        """Read the plain format's CSV files, under any names
        (:func:`~.plain.read_csv_files`; ``contacts`` None: found from the geometry)."""
        for name, value in (("grains", grains), ("boundaries", boundaries), ("contacts", contacts)):
            if not (
                isinstance(value, (str, os.PathLike)) or (name == "contacts" and value is None)
            ):
                raise ParameterError(f"{name} must be a path (got {type(value).__name__})")
        g = GAP_DEFAULT if gap is None else gap
        return cls(read_csv_files(grains, boundaries, contacts, mu, density, g))

    @property
    def network(self) -> Network:
        """The contact network (rattlers set aside)."""
        return self.packing.network

    def system(self, torque: bool = False, rolling: float | None = None) -> NetworkSystem:
        """Its balances and cones (:func:`~.statics.network_system`)."""
        return network_system(self.network, torque, rolling)

    def envelope(
        self,
        which: str | Sequence[Quantity] = "floor",
        torque: bool = False,
        rolling: float | None = None,
        workers: int = 1,
        executor: Executor | None = None,
        progress: Callable[[int], object] | None = None,
    ) -> NetworkEnvelope:
        """The minimum and maximum of the quantities ``which`` (a name of
        :data:`QUANTITIES`, or quantities) over the admissible forces
        (:func:`~.envelope.network_envelope`)."""
        qs: list[Quantity] | None
        try:
            qs = quantities(self.network, which) if isinstance(which, str) else list(which)
        except TypeError:  # None, a number: not a list
            qs = None
        if qs is None or not all(isinstance(q, Quantity) for q in qs):
            raise ParameterError(
                f"which must be one of {', '.join(QUANTITIES)} or a list of quantities "
                "(contact_normal, boundary_load, grain_total)"
            )
        return network_envelope(self.system(torque, rolling), qs, progress, workers, executor)

    def sample(
        self,
        torque: bool = False,
        rolling: float | None = None,
        force_cap: float | None = None,
        spec: RunSpec | None = None,
        executor: Executor | None = None,
        progress: Callable[[int], object] | None = None,
    ) -> NetworkRun:
        """The force network ensemble until its floor load and f-distribution converge
        (:func:`~.ensemble.sample_network`; ``force_cap`` g where the polytope is
        unbounded; ``spec`` the chains, default :class:`~mumodel.numeric.sampling.run.RunSpec`)."""
        npol = network_polytope(self.system(torque, rolling), force_cap)
        return sample_network(npol, spec or RunSpec(), progress, executor)
