"""Floating-point hints and baselines (numpy). Never imported by core/ or check/; never decides anything."""
