import numpy as np
import pytest
import torch

from tscobs.train.nets import StackedMLP, pad


def test_stacked_networks_compute_each_agents_own_mlp():
    gen = torch.Generator().manual_seed(0)
    net = StackedMLP([3, 5, 2], [2, 4, 3], hidden=(6,), generator=gen)
    rows = [np.arange(3.0), np.arange(5.0) - 2, np.array([0.5, -1.0])]
    x = torch.from_numpy(pad(rows, 5)).unsqueeze(1)
    out = net(x)[:, 0]
    w1, w2 = net.weights
    b1, b2 = net.biases
    for i, row in enumerate(rows):
        n_in, n_out = len(row), net.n_outputs[i]
        h = torch.relu(torch.from_numpy(row).float() @ w1[i, :n_in] + b1[i, 0])
        expected = h @ w2[i, :, :n_out] + b2[i, 0, :n_out]
        torch.testing.assert_close(out[i, :n_out], expected)
        assert torch.all(out[i, n_out:] == 0)
    assert net.valid.tolist() == [
        [True, True, False, False],
        [True, True, True, True],
        [True, True, True, False],
    ]


def test_padding_gets_no_gradient_and_agents_do_not_share_one():
    gen = torch.Generator().manual_seed(1)
    net = StackedMLP([2, 4], [3, 3], hidden=(5,), generator=gen)
    x = torch.from_numpy(pad([np.ones(2), np.ones(4)], 4)).unsqueeze(1)
    net(x)[0].sum().backward()  # agent 0's output only
    w1 = net.weights[0].grad
    assert torch.all(w1[0, 2:] == 0)  # agent 0's padded inputs
    assert torch.all(w1[1] == 0)  # agent 1 untouched by agent 0's loss
    assert torch.any(w1[0, :2] != 0)


def test_initial_weights_follow_each_agents_fan_in():
    gen = torch.Generator().manual_seed(2)
    net = StackedMLP([4, 100], [2, 2], hidden=(50,), generator=gen)
    w = net.weights[0].detach()
    assert w[0, :4].abs().max() <= 1 / np.sqrt(4)
    assert w[1].abs().max() <= 1 / np.sqrt(100)
    assert w[0, :4].abs().max() > 1 / np.sqrt(100)


def test_bad_sizes_are_refused():
    with pytest.raises(ValueError, match="one input and one output size"):
        StackedMLP([3], [2, 2])
    with pytest.raises(ValueError, match="unknown activation 'elu'"):
        StackedMLP([3], [2], activation="elu")
