"""Tools for checking the engine and your own problems: planted known answers.

The planted problems live with the other problems (:mod:`tscobs.problems.planted`);
they are re-exported here, beside the fault injection (:mod:`.faults`) and the batched
check (:mod:`.batched`).
"""

from tscobs.problems.planted import BatchedPlanted, PlantedEnv, planted_problem

__all__ = ["BatchedPlanted", "PlantedEnv", "planted_problem"]
