"""Scheme + valence -> exact subdivision matrix, its symmetry checks and its Fourier blocks."""
