"""What a validity study is asked to do, said once: :class:`StudySettings`.

``tscobs validate`` builds one from its command line and checks it there, before any
file is written; a library caller builds one by hand.
:func:`~tscobs.validity.run_study`, :func:`~tscobs.validity.prepare_study` and the
functions below them take it whole.
Where the study's work runs (an executor, a result store, a progress bar) changes no
number, so it travels apart, as a :class:`StudyExecution`.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import KW_ONLY, dataclass
from typing import TYPE_CHECKING, Any

from tscobs.direction import HIGHER_IS_BETTER, Direction
from tscobs.errors import SettingsError, UnknownNameError
from tscobs.features import Mask
from tscobs.validity.registry import FINALISTS, ONESHOT

if TYPE_CHECKING:
    from tscobs.train.settings import ProblemRecord

__all__ = ["Family", "OneshotScorer", "StudyExecution", "StudyRuns", "StudySettings"]


@dataclass(frozen=True)
class Family:
    """A random-policy family to score masks with: its problem and budget.

    Attributes:
        label: how the scorer is named, e.g. ``softmax T=50, 500 x 1``.
        problem: the problem with that family's options.
        n_policies: policies per mask.
        n_rollouts: rollouts per policy.
        tail: the tail fraction.
    """

    label: str
    problem: Any
    n_policies: int
    n_rollouts: int
    tail: float

    @property
    def budget(self) -> int:
        """Episodes per mask scored: policies x rollouts (a cut one counts whole)."""
        return self.n_policies * self.n_rollouts


@dataclass(frozen=True)
class OneshotScorer:
    """A one-training scorer: one mask-conditioned training scores every mask.

    Attributes:
        episodes: E, the shared training's episodes.
        eval_episodes: K, the greedy episodes that score each mask.
        finalists: M, the best masks that successive halving then chooses among,
            replayed on the study's runs (0: no halving).
    """

    episodes: int
    eval_episodes: int = 1
    finalists: int = 0

    @classmethod
    def parse(cls, text: str) -> OneshotScorer:
        """From ``validate --oneshot``'s ``E``, ``E:K`` or ``E:K:M``.

        Raises:
            SettingsError: not one to three whole numbers of at least 1.
        """
        try:
            values = [int(p) for p in text.split(":")]
        except ValueError:
            values = []
        if len(values) not in (1, 2, 3) or min(values, default=0) < 1:
            raise SettingsError(
                f"--oneshot {text!r}: give E, E:K or E:K:M, whole numbers of at least "
                "1 (E training episodes, K evaluation episodes per mask, M finalists "
                "halved), e.g. 200:1 or 200:1:4"
            )
        return cls(*values)

    @classmethod
    def of(cls, spec: OneshotScorer | Sequence[int]) -> OneshotScorer:
        """``spec`` itself, or from a tuple (E, K[, M]) as the library once took."""
        return spec if isinstance(spec, OneshotScorer) else cls(*spec)

    def name(self, algo: str) -> str:
        """The scorer's name for ``algo``: ``oneshot[dqn, E=200, k=1]``."""
        return ONESHOT.name(
            learner=algo, episodes=self.episodes, eval=self.eval_episodes
        )

    def halving_name(self, algo: str) -> str:
        """The name of its finalists' halving: ``... + halving of 3``."""
        return FINALISTS.name(
            learner=algo,
            episodes=self.episodes,
            eval=self.eval_episodes,
            finalists=self.finalists,
        )


@dataclass(frozen=True)
class StudyRuns:
    """A study's training runs: which, where, how long, and what they record.

    One run folder per (learner, mask) under ``root``
    (:func:`tscobs.validity.run_dir`), each trained over ``seeds``.

    Attributes:
        masks: the masks of the study.
        algos: the learners.
        root: the study folder.
        seeds: the training seeds per mask and learner.
        episodes: the training episodes per seed.
        problem_name: the name recorded in the run directories' settings.
        options: the problem options recorded there.
        workers: seeds trained at once.
    """

    masks: Sequence[Mask]
    algos: Sequence[str]
    root: str | os.PathLike[str]
    _: KW_ONLY
    seeds: Sequence[int]
    episodes: int
    problem_name: str | None = None
    options: Mapping[str, Any] | None = None
    workers: int = 1

    def __post_init__(self) -> None:
        # Tuples: a generator or a range is read once, here, and the object stays
        # immutable.
        for name in ("masks", "algos", "seeds"):
            object.__setattr__(self, name, tuple(getattr(self, name)))

    @property
    def training_episodes(self) -> int:
        """The episodes of training every mask, per learner."""
        return len(self.masks) * len(self.seeds) * self.episodes

    @property
    def record(self) -> ProblemRecord:
        """What the run folders record of the problem: its name and options."""
        from tscobs.train.settings import ProblemRecord

        return ProblemRecord(self.problem_name, self.options or {})


@dataclass(frozen=True, kw_only=True)
class StudySettings(StudyRuns):
    """A whole validity study: its runs, the truth read from them, every scorer.

    Attributes:
        last: episodes at the end of training that the truth averages.
        metric: ``return``, or for traffic ``waiting_time`` or ``delay``.
        families: random-policy families to score with (their evaluations come from
            the store where it holds them).
        relevance_episodes: uniform-random episodes of the relevance scorer (0: none).
        short: the k of the short-training scorers (k <= episodes).
        seed: the scorers' experiment seed.
        train: train what is missing first; off, only finished seeds count.
        cut: cut the random policies' hopeless episodes (for problems whose rewards
            are never positive). Their tails are exact under cutting but their
            means are not, so the families' ``mean[...]`` scorers are left out.
        transfer: other studies of the same feature groups, name -> study folder:
            each gives the scorer ``trained[LEARNER, NAME]``, the same learner's
            trained values there (free: already paid for), and with two or more,
            ``trained[LEARNER, NAME+NAME]``, the mean of their ranks
            (:func:`tscobs.validity.transfer.transfer_scores`).
        oneshot: per learner, the scorer ``oneshot[LEARNER, E=.., k=..]``
            (:class:`OneshotScorer`; a tuple (E, K[, M]) is read as one), in
            ``root/oneshot/LEARNER-E``; its cost is E plus K per mask. With
            finalists, also the choice of successive halving among them.
        batch_size: policies per rollout task (does not change the numbers; a
            smaller one loses less to a stop).

    Raises:
        UnknownNameError: a metric with no direction.
        SettingsError: ``last`` not in [1, episodes].
    """

    last: int
    metric: str
    families: Sequence[Family] = ()
    relevance_episodes: int = 100
    short: Sequence[int] = (5, 10, 20)
    seed: int = 0
    train: bool = True
    cut: bool = False
    transfer: Mapping[str, str | os.PathLike[str]] | None = None
    oneshot: Sequence[OneshotScorer] = ()
    batch_size: int | None = None

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.metric not in HIGHER_IS_BETTER:
            raise UnknownNameError(
                f"unknown metric {self.metric!r}; valid: {', '.join(HIGHER_IS_BETTER)}"
            )
        if not 1 <= self.last <= self.episodes:
            raise SettingsError(
                f"last must be in [1, {self.episodes}], got {self.last}"
            )
        object.__setattr__(self, "families", tuple(self.families))
        object.__setattr__(self, "short", tuple(self.short))
        oneshot = tuple(OneshotScorer.of(s) for s in self.oneshot)
        object.__setattr__(self, "oneshot", oneshot)

    @property
    def direction(self) -> Direction:
        """Whether the metric is better high or low."""
        return Direction.of(self.metric)

    @property
    def studies(self) -> Mapping[str, str | os.PathLike[str]]:
        """The transfer studies, name -> folder (none: empty)."""
        return self.transfer or {}


@dataclass(frozen=True)
class StudyExecution:
    """Where a study's rollouts run, where they are kept, and who hears of its work.

    None of it changes a number; these are live objects that their caller opens and
    closes, so they travel beside the :class:`StudySettings`, not in them.

    Attributes:
        executor: where the random-policy rollouts (and the one-training scorer's
            evaluations) run; ``stored`` or a :class:`tscobs.executors.StoredOnly`
            replays the store.
        store: the result store that keeps the rollouts.
        progress: called with the random-policy rollouts finished.
        on_run: called with (learner, mask) before each training run.
    """

    executor: Any = None
    store: Any = None
    progress: Any = None
    on_run: Callable[[str, Mask], None] | None = None

    @property
    def replays(self) -> bool:
        """Whether the executor only replays the store (``--executor stored``)."""
        from tscobs.executors import StoredOnly

        return bool(self.executor == "stored") or isinstance(self.executor, StoredOnly)
