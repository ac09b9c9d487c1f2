"""The sections of the derivation, in document order; each module builds one."""

from __future__ import annotations

from mumodel.symbolic.derivation.section import Section
from mumodel.symbolic.derivation.sections import (
    balance,
    closed_form,
    continuum,
    fne,
    geometry,
    homogeneous,
    janssen,
    limits,
    network,
    recursion,
    statics,
)

__all__ = ["SECTIONS"]

SECTIONS: tuple[Section, ...] = (
    geometry.SECTION,
    balance.SECTION,
    recursion.SECTION,
    closed_form.SECTION,
    homogeneous.SECTION,
    continuum.SECTION,
    janssen.SECTION,
    limits.SECTION,
    statics.SECTION,
    fne.SECTION,
    network.SECTION,
)
