"""PPO for independent agents (RESCO's IPPO), in torch on the CPU.

Each agent has its own policy and value networks (one :class:`StackedMLP` each for all
agents, see :mod:`tscobs.train.nets`), collects its own rollouts and is updated with
the clipped surrogate objective and generalised advantage estimation (GAE).

Defaults follow RESCO's IPPO (pfrl's PPO as RESCO configures it): Adam with learning
rate 2.5e-4, clip 0.1, an update every 1024 steps, minibatches of 256, 4 epochs,
entropy coefficient 0.001; discount 0.99, GAE lambda 0.95, value-loss coefficient 1 and
advantages standardised per update, as pfrl does by default. The networks are MLPs
(64, 64, tanh), the policy's last layer starting small so that the first policy is
close to uniform. Episodes cut by a time limit (the traffic env's end) bootstrap from
the value of their last observation.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import torch

from tscobs.train.nets import StackedMLP, check_settings

__all__ = ["PPO", "PPOSettings"]


@dataclass(frozen=True)
class PPOSettings:
    """PPO's settings (defaults: RESCO's IPPO)."""

    lr: float = 2.5e-4
    """Adam's learning rate."""
    clip: float = 0.1
    """Clipping range of the probability ratio."""
    update_every: int = 1024
    """Steps collected per agent between updates."""
    minibatch: int = 256
    """Samples per agent in one gradient step."""
    epochs: int = 4
    """Passes over the collected steps per update."""
    entropy: float = 0.001
    """Entropy bonus coefficient."""
    gamma: float = 0.99
    """Discount factor."""
    gae_lambda: float = 0.95
    """GAE's lambda."""
    value_coef: float = 1.0
    """Weight of the value loss."""
    hidden: tuple[int, ...] = (64, 64)
    """Hidden layer widths of the policy and value networks."""

    def __post_init__(self) -> None:
        """Refuse settings that cannot work, naming the setting."""
        checks = {
            "lr": self.lr > 0,
            "clip": self.clip > 0,
            "update_every": self.update_every >= 1,
            "minibatch": 1 <= self.minibatch <= self.update_every,
            "epochs": self.epochs >= 1,
            "entropy": self.entropy >= 0,
            "gamma": 0.0 <= self.gamma <= 1.0,
            "gae_lambda": 0.0 <= self.gae_lambda <= 1.0,
            "value_coef": self.value_coef >= 0,
            "hidden": all(h >= 1 for h in self.hidden),
        }
        check_settings("PPO", self, checks)


class PPO:
    """Independent PPO learners, one per agent.

    Args:
        n_inputs: each agent's observation size.
        n_actions: each agent's number of actions.
        settings: the algorithm's settings.
        episodes: the planned number of episodes (unused; for a common signature).
        rng: action sampling and minibatch order.
        generator: the networks' initial weights.
    """

    def __init__(
        self,
        n_inputs: list[int],
        n_actions: list[int],
        settings: PPOSettings,
        episodes: int,
        rng: np.random.Generator,
        generator: torch.Generator,
    ) -> None:
        self.settings = s = settings
        self.n_agents = a = len(n_inputs)
        self.width = max(n_inputs)
        self.rng = rng
        self.actor = StackedMLP(
            n_inputs, n_actions, s.hidden, "tanh", generator=generator, out_scale=0.01
        )
        self.critic = StackedMLP(
            n_inputs, [1] * a, s.hidden, "tanh", generator=generator
        )
        self.optimizer = torch.optim.Adam(
            [*self.actor.parameters(), *self.critic.parameters()], lr=s.lr
        )
        self._invalid = ~self.actor.valid
        t = s.update_every
        self.obs = np.zeros((a, t, self.width), dtype=np.float32)
        self.actions = np.zeros((a, t), dtype=np.int64)
        self.logp = np.zeros((a, t), dtype=np.float32)
        self.values = np.zeros((a, t), dtype=np.float32)
        self.rewards = np.zeros((a, t), dtype=np.float32)
        self.boot = np.zeros((a, t), dtype=np.float32)
        self.done = np.zeros(t, dtype=bool)
        self.t = 0
        self.steps = 0
        self._pending: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = (
            None
        )
        self._losses: list[float] = []

    def start_episode(self, episode: int) -> None:
        """Begin an episode (PPO has no schedule)."""
        self._losses = []

    def _logits(self, x: torch.Tensor) -> torch.Tensor:
        return self.actor(x).masked_fill(self._invalid.unsqueeze(1), -torch.inf)

    def greedy(self, obs: np.ndarray) -> np.ndarray:
        """The most probable action of each agent: obs (A x width) -> (A,)."""
        with torch.no_grad():
            return (
                self._logits(torch.from_numpy(obs).unsqueeze(1))[:, 0].argmax(1).numpy()
            )

    def act(self, obs: np.ndarray) -> np.ndarray:
        """Sample each agent's action from its policy: (A,)."""
        with torch.no_grad():
            x = torch.from_numpy(obs).unsqueeze(1)
            logp_all = torch.log_softmax(self._logits(x)[:, 0], dim=1).numpy()
            value = self.critic(x)[:, 0, 0].numpy()
        # Gumbel-max sampling from numpy's generator keeps every random draw in one
        # stream whose state a checkpoint saves.
        u = self.rng.random(logp_all.shape)
        actions = np.argmax(logp_all - np.log(-np.log(u)), axis=1)
        logp = logp_all[np.arange(self.n_agents), actions]
        self._pending = (obs.copy(), actions, logp, value)
        return actions

    def _value(self, obs: np.ndarray) -> np.ndarray:
        with torch.no_grad():
            return self.critic(torch.from_numpy(obs).unsqueeze(1))[:, 0, 0].numpy()

    def observe(
        self,
        obs: np.ndarray,
        actions: np.ndarray,
        rewards: np.ndarray,
        next_obs: np.ndarray,
        terminal: bool,
        done: bool = False,
    ) -> None:
        """Store the step just acted on; update once ``update_every`` are stored."""
        if self._pending is None:
            raise RuntimeError("observe() without act()")
        p_obs, p_actions, p_logp, p_value = self._pending
        self._pending = None
        t = self.t
        self.obs[:, t] = p_obs
        self.actions[:, t] = p_actions
        self.logp[:, t] = p_logp
        self.values[:, t] = p_value
        self.rewards[:, t] = rewards
        self.done[t] = done
        last = t + 1 == self.settings.update_every
        if (done and not terminal) or (last and not done):
            self.boot[:, t] = self._value(next_obs)
        else:
            self.boot[:, t] = 0.0
        self.t += 1
        self.steps += 1
        if last:
            self._losses.append(self._update())
            self.t = 0

    def _advantages(self) -> tuple[np.ndarray, np.ndarray]:
        s = self.settings
        n = s.update_every
        adv = np.zeros_like(self.values)
        gae = np.zeros(self.n_agents, dtype=np.float32)
        for t in reversed(range(n)):
            if self.done[t] or t + 1 == n:
                next_value = self.boot[:, t]
            else:
                next_value = self.values[:, t + 1]
            delta = self.rewards[:, t] + s.gamma * next_value - self.values[:, t]
            carry = 0.0 if self.done[t] else s.gamma * s.gae_lambda
            gae = delta + carry * gae
            adv[:, t] = gae
        returns = adv + self.values
        std = adv.std(axis=1, keepdims=True)
        adv = (adv - adv.mean(axis=1, keepdims=True)) / (std + 1e-8)
        return adv, returns

    def _update(self) -> float:
        s = self.settings
        adv_np, ret_np = self._advantages()
        obs_all = torch.from_numpy(self.obs)
        act_all = torch.from_numpy(self.actions)
        old_all = torch.from_numpy(self.logp)
        adv_all = torch.from_numpy(adv_np.astype(np.float32))
        ret_all = torch.from_numpy(ret_np.astype(np.float32))
        losses = []
        for _ in range(s.epochs):
            order = self.rng.permutation(s.update_every)
            for start in range(0, s.update_every, s.minibatch):
                idx = torch.from_numpy(order[start : start + s.minibatch])
                obs = obs_all[:, idx]
                logp_all = torch.log_softmax(self._logits(obs), dim=2)
                logp = logp_all.gather(2, act_all[:, idx].unsqueeze(2)).squeeze(2)
                probs = logp_all.exp()
                entropy = -(probs * logp_all.masked_fill(probs == 0, 0.0)).sum(2)
                ratio = torch.exp(logp - old_all[:, idx])
                adv = adv_all[:, idx]
                surrogate = torch.minimum(
                    ratio * adv, ratio.clamp(1 - s.clip, 1 + s.clip) * adv
                )
                value = self.critic(obs).squeeze(2)
                value_loss = (value - ret_all[:, idx]).pow(2).mean(1)
                loss = (
                    -surrogate.mean(1)
                    + s.value_coef * value_loss
                    - s.entropy * entropy.mean(1)
                ).sum()
                self.optimizer.zero_grad(set_to_none=True)
                loss.backward()
                self.optimizer.step()
                losses.append(loss.item() / self.n_agents)
        return float(np.mean(losses))

    def episode_stats(self) -> dict[str, float]:
        """The mean loss of this episode's updates (NaN if there was none)."""
        return {"loss": float(np.mean(self._losses)) if self._losses else float("nan")}

    def state(self) -> dict[str, Any]:
        """Everything needed to go on exactly where this learner is."""
        return {
            "actor": self.actor.state_dict(),
            "critic": self.critic.state_dict(),
            "optimizer": self.optimizer.state_dict(),
            "buffer": {
                name: getattr(self, name)
                for name in (
                    "obs",
                    "actions",
                    "logp",
                    "values",
                    "rewards",
                    "boot",
                    "done",
                )
            },
            "t": self.t,
            "steps": self.steps,
            "rng": self.rng.bit_generator.state,
        }

    def load(self, state: dict[str, Any]) -> None:
        """Restore a :meth:`state`."""
        self.actor.load_state_dict(state["actor"])
        self.critic.load_state_dict(state["critic"])
        self.optimizer.load_state_dict(state["optimizer"])
        for name, value in state["buffer"].items():
            setattr(self, name, np.asarray(value))
        self.t = int(state["t"])
        self.steps = int(state["steps"])
        self.rng.bit_generator.state = state["rng"]

    def policy_state(self) -> dict[str, Any]:
        """The trained networks alone (for a final model file)."""
        return {"actor": self.actor.state_dict(), "critic": self.critic.state_dict()}

    def load_policy(self, state: dict[str, Any]) -> None:
        """Restore a :meth:`policy_state`: enough to act greedily, not to train on."""
        self.actor.load_state_dict(state["actor"])
        self.critic.load_state_dict(state["critic"])
