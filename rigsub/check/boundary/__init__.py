"""The checker's own analysis of a boundary vertex (biermann-grundel-zorin2015): the complex R_k, the exact
subdivision matrix with its reflection split, the spectrum and the dominant pair, re-derived from the recorded rules.
"""
