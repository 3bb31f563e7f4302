"""Tools for checking the engine and your own problems: planted known answers."""

from tscobs.testing.planted import BatchedPlanted, PlantedEnv, planted_problem

__all__ = ["BatchedPlanted", "PlantedEnv", "planted_problem"]
