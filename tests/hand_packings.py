"""Packings whose forces are worked out by hand, written in the plain format for the tests."""

from __future__ import annotations

import math
from pathlib import Path


def write_pyramid(parent: Path) -> Path:
    """Three unit disks of mass 1 g: two on a frictionless floor 2.4 apart, one on top,
    between frictionless walls touching the lower two (``parent/pyramid``).  Frictionless,
    it is isostatic: each lower grain's contact with the top one carries 0.625 g (``2 N cos
    = 1`` with ``sin = 0.6``), the floor 1.5 g under each, each wall 0.375 g."""
    h = math.sqrt(4 - 1.2**2)
    d = parent / "pyramid"
    d.mkdir()
    (d / "grains.csv").write_text(
        f"id,x,y,r,mass\n10,-1.2,1,1,1\n11,1.2,1,1,1\n12,0,{1 + h!r},1,1\n", encoding="utf-8"
    )
    (d / "boundaries.csv").write_text(
        "id,x,y,nx,ny,mu,load,name\n-1,0,0,0,1,0,,floor\n-2,-2.2,0,1,0,0,,left\n"
        "-3,2.2,0,-1,0,0,,right\n",
        encoding="utf-8",
    )
    return d
