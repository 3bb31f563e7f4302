"""Environments shipped with tscobs: the grid world (Paddle and SUMO come later)."""
