"""Figures: screen dumps of runs and wiring diagrams of networks (matplotlib, no pyplot)."""

from huntgather.plots.trajectory import draw_episode, draw_world, plot_episode, plot_episodes, save
from huntgather.plots.wiring import plot_network

__all__ = ["draw_episode", "draw_world", "plot_episode", "plot_episodes", "plot_network", "save"]
