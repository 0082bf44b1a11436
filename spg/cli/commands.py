"""Registers the pipeline commands on the `spg` app (each lives in its own module)."""
