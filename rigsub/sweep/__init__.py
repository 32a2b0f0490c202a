"""Sweeps over valence ranges: parallel certify runs, a resumable result store, nightly reports."""
