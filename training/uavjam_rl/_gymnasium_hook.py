"""Registers uavjam/UavJam-v0 as soon as gymnasium is imported (installed by uavjam_rl-gymnasium.pth).

Gymnasium 1.x has no plugin loader, so `pip install` puts a one-line .pth file into
site-packages that runs `install()` at interpreter start-up. `install()` only adds a
finder to sys.meta_path (no import of gymnasium, numpy or the C library): when
`gymnasium` is first imported, the finder lets the normal finders locate it, and
calls `uavjam_rl.registration.register_envs()` right after gymnasium's own module
has run. Nothing here may break start-up: every failure is reported as a warning and
the interpreter goes on. Set UAVJAM_GYM_AUTOREGISTER=0 to turn the hook off.
"""
from __future__ import annotations

import os
import sys

TYPE_CHECKING = False  # this runs at every start-up: no typing, importlib.abc or re at run time
if TYPE_CHECKING:
    from collections.abc import Sequence
    from importlib.machinery import ModuleSpec
    from types import ModuleType

TARGET = "gymnasium"
ENV_SWITCH = "UAVJAM_GYM_AUTOREGISTER"


def _register() -> None:
    try:
        from uavjam_rl.registration import register_envs

        register_envs()
    except Exception as e:  # noqa: BLE001 - a failed registration must not break `import gymnasium`
        import warnings

        warnings.warn(f"uavjam_rl: could not register uavjam/UavJam-v0 ({e!r})", RuntimeWarning, stacklevel=2)


class RegisterAfterGymnasium:
    """One-shot meta-path finder (the protocol of importlib.abc.MetaPathFinder, not its import cost):
    locates `gymnasium` through the other finders and registers after it runs."""

    def find_spec(self, fullname: str, path: Sequence[str] | None = None,
                  target: ModuleType | None = None) -> ModuleSpec | None:
        if fullname != TARGET:
            return None
        if self in sys.meta_path:  # one shot
            sys.meta_path.remove(self)
        spec = None
        for finder in sys.meta_path:
            find = getattr(finder, "find_spec", None)
            if find is not None:
                spec = find(fullname, path, target)
                if spec is not None:
                    break
        loader = spec.loader if spec is not None else None
        exec_module = getattr(loader, "exec_module", None)
        if spec is None or loader is None or exec_module is None:
            return spec

        def exec_then_register(module: ModuleType) -> None:
            exec_module(module)
            _register()

        loader.exec_module = exec_then_register  # type: ignore[method-assign]  # this module's own loader
        return spec


def install() -> None:
    """Register now if gymnasium is already imported, else when it is (idempotent; honours the switch)."""
    if os.environ.get(ENV_SWITCH, "1").strip().lower() in ("0", "false", "no", "off"):
        return
    if TARGET in sys.modules:
        _register()
        return
    if not any(isinstance(f, RegisterAfterGymnasium) for f in sys.meta_path):
        sys.meta_path.insert(0, RegisterAfterGymnasium())
