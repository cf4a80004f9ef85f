"""huntgather: teach a simulated robot to hunt and gather by driving it.

After G. Wyeth, "Neural Mechanisms for Training Autonomous Robots". The public surface is
listed in ``__all__``; everything else may change.
"""

__version__ = "0.1.0"

from huntgather.config import ConfigError
from huntgather.envs import register_envs
from huntgather.episode import Episode
from huntgather.learning import Perceptron, WidrowHoff, train
from huntgather.network import Network
from huntgather.presets import PRESETS, load_controller, preset_names
from huntgather.robot import DT, Robot, load_robot
from huntgather.runner import run, run_batch, sense
from huntgather.world import World, load_world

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
