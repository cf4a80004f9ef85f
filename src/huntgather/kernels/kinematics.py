"""Motors and exact differential-drive kinematics (SPEC "The robot"), one robot at a time.

The batch functions here serve the Python wrappers in robot.py; the engine's step kernels call
the scalar ones directly, so there is one copy of the physics.
"""

from __future__ import annotations

import math

import numpy as np

from huntgather.kernels.constants import (
    B_ALPHA,
    B_IDEAL,
    B_MAX_SPEED,
    B_WHEEL_BASE,
    COS,
    SIN,
    TH,
    WL,
    WR,
    X,
    Y,
)
from huntgather.kernels.jit import helper, inlined, kernel


@helper
def wheel_speed(wheel: float, command: float, max_speed: float, alpha: float, ideal: bool) -> float:
    """A wheel's speed over the next step, given its speed now and its motor command.

    Ideal motors follow the clipped command at once; first-order motors close the fraction
    alpha = 1 - exp(-dt / tau) of the gap, which is exact for a command held over the step.
    """
    target = max_speed * min(max(command, -1.0), 1.0)
    if ideal:
        return target
    return wheel + alpha * (target - wheel)


@helper
def arc(
    x: float, y: float, th: float, left: float, right: float, wheel_base: float, dt: float
) -> tuple[float, float, float, float, float]:
    """Move a pose for dt seconds with constant wheel speeds: an exact circular arc.

    The chord of an arc of turn w*dt has length v*dt*sin(w*dt/2)/(w*dt/2) and points along the
    mean heading, which is exact for any turn rate, including none and a spin on the spot.
    Returns the new x, y, heading and the new heading's cosine and sine (the mean heading
    turned on by the other half of the turn, which saves computing them afresh).
    """
    v = 0.5 * (left + right)
    w = (right - left) / wheel_base
    half = 0.5 * w * dt
    sin_half, cos_half, chord = 0.0, 1.0, v * dt  # straight on: no trigonometry
    if half != 0.0:
        sin_half, cos_half = math.sin(half), math.cos(half)
        chord = v * dt * (sin_half / half)
    mid = th + half
    cos_mid, sin_mid = math.cos(mid), math.sin(mid)
    cos_th = cos_mid * cos_half - sin_mid * sin_half
    sin_th = sin_mid * cos_half + cos_mid * sin_half
    return x + chord * cos_mid, y + chord * sin_mid, th + w * dt, cos_th, sin_th


@inlined
def drive(sf: np.ndarray, m0: float, m1: float, bp: np.ndarray, dt: float) -> None:
    """Apply motor commands to one robot for a step: new wheel speeds, then the arc.

    sf: the robot's float state (N_FLOAT_STATE,), updated in place; bp: its body table.
    """
    ideal = bp[B_IDEAL] != 0.0
    left = wheel_speed(sf[WL], m0, bp[B_MAX_SPEED], bp[B_ALPHA], ideal)
    right = wheel_speed(sf[WR], m1, bp[B_MAX_SPEED], bp[B_ALPHA], ideal)
    sf[WL], sf[WR] = left, right
    pose = arc(sf[X], sf[Y], sf[TH], left, right, bp[B_WHEEL_BASE], dt)
    sf[X], sf[Y], sf[TH], sf[COS], sf[SIN] = pose


@kernel
def arcs(
    pose: np.ndarray,
    left: np.ndarray,
    right: np.ndarray,
    wheel_base: float,
    dt: float,
    out: np.ndarray,
) -> None:
    """`arc` over flat arrays: poses (n, 3) and wheel speeds (n,), into out (n, 3)."""
    for i in range(pose.shape[0]):
        x, y, th, _, _ = arc(pose[i, 0], pose[i, 1], pose[i, 2], left[i], right[i], wheel_base, dt)
        out[i, 0], out[i, 1], out[i, 2] = x, y, th


@kernel
def wheel_speeds(
    wheels: np.ndarray,
    commands: np.ndarray,
    max_speed: float,
    alpha: float,
    ideal: bool,
    out: np.ndarray,
) -> None:
    """`wheel_speed` over flat arrays (n,), into out."""
    for i in range(wheels.shape[0]):
        out[i] = wheel_speed(wheels[i], commands[i], max_speed, alpha, ideal)
