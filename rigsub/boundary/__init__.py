"""Boundary and corner vertices (biermann-grundel-zorin2015): exact subdivision matrices, spectra, char. maps."""

from rigsub.boundary.certify import BoundaryAnalysis, analyse

__all__ = ["BoundaryAnalysis", "analyse"]
