"""Typed ctypes binding to the channel model of libuavjam.so (uavjam/channel.h).

Every value comes from the C library: the grid helper calls the C function once
per point (float32 in, float32 out), it does not re-implement the model.
"""
from __future__ import annotations

import ctypes
import itertools
import os
from pathlib import Path

import numpy as np
import numpy.typing as npt

REPO_ROOT = Path(__file__).resolve().parents[2]
DEFAULT_LIB = REPO_ROOT / "build" / "release" / "libuavjam.so"

# C name -> number of float arguments; every function returns float.
_PROTOTYPES: dict[str, int] = {
    "uavjam_path_loss": 3,
    "uavjam_antenna_gain": 2,
    "uavjam_rx_power_w": 4,
    "uavjam_jammer_interference_w": 5,
    "uavjam_sinr": 3,
    "uavjam_rate_max": 1,
    "uavjam_rate_eff": 2,
    "uavjam_reliable_radius_m": 5,
}


class LibraryNotFoundError(FileNotFoundError):
    """libuavjam.so is not where it was looked for."""


class UavJam:
    """The channel functions of one loaded libuavjam.so."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self._dll = ctypes.CDLL(str(path))
        self._fn: dict[str, ctypes._CFuncPtr] = {}
        for name, nargs in _PROTOTYPES.items():
            fn = getattr(self._dll, name)
            fn.argtypes = [ctypes.c_float] * nargs
            fn.restype = ctypes.c_float
            self._fn[name] = fn

    # Scalar calls, one per C function (arguments rounded to float32 by ctypes).
    def path_loss(self, alpha: float, d_m: float, h_m: float) -> float:
        return float(self._fn["uavjam_path_loss"](alpha, d_m, h_m))

    def antenna_gain(self, d_m: float, h_m: float) -> float:
        return float(self._fn["uavjam_antenna_gain"](d_m, h_m))

    def rx_power_w(self, p_tx_w: float, alpha: float, d_m: float, h_m: float) -> float:
        return float(self._fn["uavjam_rx_power_w"](p_tx_w, alpha, d_m, h_m))

    def jammer_interference_w(
        self, p_jam_w: float, alpha: float, d_m: float, h_uav_m: float, h_jam_m: float
    ) -> float:
        return float(self._fn["uavjam_jammer_interference_w"](p_jam_w, alpha, d_m, h_uav_m, h_jam_m))

    def sinr(self, rx_w: float, noise_w: float, interference_w: float) -> float:
        return float(self._fn["uavjam_sinr"](rx_w, noise_w, interference_w))

    def rate_max(self, sinr: float) -> float:
        return float(self._fn["uavjam_rate_max"](sinr))

    def rate_eff(self, sinr: float, threshold: float) -> float:
        return float(self._fn["uavjam_rate_eff"](sinr, threshold))

    def reliable_radius_m(
        self, p_tx_w: float, alpha: float, h_m: float, threshold: float, in_w: float
    ) -> float:
        return float(self._fn["uavjam_reliable_radius_m"](p_tx_w, alpha, h_m, threshold, in_w))

    def grid(self, name: str, *args: float | npt.ArrayLike) -> npt.NDArray[np.float32]:
        """Call C function `name` (e.g. "rx_power_w") elementwise over broadcast args.

        Returns a float32 array of the broadcast shape. Scalar arguments are passed
        unchanged; array arguments are rounded to float32 first (as C sees them).
        """
        fn = self._fn["uavjam_" + name]
        if len(args) != _PROTOTYPES["uavjam_" + name]:
            raise TypeError(f"uavjam_{name} takes {_PROTOTYPES['uavjam_' + name]} arguments")
        shape = np.broadcast_shapes(*(np.shape(a) for a in args))
        n = int(np.prod(shape))
        cols = [
            itertools.repeat(float(a)) if np.ndim(a) == 0
            else np.broadcast_to(np.asarray(a, dtype=np.float32), shape).ravel().tolist()
            for a in args
        ]
        out = np.fromiter(map(fn, *cols), dtype=np.float32, count=n)
        return out.reshape(shape)


def load(path: str | Path | None = None) -> UavJam:
    """Load libuavjam.so (default: $UAVJAM_LIB, then build/release/libuavjam.so under the repo root)."""
    lib_path = Path(path) if path is not None else Path(os.environ.get("UAVJAM_LIB") or DEFAULT_LIB)
    if not lib_path.is_file():
        raise LibraryNotFoundError(
            f"libuavjam shared library not found at {lib_path}; "
            f"build it with `make all` in {REPO_ROOT}, or set UAVJAM_LIB to its path"
        )
    return UavJam(lib_path.resolve())
