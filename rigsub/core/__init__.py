"""Trusted primitives: balls, three-valued truth, exact cyclotomic numbers, certified eigen-enclosures."""
