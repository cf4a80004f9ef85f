"""Evaluation at scale: many worlds, sweeps, confidence intervals, benchmarks and warm-up."""
