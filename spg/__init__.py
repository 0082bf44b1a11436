"""Sketch-Plan-Generalize."""
