"""The ctypes binding and the C channel model against the paper's formulas in float64."""
from __future__ import annotations

import ctypes
from pathlib import Path

import numpy as np
import numpy.typing as npt
import pytest

from uavjam_rl.libuavjam import LibraryNotFoundError, UavJam, load

F = npt.NDArray[np.float64]
N = 4000
H_UAV = 50.0


def f32(a: npt.ArrayLike) -> F:
    """Round to float32 (what C receives) and widen again for the reference."""
    return np.asarray(a, dtype=np.float32).astype(np.float64)


# Reference implementation of eqs. (1)-(6) in float64.
def ref_path_loss(alpha: F, d: F, h: F) -> F:
    return (d * d + h * h) ** (alpha / 2.0)


def ref_gain(d: F, h: F) -> F:
    return h / np.sqrt(d * d + h * h)


def ref_rx(p: F, alpha: F, d: F, h: F) -> F:
    return p * ref_gain(d, h) / ref_path_loss(alpha, d, h)


def ref_interference(p: F, alpha: F, d: F, h_uav: F, h_jam: F) -> F:
    return ref_rx(p, alpha, d, np.abs(h_uav - h_jam))


def ref_radius(p: F, alpha: F, h: F, t: F, in_w: F) -> F:
    r = (p * h / (t * in_w)) ** (1.0 / (alpha + 1.0))
    return np.where(r >= h, np.sqrt(np.maximum(r * r - h * h, 0.0)), -1.0)


@pytest.fixture(scope="module")
def rng() -> np.random.Generator:
    return np.random.default_rng(20240601)


def inputs(rng: np.random.Generator) -> dict[str, F]:
    alpha = np.where(rng.random(N) < 0.5, 2.0, rng.uniform(2.0, 4.0, N))
    return {
        "alpha": f32(alpha),
        "d": f32(rng.uniform(0.0, 150.0, N)),
        "h": f32(rng.uniform(0.5, 100.0, N)),
        "p": f32(10.0 ** rng.uniform(-5.0, -1.0, N)),
    }


def test_missing_library_error_names_path_and_make(tmp_path: Path) -> None:
    missing = tmp_path / "nowhere" / "libuavjam.so"
    with pytest.raises(LibraryNotFoundError) as e:
        load(missing)
    assert str(missing) in str(e.value) and "make all" in str(e.value) and "UAVJAM_LIB" in str(e.value)


def test_library_path_from_the_environment(lib_path: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("UAVJAM_LIB", str(tmp_path / "elsewhere.so"))
    with pytest.raises(LibraryNotFoundError, match="elsewhere.so"):
        load()
    monkeypatch.setenv("UAVJAM_LIB", str(lib_path))
    assert load().path == lib_path.resolve()


def test_prototypes_are_float(lib: UavJam) -> None:
    for name, fn in lib._fn.items():
        assert fn.restype is ctypes.c_float, name
        assert fn.argtypes and all(a is ctypes.c_float for a in fn.argtypes), name


def test_path_loss_gain_rx(lib: UavJam, rng: np.random.Generator) -> None:
    x = inputs(rng)
    a, d, h, p = x["alpha"], x["d"], x["h"], x["p"]
    np.testing.assert_allclose(lib.grid("path_loss", a, d, h), ref_path_loss(a, d, h), rtol=1e-5)
    np.testing.assert_allclose(lib.grid("antenna_gain", d, h), ref_gain(d, h), rtol=1e-5)
    np.testing.assert_allclose(lib.grid("rx_power_w", p, a, d, h), ref_rx(p, a, d, h), rtol=1e-5)


@pytest.mark.parametrize("h_jam", [0.0, 30.0, 70.0], ids=["ground", "uav30m", "above"])
def test_jammer_interference(lib: UavJam, rng: np.random.Generator, h_jam: float) -> None:
    x = inputs(rng)
    pj = f32(np.where(rng.random(N) < 0.5, 3.3333333e-4, 1e-4))
    got = lib.grid("jammer_interference_w", pj, x["alpha"], x["d"], H_UAV, h_jam)
    np.testing.assert_allclose(got, ref_interference(pj, x["alpha"], x["d"], H_UAV, h_jam), rtol=1e-5)


def test_uav_jammer_at_30m_points(lib: UavJam) -> None:
    """A UAV jammer at 30 m under the UAV at 50 m: h = 20 m in eqs. (1), (2), (4)."""
    pj = 3.3333333e-4
    for d in [0.0, 5.0, 20.0, 30.0, 100.0]:
        want = float(f32(pj)) * 20.0 / (d * d + 400.0) ** 1.5
        assert lib.jammer_interference_w(pj, 2.0, d, 50.0, 30.0) == pytest.approx(want, rel=1e-5)
    assert lib.jammer_interference_w(pj, 2.0, 10.0, 50.0, 50.0) == 0.0  # antenna null


def test_sinr_and_rates(lib: UavJam, rng: np.random.Generator) -> None:
    rx = f32(10.0 ** rng.uniform(-9.0, -4.0, N))
    noise = f32(10.0 ** rng.uniform(-7.0, -5.0, N))
    interf = f32(np.where(rng.random(N) < 0.2, 0.0, 10.0 ** rng.uniform(-9.0, -5.0, N)))
    s = lib.grid("sinr", rx, noise, interf)
    np.testing.assert_allclose(s, rx / (noise + interf), rtol=1e-5)
    sv = f32(10.0 ** rng.uniform(-1.0, 3.0, N))
    np.testing.assert_allclose(lib.grid("rate_max", sv), np.log2(1.0 + sv), rtol=1e-5)
    # Low SINR: float32 1 + s limits log2(1 + s) to an absolute error of about 1e-7.
    lo = f32(10.0 ** rng.uniform(-4.0, -1.0, N))
    np.testing.assert_allclose(lib.grid("rate_max", lo), np.log2(1.0 + lo), rtol=1e-5, atol=1e-6)
    t = 3.5
    near = f32(rng.uniform(3.0, 4.0, N))
    eff = lib.grid("rate_eff", near, t)
    np.testing.assert_allclose(eff, np.where(near >= t, np.log2(1.0 + near), 0.0), rtol=1e-5)
    assert lib.rate_eff(3.5, 3.5) > 0.0 and lib.rate_eff(np.nextafter(3.5, 0, dtype=np.float32), 3.5) == 0.0
    assert lib.sinr(1e-6, 0.0, 0.0) == 0.0 and lib.rate_max(0.0) == 0.0 and lib.rate_max(-1.0) == 0.0


def test_reliable_radius_random(lib: UavJam, rng: np.random.Generator) -> None:
    x = inputs(rng)
    t = f32(rng.uniform(1.0, 5.0, N))
    in_w = f32(10.0 ** rng.uniform(-7.0, -5.0, N))
    got = lib.grid("reliable_radius_m", x["p"], x["alpha"], x["h"], t, in_w).astype(np.float64)
    want = ref_radius(x["p"], x["alpha"], x["h"], t, in_w)
    assert np.array_equal(got >= 0, want >= 0)
    ok = want >= 0
    assert ok.sum() > N // 10
    # The slant range sqrt(d^2 + h^2) is well conditioned; d itself is not when d << h.
    np.testing.assert_allclose(np.hypot(got[ok], x["h"][ok]), np.hypot(want[ok], x["h"][ok]), rtol=1e-5)
    far = want > 0.5 * x["h"]
    np.testing.assert_allclose(got[far], want[far], rtol=1e-5)


def test_reliable_radius_defaults(lib: UavJam) -> None:
    p, a, h, t, n = 0.01, 2.0, 50.0, 3.5, 1e-6
    r = lib.reliable_radius_m(p, a, h, t, n)
    assert r == pytest.approx(15.3, abs=0.05)
    assert r == pytest.approx(float(ref_radius(f32(p), 2.0, 50.0, 3.5, f32(n))), rel=1e-4)
    s = lib.sinr(lib.rx_power_w(p, a, r, h), n, 0.0)
    assert s == pytest.approx(t, rel=1e-5)
    assert lib.sinr(lib.rx_power_w(p, a, 0.0, h), n, 0.0) == pytest.approx(4.0, rel=1e-6)
    # Beside a 1e-3/3 W ground jammer: about 4 m; the periodic powers leave no disc at all.
    i_j = lib.jammer_interference_w(3.3333333e-4, a, 0.0, h, 0.0)
    assert 3.0 < lib.reliable_radius_m(p, a, h, t, n + i_j) < 4.5
    for pj in (4e-4, 5e-4):
        i_j = lib.jammer_interference_w(pj, a, 0.0, h, 0.0)
        assert lib.reliable_radius_m(p, a, h, t, n + i_j) == -1.0
        assert lib.sinr(lib.rx_power_w(p, a, 0.0, h), n, i_j) < t
    assert lib.reliable_radius_m(p, a, h, 3.9, n) == pytest.approx(6.5, abs=0.1)  # HST threshold
    for bad in [(0.0, a, h, t, n), (p, a, 0.0, t, n), (p, a, h, 0.0, n), (p, a, h, t, 0.0),
                (p, 0.0, h, t, n), (float("nan"), a, h, t, n), (p, a, float("inf"), t, n)]:
        assert lib.reliable_radius_m(*bad) == -1.0


def test_edge_values(lib: UavJam) -> None:
    assert lib.path_loss(2.0, 0.0, 0.0) == 1.0
    assert lib.antenna_gain(0.0, 0.0) == 0.0
    assert lib.rx_power_w(0.01, 2.0, 10.0, 0.0) == 0.0
    assert lib.rx_power_w(0.01, 2.0, 0.0, 0.0) == 0.0


def test_grid_helper_matches_scalar_calls(lib: UavJam) -> None:
    d = np.linspace(0.0, 60.0, 12).reshape(3, 4)
    g = lib.grid("rx_power_w", 0.01, 2.0, d, 50.0)
    assert g.shape == (3, 4) and g.dtype == np.float32
    assert all(g.flat[i] == np.float32(lib.rx_power_w(0.01, 2.0, float(v), 50.0)) for i, v in enumerate(d.flat))
    with pytest.raises(TypeError):
        lib.grid("sinr", 1.0, 2.0)
