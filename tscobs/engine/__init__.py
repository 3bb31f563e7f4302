"""The engine: evaluate masks on a budget and search over them.

- :mod:`~tscobs.engine.budget`: what an evaluation spends (:class:`Budget`) and its
  checks; light, so that the command line checks a budget before it loads the rest;
- :mod:`~tscobs.engine.settings`: the other settings a call takes whole, each a
  frozen dataclass checked when made (:class:`Runtime`, :class:`TailTest`,
  :class:`ClimbRule`), and the reading of the old keyword form into them; light too;
- :mod:`~tscobs.engine.evaluator`: the one place that evaluates masks (an
  :class:`Evaluator`, with its runner, store and cache);
- :mod:`~tscobs.engine.evaluation`: its one-call forms, :func:`evaluate`,
  :func:`evaluate_many` and :func:`compare`;
- :mod:`~tscobs.engine.search`: Hill Climbing over masks (:func:`hill_climb`), whose
  climbs are :mod:`~tscobs.engine.climb`'s (:class:`Climber`, :class:`ClimbHooks`)
  and whose result is :mod:`~tscobs.engine.search_result`'s (:class:`SearchResult`).

It is built on :mod:`tscobs.stats`, :mod:`tscobs.problems`, :mod:`tscobs.executors`
(which runs the engine's units of work, :class:`~tscobs.executors.tasks.Task`) and
:mod:`tscobs.store`, and knows nothing of SUMO or torch. This package imports
nothing itself: the public names are :mod:`tscobs`'s (``tscobs.evaluate``, ...).
"""
