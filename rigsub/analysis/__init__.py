"""The pipeline: spectrum -> characteristic map -> checks; the one place that escalates precision."""
