"""The output formats of every command, written once.

Commands, writers and the reproduce job read these tuples; nothing else lists format names.

Examples
--------
>>> TABLE_FORMATS
('table', 'csv', 'json')
>>> AUDIT_FILES["markdown"]
'audit.md'
"""

from __future__ import annotations

__all__ = ["AUDIT_FILES", "AUDIT_FORMATS", "FIGURE_FORMATS", "TABLE_FORMATS"]

TABLE_FORMATS = ("table", "csv", "json")
"""Standard-output formats of ``solve``, ``kj``, ``ensemble`` and ``bench``."""

AUDIT_FORMATS = ("table", "json", "tex", "markdown")
"""Formats of the audit (``mumodel verify --format``)."""

AUDIT_FILES = {
    "markdown": "audit.md",
    "json": "audit.json",
    "tex": "audit.tex",
    "table": "audit.txt",
}
"""The file ``mumodel reproduce`` writes for each audit format (every one of them)."""

FIGURE_FORMATS = ("png", "pdf", "svg")
"""Image formats of ``mumodel figures --format``."""
