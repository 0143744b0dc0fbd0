"""setuptools hook beside pyproject.toml (all metadata is there): installs training/uavjam_rl-gymnasium.pth.

The .pth file goes to the root of site-packages, in a wheel and in an editable install
(`pip install -e .`), so that `gymnasium.make("uavjam/UavJam-v0")` works in a fresh
interpreter (see uavjam_rl.registration). pyproject.toml cannot name such a file.
"""
from __future__ import annotations

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

PTH = Path(__file__).resolve().parent / "training" / "uavjam_rl-gymnasium.pth"


class BuildPyWithPth(build_py):
    """build_py that also puts the .pth file at the root of what is installed."""

    def run(self) -> None:
        super().run()
        # an editable wheel installs build_lib's packages from the sources; its root is install_lib
        root = self.get_finalized_command("install").install_lib if getattr(self, "editable_mode", False) \
            else self.build_lib
        Path(root).mkdir(parents=True, exist_ok=True)
        self._pth_out = str(Path(root) / PTH.name)
        shutil.copyfile(PTH, self._pth_out)

    def get_outputs(self, include_bytecode: bool = True) -> list[str]:
        out = list(super().get_outputs(include_bytecode))
        pth = getattr(self, "_pth_out", None)
        return out + [pth] if pth and not getattr(self, "editable_mode", False) else out


setup(cmdclass={"build_py": BuildPyWithPth})
