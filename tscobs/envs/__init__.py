"""Environments shipped with tscobs: the grid world (and, later, Paddle and SUMO traffic)."""
