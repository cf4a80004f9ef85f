"""huntgather: teach a simulated robot to hunt and gather by driving it.

After G. Wyeth, "Neural Mechanisms for Training Autonomous Robots". The public surface is
listed in ``__all__``; everything else may change.

Importing the package is light. The exported names load their modules on first use (PEP 562),
so numpy, numba, scipy and the compiled kernels load only when something runs. The Gymnasium
environments are registered, Gymnasium's convention, so that ``gymnasium.make(
"huntgather/HuntGather-v0")`` works after ``import huntgather``: at once when gymnasium is
already imported, else the moment it is (gymnasium itself takes some 0.3 s to import, more
than the rest of ``huntgather --help``).
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
from importlib.machinery import ModuleSpec
from types import ModuleType
from typing import TYPE_CHECKING, Any

from huntgather.envs import register_envs
from huntgather.lazy import lazy_exports

if TYPE_CHECKING:
    from huntgather.config.errors import ConfigError
    from huntgather.sim.episode import Episode
    from huntgather.sim.network import Network
    from huntgather.sim.presets import PRESETS, load_controller, preset_names
    from huntgather.sim.robot import DT, Robot, load_robot
    from huntgather.sim.runner import run, run_batch, sense
    from huntgather.sim.world import World, load_world
    from huntgather.teach.rules import Perceptron, WidrowHoff, train
    from huntgather.version import __version__

#: Each exported name and the module that defines it, imported when the name is first read.
_EXPORTS = {
    "ConfigError": "huntgather.config.errors",
    "Episode": "huntgather.sim.episode",
    "Network": "huntgather.sim.network",
    "PRESETS": "huntgather.sim.presets",
    "load_controller": "huntgather.sim.presets",
    "preset_names": "huntgather.sim.presets",
    "DT": "huntgather.sim.robot",
    "Robot": "huntgather.sim.robot",
    "load_robot": "huntgather.sim.robot",
    "run": "huntgather.sim.runner",
    "run_batch": "huntgather.sim.runner",
    "sense": "huntgather.sim.runner",
    "World": "huntgather.sim.world",
    "load_world": "huntgather.sim.world",
    "Perceptron": "huntgather.teach.rules",
    "WidrowHoff": "huntgather.teach.rules",
    "train": "huntgather.teach.rules",
    "__version__": "huntgather.version",  # package metadata: importlib.metadata is slow to load
}

__all__ = [
    "DT",
    "PRESETS",
    "ConfigError",
    "Episode",
    "Network",
    "Perceptron",
    "Robot",
    "WidrowHoff",
    "World",
    "__version__",
    "load_controller",
    "load_robot",
    "load_world",
    "preset_names",
    "run",
    "run_batch",
    "sense",
    "train",
]


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, __all__)


class _RegisteringLoader:
    """Gymnasium's own loader, which registers the environments once gymnasium is loaded.

    (A plain class: the import system calls these two methods; the importlib.abc base classes
    would load importlib.resources, which costs more than the rest of this file.)
    """

    def __init__(self, loader: Any) -> None:
        self._loader = loader

    def create_module(self, spec: ModuleSpec) -> ModuleType | None:
        return self._loader.create_module(spec)

    def exec_module(self, module: ModuleType) -> None:
        self._loader.exec_module(module)
        register_envs()

    def __getattr__(self, name: str) -> Any:  # resource readers and the like: the real loader
        return getattr(self._loader, name)


class _AfterGymnasium:
    """An import finder that wraps gymnasium's loader the first time gymnasium is imported.

    It finds gymnasium the usual way, hands it a registering loader, then leaves the import system.
    """

    def find_spec(self, name: str, path: Any = None, target: Any = None) -> ModuleSpec | None:
        if name != "gymnasium":
            return None
        sys.meta_path.remove(self)
        spec = importlib.util.find_spec(name)
        if spec is not None and spec.loader is not None:
            # A plain class on purpose (see _RegisteringLoader): it has a loader's two methods.
            spec.loader = _RegisteringLoader(spec.loader)  # type: ignore[assignment]
        return spec


if "gymnasium" in sys.modules:
    register_envs()
elif not any(isinstance(f, _AfterGymnasium) for f in sys.meta_path):
    sys.meta_path.insert(0, _AfterGymnasium())
