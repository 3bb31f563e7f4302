"""Tools for checking the engine and your own problems: planted problems with known answers."""

from tscobs.testing.planted import PlantedEnv, BatchedPlanted, planted_problem

__all__ = ["BatchedPlanted", "PlantedEnv", "planted_problem"]
