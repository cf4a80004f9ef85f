"""Figures: screen dumps of runs and wiring diagrams of networks (matplotlib, no pyplot)."""

from huntgather.plots.network import plot_network
from huntgather.plots.trajectory import draw_episode, draw_world, plot_episode, plot_episodes, save

__all__ = ["draw_episode", "draw_world", "plot_episode", "plot_episodes", "plot_network", "save"]
