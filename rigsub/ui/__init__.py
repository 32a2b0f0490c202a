"""Presentation helpers for the commands: progress reporting and tables."""
