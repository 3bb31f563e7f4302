"""Scoring masks without training them, and judging a scorer against the truth."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from tscobs.direction import Direction
from tscobs.errors import SettingsError
from tscobs.features import Mask
from tscobs.validity.runs import Truth

__all__ = [
    "Judging",
    "Scored",
    "ScorerReport",
    "greedy_climb",
    "judge",
    "observed_indices",
    "relevance",
    "uniform_rollouts",
]


# -- a relevance scorer from uniform-random rollouts -----------------------------------


def uniform_rollouts(
    problem: Any, episodes: int, seed: int = 0
) -> list[tuple[np.ndarray, np.ndarray]]:
    """Rollouts under uniform-random actions with every group observed.

    Returns:
        Per agent, (observations (steps x inputs), return-to-go (steps,)): each
        step's observation and the agent's undiscounted sum of rewards from that step
        to the episode's end, over all episodes.
    """
    from tscobs import seeding
    from tscobs.train.envs import training_env

    env = training_env(problem, problem.space.all())
    rng = seeding.rng(seed, 0x5E1E, 0)
    per_agent: list[tuple[list[np.ndarray], list[np.ndarray]]] = [
        ([], []) for _ in env.agents
    ]
    try:
        for episode in range(episodes):
            obs = env.reset(int(seeding.env_seeds(seed, [episode], [0])[0, 0]))
            seen: list[list[np.ndarray]] = [[] for _ in env.agents]
            rewards: list[list[float]] = [[] for _ in env.agents]
            while True:
                actions = [int(rng.integers(n)) for n in env.n_actions]
                step = env.step(actions)
                for i in range(len(env.agents)):
                    seen[i].append(obs[i])
                    rewards[i].append(step.rewards[i])
                obs = step.obs
                if step.done:
                    break
            for i, (x, r) in enumerate(zip(seen, rewards, strict=True)):
                per_agent[i][0].append(np.asarray(x, dtype=np.float64))
                per_agent[i][1].append(np.cumsum(np.asarray(r)[::-1])[::-1])
    finally:
        env.close()
    return [(np.concatenate(xs), np.concatenate(ys)) for xs, ys in per_agent]


def observed_indices(problem: Any, mask: Mask) -> list[np.ndarray]:
    """Per agent, the indices of ``mask``'s entries in the full observation."""
    from tscobs.problems.gym import GymProblem

    if isinstance(problem, GymProblem):
        return [np.asarray(problem.observed(mask), dtype=np.intp)]
    return [problem._observed(a, mask) for a in problem.agents()]


def relevance(
    data: Sequence[tuple[np.ndarray, np.ndarray]],
    columns: Sequence[np.ndarray],
    folds: int = 2,
) -> float:
    """Gaussian mutual information between features and return-to-go.

    ``I = -log(1 - R^2) / 2`` with R^2 that of a ridge regression of the
    return-to-go on the chosen columns and their squares, measured out of sample
    (``folds``-fold, in contiguous blocks, so episodes stay together), averaged over
    agents. A column
    that carries nothing lowers the held-out R^2 instead of raising it, so larger
    masks are not favoured for their size. 0 for no columns.
    """
    scores = []
    for (x, y), keep in zip(data, columns, strict=True):
        if len(keep) == 0:
            scores.append(0.0)
            continue
        raw = x[:, keep]
        scale = raw.std(axis=0)
        raw = (raw - raw.mean(axis=0)) / np.where(scale > 0, scale, 1)
        # Each feature and its square: a distance to a goal or a queue's size
        # matters through its magnitude, which a linear term alone cannot see.
        features = np.column_stack([raw, raw**2 - 1.0])
        blocks = np.array_split(np.arange(len(y)), folds)
        residual = total = 0.0
        for i, test in enumerate(blocks):
            train = np.concatenate([b for j, b in enumerate(blocks) if j != i])
            a = np.column_stack([features[train], np.ones(len(train))])
            lam = 1e-3 * len(train)
            beta = np.linalg.solve(a.T @ a + lam * np.eye(a.shape[1]), a.T @ y[train])
            fit = np.column_stack([features[test], np.ones(len(test))]) @ beta
            residual += float(np.sum((y[test] - fit) ** 2))
            total += float(np.sum((y[test] - y[train].mean()) ** 2))
        r2 = max(0.0, 1.0 - residual / total) if total > 0 else 0.0
        scores.append(-0.5 * math.log(max(1e-12, 1.0 - r2)))
    return float(np.mean(scores))


# -- judging a scorer ------------------------------------------------------------------


@dataclass(frozen=True)
class ScorerReport:
    """How well one scorer predicts the trained ranking.

    Attributes:
        name: the scorer.
        spearman: rank correlation of score with trained performance (oriented so
            that 1 is a perfect prediction), and its bootstrap interval.
        kendall: the same with Kendall's tau.
        top: the mask the scorer ranks first.
        regret: how much worse the top mask trained than the best trained mask, in
            the metric's units (>= 0), and as a share of the best.
        climb: the mask a greedy climb on the scores returns from the full space
            (``None`` if the full space has no score, e.g. short training in a
            study that has not trained it yet).
        climb_rank: its rank among the trained masks (1 = best; tied masks share
            the best rank of their tie), ``None`` if it is not trained.
        episodes: the scorer's cost in episodes.
        cost_ratio: ``episodes`` over the episodes of training every mask.
    """

    name: str
    n_masks: int
    spearman: tuple[float, float, float]
    kendall: tuple[float, float, float]
    top: Mask
    regret: float
    regret_share: float
    climb: Mask | None
    climb_rank: int | None
    episodes: int
    cost_ratio: float

    def to_dict(self) -> dict[str, Any]:
        """A JSON-able dict."""
        return {
            "scorer": self.name,
            "n_masks": self.n_masks,
            "spearman": list(self.spearman),
            "kendall": list(self.kendall),
            "top": self.top.bitstring,
            "regret": self.regret,
            "regret_share": self.regret_share,
            "climb": self.climb.bitstring if self.climb is not None else None,
            "climb_rank": self.climb_rank,
            "episodes": self.episodes,
            "cost_ratio": self.cost_ratio,
        }


def greedy_climb(scores: Mapping[Mask, float], start: Mask) -> Mask | None:
    """Hill Climbing on point scores: move to the best better neighbour, else stop.

    Neighbours without a score are skipped; ties go to the lower bit string. Returns
    ``None`` when ``start`` itself has no score (the climb cannot start).
    """
    if start not in scores:
        return None
    current = start
    while True:
        options = [n for n in current.neighbours() if n in scores]
        best = min(options, key=lambda m: (-scores[m], m.bitstring), default=None)
        if best is None or scores[best] <= scores[current]:
            return current
        current = best


def competition_rank(mask: Mask, truth: Mapping[Mask, Truth], sign: float) -> int:
    """The rank of ``mask`` among the trained masks, 1 = best.

    A tie shares its best rank: 1 + the number of masks that trained strictly better.
    """
    value = sign * truth[mask].mean
    return 1 + sum(1 for m in truth if sign * truth[m].mean > value)


@dataclass(frozen=True)
class Scored:
    """One scorer's answer on a study, as it is judged.

    Attributes:
        name: the scorer.
        scores: mask -> score (higher = predicted better).
        episodes: what the scores cost, in episodes.
        climb: the mask the scorer's own search returned (``None``: a
            :func:`greedy_climb` from the full space on the scores).
    """

    name: str
    scores: Mapping[Mask, float]
    episodes: int
    climb: Mask | None = None


@dataclass(frozen=True)
class Judging:
    """How scorers are judged against a learner's truth.

    Attributes:
        direction: whether the metric is better high or low.
        training_episodes: the episodes of training every mask (a cost's measure).
        n_bootstrap: bootstrap resamples of the intervals.
        seed: the bootstrap's seed.
    """

    direction: Direction
    training_episodes: int
    n_bootstrap: int = 2000
    seed: int = 0


def judge(
    scored: Scored, truth: Mapping[Mask, Truth], judging: Judging
) -> ScorerReport:
    """Compare a scorer (higher score = predicted better) with the trained truth.

    Only masks with both a score and a trained value count. Bootstrap intervals
    resample masks and, within each mask, its seeds.

    Raises:
        SettingsError: fewer than 3 masks have both.
    """
    scores = scored.scores
    masks = sorted((m for m in scores if m in truth), key=lambda m: m.bitstring)
    if len(masks) < 3:
        raise SettingsError(
            f"scorer {scored.name}: only {len(masks)} masks have both a score and a "
            "trained value; the correlation needs at least 3"
        )
    sign = judging.direction.sign
    score = np.array([scores[m] for m in masks])
    rho, tau = _correlations(score, np.array([sign * truth[m].mean for m in masks]))
    low, high = _bootstrap(score, [truth[m] for m in masks], judging)
    top, regret, share = _regret(scores, masks, truth, sign)
    returned = (
        scored.climb
        if scored.climb is not None
        else greedy_climb(scores, masks[-1].space.all())
    )
    rank = (
        competition_rank(returned, truth, sign)
        if returned is not None and returned in truth
        else None
    )
    training = judging.training_episodes
    return ScorerReport(
        name=scored.name,
        n_masks=len(masks),
        spearman=(rho, float(low[0]), float(high[0])),
        kendall=(tau, float(low[1]), float(high[1])),
        top=top,
        regret=float(regret),
        regret_share=share,
        climb=returned,
        climb_rank=rank,
        episodes=int(scored.episodes),
        cost_ratio=float(scored.episodes / training) if training else math.nan,
    )


def _correlations(
    s: np.ndarray, g: np.ndarray, constant: float = 0.0
) -> tuple[float, float]:
    """Spearman's and Kendall's correlation of scores ``s`` with goodness ``g``.

    A constant side has no ranking: ``constant`` for the point estimate (0, no
    information), NaN for a bootstrap resample, so that the interval skips it
    instead of being pulled towards 0.
    """
    from scipy import stats as sps

    if np.ptp(s) == 0 or np.ptp(g) == 0:
        return constant, constant
    return (
        float(sps.spearmanr(s, g).statistic),
        float(sps.kendalltau(s, g).statistic),
    )


def _bootstrap(
    score: np.ndarray, truths: Sequence[Truth], judging: Judging
) -> tuple[np.ndarray, np.ndarray]:
    """The 95 % bootstrap intervals of both correlations: (lows, highs).

    Each resample draws masks, and within each mask its seeds. A column with no
    ranked resample at all (every trained value the same) has no interval (NaN).
    """
    sign = judging.direction.sign
    rng = np.random.default_rng(judging.seed)
    n = len(truths)
    boot = np.empty((judging.n_bootstrap, 2))
    for b in range(judging.n_bootstrap):
        pick = rng.integers(0, n, n)
        g = np.array(
            [
                sign
                * float(np.mean(rng.choice(truths[i].values, len(truths[i].values))))
                for i in pick
            ]
        )
        boot[b] = _correlations(score[pick], g, math.nan)
    low, high = np.full(2, math.nan), np.full(2, math.nan)
    for j in range(2):
        if not np.isnan(boot[:, j]).all():
            low[j], high[j] = np.nanquantile(boot[:, j], [0.025, 0.975])
    return low, high


def _regret(
    scores: Mapping[Mask, float],
    masks: Sequence[Mask],
    truth: Mapping[Mask, Truth],
    sign: float,
) -> tuple[Mask, float, float]:
    """The scorer's top mask, how much worse it trained than the best, and the share.

    Ties in score go to the lower bit string; the share is NaN where the best
    trained value is 0.
    """
    by_truth = sorted(masks, key=lambda m: (-sign * truth[m].mean, m.bitstring))
    top = max(masks, key=lambda m: (scores[m], [-int(c) for c in m.bitstring]))
    best_value = sign * truth[by_truth[0]].mean
    regret = best_value - sign * truth[top].mean
    share = float(regret / abs(best_value)) if best_value else math.nan
    return top, float(regret), share
