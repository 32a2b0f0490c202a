"""Boundary and corner vertices (biermann-grundel-zorin2015 §3): the k-regular complex with boundary, one step of its
rules, the exact subdivision matrix and the Bézier conversions of its regular pieces."""
