"""Double DQN for independent agents (RESCO's IDQN), in torch on the CPU.

Each agent has its own Q-network, target network and replay buffer; all agents act and
learn at every step. The networks of all agents are one :class:`StackedMLP`, so a step
costs one batched pass, not one per agent (:mod:`tscobs.train.nets` explains why this
trains each agent exactly as its own network and optimiser would).

Defaults follow RESCO's IDQN (pfrl's DQN as RESCO configures it): Adam with learning
rate 1e-3, a replay buffer of 10,000 transitions per agent, minibatches of 32, discount
0.99, the target network copied every 500 steps, epsilon decaying linearly from 1 to 0
over the first 80% of the episodes. Two choices differ from RESCO, and why:

* RESCO's Q-network starts with a 2x2 convolution over its (lanes x 5 features) state.
  A mask changes the features per lane, down to one, where a 2x2 kernel no longer fits,
  so here it is an MLP (64, 64) over the flattened observation, for every mask alike.
* Epsilon is set once per episode (it falls in equal steps from episode to episode),
  because episode lengths of Gymnasium envs are not known in advance.

The loss is the Huber loss (pfrl's default), averaged over the minibatch.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import torch
from torch.nn import functional as F  # noqa: N812

from tscobs.train.nets import StackedMLP, check_settings

__all__ = ["DQN", "DQNSettings"]


@dataclass(frozen=True)
class DQNSettings:
    """DQN's settings (defaults: RESCO's IDQN)."""

    lr: float = 1e-3
    """Adam's learning rate."""
    buffer_size: int = 10_000
    """Transitions kept per agent (the oldest are overwritten)."""
    batch_size: int = 32
    """Transitions per agent in one update."""
    gamma: float = 0.99
    """Discount factor."""
    target_update: int = 500
    """Steps between copies of the Q-network into the target network."""
    epsilon_start: float = 1.0
    """Exploration rate of the first episode."""
    epsilon_end: float = 0.0
    """Exploration rate once the decay is over."""
    epsilon_fraction: float = 0.8
    """Fraction of the episodes over which epsilon decays linearly."""
    learning_starts: int = 32
    """Transitions stored before the first update (one minibatch)."""
    update_every: int = 1
    """Steps between updates."""
    hidden: tuple[int, ...] = (64, 64)
    """Hidden layer widths of the Q-network."""
    double: bool = True
    """Double DQN: the online network picks the next action, the target rates it."""

    def __post_init__(self) -> None:
        """Refuse settings that cannot work, naming the setting."""
        checks = {
            "lr": self.lr > 0,
            "buffer_size": self.buffer_size >= self.batch_size,
            "batch_size": self.batch_size >= 1,
            "gamma": 0.0 <= self.gamma <= 1.0,
            "target_update": self.target_update >= 1,
            "epsilon_start": 0.0 <= self.epsilon_start <= 1.0,
            "epsilon_end": 0.0 <= self.epsilon_end <= 1.0,
            "epsilon_fraction": 0.0 < self.epsilon_fraction <= 1.0,
            "learning_starts": self.learning_starts >= self.batch_size,
            "update_every": self.update_every >= 1,
            "hidden": all(h >= 1 for h in self.hidden),
        }
        check_settings("DQN", self, checks)


class DQN:
    """Independent double-DQN learners, one per agent.

    Args:
        n_inputs: each agent's observation size.
        n_actions: each agent's number of actions.
        settings: the algorithm's settings.
        episodes: the planned number of episodes (for the epsilon schedule).
        rng: exploration and minibatch sampling.
        generator: the networks' initial weights.
    """

    def __init__(
        self,
        n_inputs: list[int],
        n_actions: list[int],
        settings: DQNSettings,
        episodes: int,
        rng: np.random.Generator,
        generator: torch.Generator,
    ) -> None:
        self.settings = s = settings
        self.n_agents = len(n_inputs)
        self.n_actions = np.asarray(n_actions, dtype=np.int64)
        self.width = max(n_inputs)
        self.episodes = int(episodes)
        self.rng = rng
        self.q = StackedMLP(n_inputs, n_actions, s.hidden, "relu", generator=generator)
        self.target = StackedMLP(n_inputs, n_actions, s.hidden, "relu")
        self.target.load_state_dict(self.q.state_dict())
        self.optimizer = torch.optim.Adam(self.q.parameters(), lr=s.lr)
        a, n = self.n_agents, s.buffer_size
        self.obs = np.zeros((a, n, self.width), dtype=np.float32)
        self.next_obs = np.zeros((a, n, self.width), dtype=np.float32)
        self.actions = np.zeros((a, n), dtype=np.int64)
        self.rewards = np.zeros((a, n), dtype=np.float32)
        self.terminal = np.zeros(n, dtype=np.float32)
        self.size = 0
        self.cursor = 0
        self.steps = 0
        self.epsilon = s.epsilon_start
        self._invalid = ~self.q.valid
        self._losses: list[float] = []

    # -- acting ------------------------------------------------------------------

    def start_episode(self, episode: int) -> None:
        """Set epsilon for episode ``episode`` (0-based)."""
        s = self.settings
        span = s.epsilon_fraction * self.episodes
        progress = min(1.0, episode / span) if span > 0 else 1.0
        self.epsilon = s.epsilon_start + (s.epsilon_end - s.epsilon_start) * progress
        self._losses = []

    def greedy(self, obs: np.ndarray) -> np.ndarray:
        """The greedy action of each agent: obs (A x width) -> (A,)."""
        with torch.no_grad():
            q = self.q(torch.from_numpy(obs).unsqueeze(1)).squeeze(1)
            q = q.masked_fill(self._invalid, -torch.inf)
            return q.argmax(dim=1).numpy()

    def act(self, obs: np.ndarray) -> np.ndarray:
        """Epsilon-greedy actions, each agent exploring on its own: (A,)."""
        explore = self.rng.random(self.n_agents) < self.epsilon
        random_actions = (self.rng.random(self.n_agents) * self.n_actions).astype(
            np.int64
        )
        if explore.all():
            return random_actions
        return np.where(explore, random_actions, self.greedy(obs))

    # -- learning ----------------------------------------------------------------

    def observe(
        self,
        obs: np.ndarray,
        actions: np.ndarray,
        rewards: np.ndarray,
        next_obs: np.ndarray,
        terminal: bool,
        done: bool = False,
    ) -> None:
        """Store one transition of every agent and update when it is time.

        ``terminal`` stops bootstrapping from ``next_obs``; ``done`` (the episode is
        over) needs no handling in a replay buffer.
        """
        s = self.settings
        i = self.cursor
        self.obs[:, i] = obs
        self.actions[:, i] = actions
        self.rewards[:, i] = rewards
        self.next_obs[:, i] = next_obs
        self.terminal[i] = float(terminal)
        self.cursor = (i + 1) % s.buffer_size
        self.size = min(self.size + 1, s.buffer_size)
        self.steps += 1
        if self.size >= s.learning_starts and self.steps % s.update_every == 0:
            self._losses.append(self._update())
        if self.steps % s.target_update == 0:
            self.target.load_state_dict(self.q.state_dict())

    def _update(self) -> float:
        s = self.settings
        idx = self.rng.integers(0, self.size, size=(self.n_agents, s.batch_size))
        rows = np.arange(self.n_agents)[:, None]
        obs = torch.from_numpy(self.obs[rows, idx])
        next_obs = torch.from_numpy(self.next_obs[rows, idx])
        actions = torch.from_numpy(self.actions[rows, idx])
        rewards = torch.from_numpy(self.rewards[rows, idx])
        alive = torch.from_numpy(1.0 - self.terminal[idx])
        invalid = self._invalid.unsqueeze(1)
        with torch.no_grad():
            next_target = self.target(next_obs)
            if s.double:
                chosen = self.q(next_obs).masked_fill(invalid, -torch.inf).argmax(2)
                next_value = next_target.gather(2, chosen.unsqueeze(2)).squeeze(2)
            else:
                next_value = next_target.masked_fill(invalid, -torch.inf).amax(2)
            target = rewards + s.gamma * alive * next_value
        q = self.q(obs).gather(2, actions.unsqueeze(2)).squeeze(2)
        # Mean over each agent's minibatch, summed over agents: agent i's gradient is
        # that of its own loss.
        loss = F.smooth_l1_loss(q, target, reduction="none").mean(1).sum()
        self.optimizer.zero_grad(set_to_none=True)
        loss.backward()  # type: ignore[no-untyped-call]
        self.optimizer.step()
        return loss.item() / self.n_agents

    def episode_stats(self) -> dict[str, float]:
        """This episode's epsilon and mean loss (NaN before learning starts)."""
        loss = float(np.mean(self._losses)) if self._losses else float("nan")
        return {"epsilon": self.epsilon, "loss": loss}

    # -- checkpoints -------------------------------------------------------------

    def state(self) -> dict[str, Any]:
        """Everything needed to go on exactly where this learner is."""
        return {
            "q": self.q.state_dict(),
            "target": self.target.state_dict(),
            "optimizer": self.optimizer.state_dict(),
            "buffer": {
                "obs": self.obs,
                "next_obs": self.next_obs,
                "actions": self.actions,
                "rewards": self.rewards,
                "terminal": self.terminal,
            },
            "size": self.size,
            "cursor": self.cursor,
            "steps": self.steps,
            "rng": self.rng.bit_generator.state,
        }

    def load(self, state: dict[str, Any]) -> None:
        """Restore a :meth:`state`."""
        self.q.load_state_dict(state["q"])
        self.target.load_state_dict(state["target"])
        self.optimizer.load_state_dict(state["optimizer"])
        for name, value in state["buffer"].items():
            setattr(self, name, np.asarray(value))
        self.size = int(state["size"])
        self.cursor = int(state["cursor"])
        self.steps = int(state["steps"])
        self.rng.bit_generator.state = state["rng"]

    def policy_state(self) -> dict[str, Any]:
        """The trained Q-network alone (for a final model file)."""
        return {"q": self.q.state_dict()}

    def load_policy(self, state: dict[str, Any]) -> None:
        """Restore a :meth:`policy_state`: enough to act greedily, not to train on."""
        self.q.load_state_dict(state["q"])
        self.target.load_state_dict(state["q"])
