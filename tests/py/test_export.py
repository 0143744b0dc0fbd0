"""uavjam_rl.export: the integer helpers (Q31 multiplier, rounding on the magnitude, input
quantisation) and the Python integer reference on a small random network."""
from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from uavjam_rl.d3qn import QNetwork
from uavjam_rl.export import fold, float_forward, int_forward, quant_mult, quantise, quantise_input, requant


def test_quant_mult_range_and_value() -> None:
    for m in (1e-9, 3.3e-4, 0.5, 0.999999, 1.0, 1.5, 7.25, 1000.0):
        mant, shift = quant_mult(m)
        assert 2**30 <= mant < 2**31 and 1 <= shift <= 62
        assert math.isclose(mant / 2.0**shift, m, rel_tol=2**-30)


def test_requant_rounds_half_away_from_zero() -> None:
    mult = np.full(8, 2**30, np.int64)  # x 2^30 / 2^31 = x / 2
    shift = np.full(8, 31, np.int64)
    acc = np.array([1, -1, 3, -3, 2, -2, 5, -5], np.int64)
    assert requant(acc, mult, shift).tolist() == [1, -1, 2, -2, 1, -1, 3, -3]


def test_quantise_input_exact_halves_and_saturation() -> None:
    x = np.array([0.5, -0.5, 0.49999997, -0.49999997, 2.5000002, 126.5, 1e9, np.nan, -np.inf], np.float32)
    inv = np.ones_like(x)
    assert quantise_input(x, inv, 127).tolist() == [1, -1, 0, 0, 3, 127, 127, -127, -127]


@pytest.mark.parametrize("in_bits", [8, 16])
def test_int_forward_tracks_float_on_a_random_net(in_bits: int) -> None:
    torch.manual_seed(0)
    net = QNetwork(12, 5, (32, 16))
    for m in net.body:
        if isinstance(m, torch.nn.BatchNorm1d):
            m.running_mean.uniform_(-0.5, 0.5)
            m.running_var.uniform_(0.5, 2.0)
    net.eval()
    rng = np.random.default_rng(1)
    x = (rng.standard_normal((2000, 12)) * np.linspace(0.01, 3.0, 12)).astype(np.float32)
    fm = fold(net)
    _, a, v = float_forward(fm, x)
    with torch.no_grad():
        q = net(torch.as_tensor(x)).double().numpy()
    assert np.allclose(v[:, None] + a - a.mean(1, keepdims=True), q, atol=1e-5)
    qm = quantise(fm, x, in_bits)
    io = int_forward(qm, x)
    qa = 127 if in_bits == 8 else 32767
    assert all(h.min() >= 0 and h.max() <= qa for h in io["hidden"])
    assert max(int(h.max()) for h in io["hidden"]) > qa // 2  # the range is used
    err = np.abs(io["q"] - q).mean()
    assert err < 0.02 * np.abs(q).max()
    assert np.mean(io["action"] == q.argmax(1)) > 0.9
    # every row's worst case fits the int32 accumulator, as uavjam_model_check demands
    for L in qm["hidden"] + [qm["adv"], qm["value"]]:
        assert np.all(np.abs(L["b"]) + np.abs(L["w"]).sum(axis=1) * qa <= 2**31 - 1)
    if in_bits == 16:  # int16 activations remove most of the int8-activation error
        err8 = np.abs(int_forward(quantise(fm, x, 8), x)["q"] - q).mean()
        assert err < 0.7 * err8
