"""huntgather: teach a simulated robot to hunt and gather by driving it.

After G. Wyeth, "Neural Mechanisms for Training Autonomous Robots". The public surface is
listed in ``__all__``; everything else may change.
"""

from huntgather.config import ConfigError
from huntgather.envs import register_envs
from huntgather.sim.episode import Episode
from huntgather.sim.network import Network
from huntgather.sim.presets import PRESETS, load_controller, preset_names
from huntgather.sim.robot import DT, Robot, load_robot
from huntgather.sim.runner import run, run_batch, sense
from huntgather.sim.world import World, load_world
from huntgather.teach.rules import Perceptron, WidrowHoff, train
from huntgather.version import __version__

register_envs()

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
