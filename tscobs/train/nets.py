"""Independent networks for several agents, evaluated in one batched pass.

Intersections differ in observation and action sizes, and each has its own network
(independent learners, as RESCO's IDQN and IPPO). Running seven small networks one by
one costs seven times torch's fixed per-call overhead at every step; here agent i's
layers are slice i of stacked weight tensors, and one ``baddbmm`` evaluates every agent.

Inputs are padded with zeros to the widest agent and outputs to the most actions. A
zero input contributes nothing and its weights get a zero gradient, so padding changes
neither an agent's outputs nor its training; padded outputs are masked by the caller
(:attr:`StackedMLP.valid`). Each agent's loss depends only on its own slice, and Adam
works element by element, so one optimiser over the stack trains each agent exactly as
its own optimiser would.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import numpy as np
import torch
from torch import nn

__all__ = ["StackedMLP", "check_settings", "pad"]

_ACTIVATIONS = {"relu": torch.relu, "tanh": torch.tanh}


class StackedMLP(nn.Module):
    """One MLP per agent: inputs (A x B x max inputs) -> outputs (A x B x max outputs).

    Args:
        n_inputs: each agent's input size.
        n_outputs: each agent's output size.
        hidden: the hidden layer widths, shared by every agent.
        activation: ``relu`` or ``tanh``.
        generator: the torch generator that draws the initial weights.
        out_scale: multiplies the last layer's initial weights (e.g. 0.01 for a
            near-uniform initial policy).

    Weights start as :class:`torch.nn.Linear`'s do, uniform in +-1/sqrt(fan in),
    with each agent's own fan in.
    """

    valid: torch.Tensor
    """(A x max outputs): True where the output is one of the agent's own."""

    def __init__(
        self,
        n_inputs: Sequence[int],
        n_outputs: Sequence[int],
        hidden: Sequence[int] = (64, 64),
        activation: str = "relu",
        *,
        generator: torch.Generator | None = None,
        out_scale: float = 1.0,
    ) -> None:
        super().__init__()
        if len(n_inputs) != len(n_outputs) or not n_inputs:
            raise ValueError("give one input and one output size per agent")
        if activation not in _ACTIVATIONS:
            raise ValueError(
                f"unknown activation {activation!r}; valid: {', '.join(_ACTIVATIONS)}"
            )
        self.n_inputs = [int(n) for n in n_inputs]
        self.n_outputs = [int(n) for n in n_outputs]
        self.activation = activation
        self._act = _ACTIVATIONS[activation]
        n_agents = len(self.n_inputs)
        widths = [max(self.n_inputs), *(int(h) for h in hidden), max(self.n_outputs)]
        self.weights = nn.ParameterList()
        self.biases = nn.ParameterList()
        for layer, (fan_in, fan_out) in enumerate(_pairs(widths)):
            w = torch.zeros(n_agents, fan_in, fan_out)
            b = torch.zeros(n_agents, 1, fan_out)
            for i in range(n_agents):
                real_in = self.n_inputs[i] if layer == 0 else fan_in
                real_out = self.n_outputs[i] if layer == len(widths) - 2 else fan_out
                bound = 1.0 / math.sqrt(real_in) if real_in else 0.0
                scale = out_scale if layer == len(widths) - 2 else 1.0
                w[i, :real_in, :real_out] = scale * _uniform(
                    (real_in, real_out), bound, generator
                )
                b[i, 0, :real_out] = scale * _uniform((real_out,), bound, generator)
            self.weights.append(nn.Parameter(w))
            self.biases.append(nn.Parameter(b))
        valid = torch.zeros(n_agents, widths[-1], dtype=torch.bool)
        for i, n in enumerate(self.n_outputs):
            valid[i, :n] = True
        self.register_buffer("valid", valid)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """(A x B x max inputs) -> (A x B x max outputs); padded outputs are 0."""
        last = len(self.weights) - 1
        for layer, (w, b) in enumerate(zip(self.weights, self.biases, strict=True)):
            x = torch.baddbmm(b, x, w)
            if layer < last:
                x = self._act(x)
        return x


def _pairs(widths: Sequence[int]) -> list[tuple[int, int]]:
    """Consecutive (fan in, fan out) pairs of a list of layer widths."""
    return list(itertools.pairwise(widths))


def _uniform(
    shape: tuple[int, ...], bound: float, generator: torch.Generator | None
) -> torch.Tensor:
    return (torch.rand(shape, generator=generator) * 2.0 - 1.0) * bound


def pad(rows: Sequence[np.ndarray], width: int) -> np.ndarray:
    """Stack per-agent vectors into (A x width) float32, zero-padded on the right."""
    out = np.zeros((len(rows), width), dtype=np.float32)
    for i, row in enumerate(rows):
        out[i, : len(row)] = row
    return out


def check_settings(kind: str, settings: object, checks: dict[str, bool]) -> None:
    """Raise ``ValueError`` naming the first setting whose check failed."""
    bad = [name for name, ok in checks.items() if not ok]
    if bad:
        value = getattr(settings, bad[0])
        raise ValueError(f"invalid {kind} setting {bad[0]}={value!r}")
