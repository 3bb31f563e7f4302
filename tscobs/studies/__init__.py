"""The traffic studies: questions asked of the traffic env with the engine's tools.

They sit above the engine (they use its statistics, budgets and evaluators) and above
the traffic env (they read its feature groups); neither depends on them.

- :mod:`.costs`: what a mask costs in sensors, and the cheapest mask that is as good
  as the best.
- :mod:`.literature`: the literature's observation spaces side by side, ranked by
  their right tail.
"""
