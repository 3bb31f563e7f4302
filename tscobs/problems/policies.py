"""Random policy families: batched numpy policies identified by an index under a seed.

A family draws the parameters of policy ``k`` from the experiment seed and ``k`` alone
(:func:`tscobs.seeding.rng`), always for the *full* observation space. Evaluating under
a mask then drops the rows of the first layer that belong to excluded inputs
(:meth:`PolicyFamily.restrict`). This is the common-random-number rule: policy ``k`` has
the same weights for a group under every mask, so two masks are compared on the same
policies, not on different luck.

Parameters are a dict of arrays whose first axis is the policy (batch) axis, so one call
acts for many policies (or many episodes of them) at once.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from typing import Any, ClassVar

import numpy as np

from tscobs import seeding
from tscobs.errors import ProblemError, UnknownNameError, unknown

__all__ = [
    "MLP",
    "POLICY_FAMILIES",
    "Linear",
    "Params",
    "PolicyFamily",
    "Sign",
    "Softmax",
    "family_options",
    "linear_scores",
    "make_policy",
    "options_of",
]

Params = dict[str, np.ndarray]
"""A batch of policies' parameters: arrays with the policy axis first."""


class PolicyFamily(ABC):
    """A family of random policies over ``[s; 1]`` (the observation and a bias input).

    Subclasses name the parameter whose rows are the inputs (:attr:`input_key`, shape
    (n_policies x (n_inputs + 1) x width), the last row being the bias) and implement
    :meth:`_draw` and :meth:`act`.
    """

    name: ClassVar[str]
    input_key: ClassVar[str]
    weight_keys: ClassVar[tuple[str, ...]] = ()
    """The parameters that are ``[x; 1]`` weight arrays read through
    :func:`linear_scores`, which :meth:`prepare` may split (none by default: a family's
    own ``act`` may read its parameters directly)."""
    stochastic: ClassVar[bool] = False
    """Whether :meth:`act` draws random numbers (from the generator it is given)."""
    OPTIONS: ClassVar[dict[str, Any]] = {}
    """The family's options (its constructor's keyword arguments) and defaults: what
    a problem accepts as ``-o NAME=VALUE`` when this family is chosen."""

    @abstractmethod
    def _draw(self, rng: np.random.Generator, n_inputs: int, n_actions: int) -> Params:
        """Draw one policy's parameters (no batch axis) for the full input space."""

    @abstractmethod
    def act(self, params: Params, obs: np.ndarray, rng: Any = None) -> np.ndarray:
        """Choose actions.

        Args:
            params: a batch of n policies (restricted to the observed inputs).
            obs: (n x n_observed) observations, row i for policy i.
            rng: the random numbers of a stochastic family (ignored by the others):
                a generator, or one generator per row.

        Returns:
            (n,) integer actions.
        """

    def options(self) -> dict[str, Any]:
        """The family's settings, for reports and fingerprints."""
        return {}

    def check(self, n_actions: int) -> None:
        """Raise :class:`ProblemError` if the family cannot act in ``n_actions``."""
        if n_actions < 1:
            raise ProblemError(f"{self.name} policies need at least one action")

    def sample(
        self,
        seed: int,
        policies: Sequence[int],
        n_inputs: int,
        n_actions: int,
        key: Sequence[int] = (),
    ) -> Params:
        """Draw the full-space parameters of the given policy indices.

        Args:
            seed: the experiment seed.
            policies: policy indices; policy ``k`` is the same whatever else is drawn.
            n_inputs: size of the full observation (every group observed).
            n_actions: size of the discrete action space.
            key: extra key, e.g. an agent's index in a multi-agent problem, so that
                different agents get independent policies.

        Returns:
            Parameters with a leading axis of ``len(policies)``.
        """
        self.check(n_actions)
        draws = [
            self._draw(
                seeding.rng(seed, seeding.POLICY, int(k), *key), n_inputs, n_actions
            )
            for k in policies
        ]
        if not draws:
            empty = self._draw(np.random.default_rng(0), n_inputs, n_actions)
            return {name: value[None][:0] for name, value in empty.items()}
        return {name: np.stack([d[name] for d in draws]) for name in draws[0]}

    def prepare(self, params: Params) -> Params:
        """The same policies in the form :meth:`act` is fastest with, over many steps.

        Each ``[s; 1]`` weight array is split once into its input rows and its bias
        row, each contiguous, so that no step copies them again (a matrix product
        over a strided view copies it first). :meth:`act` gives the same actions,
        bit for bit, for either form; the batch axis stays first, so a prepared
        batch can be indexed and repeated as before.
        """
        out: Params = {}
        for name, value in params.items():
            if name in self.weight_keys:
                out[name + INPUTS] = np.ascontiguousarray(value[:, :-1, :])
                out[name + BIAS] = np.ascontiguousarray(value[:, -1, :])
            else:
                out[name] = value
        return out

    def restrict(self, params: Params, keep: np.ndarray) -> Params:
        """Keep only the input rows ``keep`` (and the bias row) of the first layer.

        Args:
            params: full-space parameters from :meth:`sample`.
            keep: sorted indices of the observed inputs.
        """
        first = params[self.input_key]
        rows = np.append(np.asarray(keep, dtype=np.intp), first.shape[1] - 1)
        restricted = dict(params)
        restricted[self.input_key] = first[:, rows, :]
        return restricted


def repeat(params: Params, times: int) -> Params:
    """Repeat each policy ``times`` times along the batch axis (one per rollout)."""
    return {name: np.repeat(value, times, axis=0) for name, value in params.items()}


INPUTS = ":inputs"
BIAS = ":bias"
"""Suffixes of a weight array's two parts in prepared parameters
(:meth:`PolicyFamily.prepare`)."""


def linear_scores(params: Params, key: str, obs: np.ndarray) -> np.ndarray:
    """Scores ``[s; 1] @ W`` of weights ``params[key]``: (n x (d+1) x m), obs (n x d).

    Returns (n x m). Row i depends only on row i of each input, computed the same way
    for any n, so results do not depend on how policies are batched. Prepared
    parameters (the weights split into inputs and bias) give the same floats.
    """
    x = np.asarray(obs, dtype=np.float64)
    inputs = params.get(key + INPUTS)
    if inputs is None:
        weights = params[key]
        inputs, bias = weights[:, :-1, :], weights[:, -1, :]
    else:
        bias = params[key + BIAS]
    # A stack of (1 x d) @ (d x m) products: each row on its own, whatever n is.
    scores = np.matmul(x[:, None, :], inputs)[:, 0, :]
    scores += bias
    return scores


class Linear(PolicyFamily):
    """``argmax(W . [s; 1])`` with every weight drawn from U[-1, 1].

    Args:
        bias: scale of the bias row (its U[-1, 1] draws are multiplied by it; the
            other rows are unchanged, so policy k stays policy k).
    """

    name = "linear"
    input_key = "W"
    weight_keys = ("W",)
    OPTIONS: ClassVar[dict[str, Any]] = {"bias": 1.0}

    def __init__(self, bias: float = 1.0) -> None:
        self.bias = float(bias)

    def options(self) -> dict[str, Any]:
        """The bias scale, when it is not 1."""
        return {} if self.bias == 1.0 else {"bias": self.bias}

    def _draw(self, rng: np.random.Generator, n_inputs: int, n_actions: int) -> Params:
        w = rng.uniform(-1.0, 1.0, size=(n_inputs + 1, n_actions))
        w[-1] *= self.bias
        return {"W": w}

    def act(self, params: Params, obs: np.ndarray, rng: Any = None) -> np.ndarray:
        """Return the action with the highest linear score (the first on a tie)."""
        return np.argmax(linear_scores(params, "W", obs), axis=1)


class Sign(PolicyFamily):
    """Two linear functions of ``[s; 1]``, weights U[-1, 1]; their signs pick 1 of 4.

    The action is ``2 * (f1 > 0) + (f2 > 0)``: sign patterns ``(-, -)``, ``(-, +)``,
    ``(+, -)``, ``(+, +)`` give actions 0, 1, 2, 3. Opposite patterns give actions that
    sum to 3; an environment whose opposite moves also sum to 3 (the grid world) lets
    these two half-plane tests express "move toward the goal".
    """

    name = "sign"
    input_key = "W"
    weight_keys = ("W",)

    def check(self, n_actions: int) -> None:
        """The sign family needs exactly four actions."""
        if n_actions != 4:
            raise ProblemError(
                f"sign policies choose among exactly 4 actions; the env has {n_actions}"
            )

    def _draw(self, rng: np.random.Generator, n_inputs: int, n_actions: int) -> Params:
        return {"W": rng.uniform(-1.0, 1.0, size=(n_inputs + 1, 2))}

    def act(self, params: Params, obs: np.ndarray, rng: Any = None) -> np.ndarray:
        """Return ``2 * (f1 > 0) + (f2 > 0)``."""
        f = linear_scores(params, "W", obs)
        return 2 * (f[:, 0] > 0).astype(np.int64) + (f[:, 1] > 0).astype(np.int64)


class MLP(PolicyFamily):
    """A two-layer perceptron ``argmax(W2 . [tanh(W1 . [s; 1]); 1])``, weights U[-1, 1].

    Args:
        hidden: width of the hidden layer.
    """

    name = "mlp"
    input_key = "W1"
    weight_keys = ("W1", "W2")
    OPTIONS: ClassVar[dict[str, Any]] = {"hidden": 16}

    def __init__(self, hidden: int = 16) -> None:
        if int(hidden) < 1:
            raise ProblemError(f"mlp hidden width must be at least 1, got {hidden}")
        self.hidden = int(hidden)

    def options(self) -> dict[str, Any]:
        """The hidden width."""
        return {"hidden": self.hidden}

    def _draw(self, rng: np.random.Generator, n_inputs: int, n_actions: int) -> Params:
        return {
            "W1": rng.uniform(-1.0, 1.0, size=(n_inputs + 1, self.hidden)),
            "W2": rng.uniform(-1.0, 1.0, size=(self.hidden + 1, n_actions)),
        }

    def act(self, params: Params, obs: np.ndarray, rng: Any = None) -> np.ndarray:
        """Return the action with the highest output of the network."""
        hidden = linear_scores(params, "W1", obs)
        np.tanh(hidden, out=hidden)
        return np.argmax(linear_scores(params, "W2", hidden), axis=1)


class Softmax(Linear):
    """Linear scores ``W . [s; 1]`` (the weights of ``linear``), actions sampled.

    The action is drawn from ``softmax(scores / temperature)``; the random numbers come
    from the generator the caller passes (seeded per policy and rollout, drawn step by
    step), so an episode replays exactly.

    Args:
        temperature: divides the scores; large values approach uniform choice, small
            ones the argmax of ``linear``.
        bias: scale of the bias row, as for ``linear``.
    """

    name = "softmax"
    stochastic = True
    OPTIONS: ClassVar[dict[str, Any]] = {"temperature": 1.0, "bias": 1.0}

    def __init__(self, temperature: float = 1.0, bias: float = 1.0) -> None:
        super().__init__(bias)
        if not float(temperature) > 0.0:
            raise ProblemError(
                f"softmax temperature must be positive, got {temperature}"
            )
        self.temperature = float(temperature)

    def options(self) -> dict[str, Any]:
        """The temperature (and the bias scale when it is not 1)."""
        return {"temperature": self.temperature, **super().options()}

    def act(self, params: Params, obs: np.ndarray, rng: Any = None) -> np.ndarray:
        """Sample one action per row from the softmax of the scaled scores.

        ``rng`` is one generator (rows draw from it in order) or a sequence of
        generators, one per row (each episode its own stream, so an episode's
        actions do not depend on which others share its batch).
        """
        if rng is None:
            raise ProblemError("softmax policies need a random generator to act")
        z = linear_scores(params, "W", obs) / self.temperature
        z -= z.max(axis=1, keepdims=True)
        p = np.exp(z)
        p /= p.sum(axis=1, keepdims=True)
        if isinstance(rng, np.random.Generator):
            u = rng.random(len(p))[:, None]
        else:
            u = np.array([g.random() for g in rng])[:, None]
        return np.minimum((np.cumsum(p, axis=1) < u).sum(axis=1), p.shape[1] - 1)


POLICY_FAMILIES: dict[str, type[PolicyFamily]] = {
    family.name: family for family in (Linear, Sign, MLP, Softmax)
}
"""The policy families known by name. A new family is one :class:`PolicyFamily`
subclass added here: its :attr:`~PolicyFamily.OPTIONS` become every problem's
options."""


def family_options() -> dict[str, Any]:
    """Every family's options with their defaults (one default per name)."""
    merged: dict[str, Any] = {}
    for family in POLICY_FAMILIES.values():
        for key, default in family.OPTIONS.items():
            if merged.setdefault(key, default) != default:
                raise ProblemError(
                    f"policy option {key!r} has two defaults: {merged[key]!r} and "
                    f"{default!r} ({family.name})"
                )
    return merged


def options_of(family: str, values: Mapping[str, Any]) -> dict[str, Any]:
    """Of ``values``, those that family ``family`` takes (others are not its)."""
    cls = POLICY_FAMILIES.get(family)
    if cls is None:
        return {}
    return {k: values[k] for k in cls.OPTIONS if k in values}


def make_policy(spec: str | PolicyFamily, **options: Any) -> PolicyFamily:
    """Return a policy family from its name (with options) or as given.

    Raises:
        UnknownNameError: an unknown family name (the message lists the valid ones).
    """
    if isinstance(spec, PolicyFamily):
        if options:
            raise ProblemError("options can only be given with a policy family's name")
        return spec
    try:
        family = POLICY_FAMILIES[spec]
    except KeyError:
        raise UnknownNameError(
            unknown("policy family", spec, sorted(POLICY_FAMILIES))
        ) from None
    try:
        return family(**options)
    except TypeError as error:
        raise ProblemError(f"bad options for {spec} policies: {error}") from None
