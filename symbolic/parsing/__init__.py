"""Parsing of LaTeX: the paper's source and user formulas, strictly, into SymPy."""
