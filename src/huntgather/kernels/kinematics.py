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
from huntgather.kernels.layout import BodyTable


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


#: Half-turns per step up to this (rad) take the series below instead of sin and cos; a robot
#: of the paper turns at most 0.015 rad in half a 10 ms step.
SMALL_TURN = 0.02
#: Taylor coefficients of sin(h) / h and cos(h) in powers of h^2; the first term left out is
#: below 1e-18 for |h| <= SMALL_TURN, under a double's rounding.
SINC = (-1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0)
COSINE = (-0.5, 1.0 / 24.0, -1.0 / 720.0)


@helper
def half_turn(half: float) -> tuple[float, float, float]:
    """sin(h) / h, sin(h) and cos(h) of a half-turn h: series for a small one, else libm.

    The series are summed in pairs of terms (Estrin's scheme) rather than nested, which makes
    a shorter chain of dependent operations.
    """
    if abs(half) > SMALL_TURN:
        sin_half = math.sin(half)
        return sin_half / half, sin_half, math.cos(half)
    h2 = half * half
    h4 = h2 * h2
    sinc = (1.0 + h2 * SINC[0]) + h4 * (SINC[1] + h2 * SINC[2])
    cos_half = (1.0 + h2 * COSINE[0]) + h4 * (COSINE[1] + h2 * COSINE[2])
    return sinc, half * sinc, cos_half


@helper
def arc(
    x: float, y: float, th: float, c: float, s: float, left: float, right: float,
    wheel_base: float, dt: float,
) -> tuple[float, float, float, float, float]:  # fmt: skip
    """Move a pose for dt seconds with constant wheel speeds: an exact circular arc.

    c, s: the heading's cosine and sine. The chord of an arc of turn w*dt has length
    v*dt*sin(w*dt/2)/(w*dt/2) and points along the mean heading, which is exact for any turn
    rate, including none and a spin on the spot. The mean and the new heading's cosine and sine
    come from turning (c, s) on by half and by all of the turn, so a step calls no trigonometry (the
    rounding this adds is near 1e-16 a step). The factors of the wheel speeds are grouped so
    that a step's chain of dependent operations is short. Returns the new x, y, heading, cosine
    and sine.
    """
    half = (right - left) * (0.5 * dt / wheel_base)  # a constant factor, out of the step loop
    sinc, sin_half, cos_half = half_turn(half)
    chord = (left + right) * (0.5 * dt) * sinc
    cos_mid = c * cos_half - s * sin_half
    sin_mid = s * cos_half + c * sin_half
    cos_turn = cos_half * cos_half - sin_half * sin_half
    sin_turn = 2.0 * sin_half * cos_half
    cos_th = c * cos_turn - s * sin_turn
    sin_th = s * cos_turn + c * sin_turn
    return x + chord * cos_mid, y + chord * sin_mid, th + 2.0 * half, cos_th, sin_th


@inlined
def drive(
    sf: np.ndarray, m0: float, m1: float, bp: BodyTable, dt: float
) -> tuple[float, float, float, float, float]:
    """Apply motor commands to one robot for a step: new wheel speeds, then the arc.

    sf: the robot's float state (N_FLOAT_STATE,), updated in place; bp: its body table.
    Returns the new pose (x, y, heading, cosine, sine) as well, for the step to go on with.
    """
    ideal = bp[B_IDEAL] != 0.0
    left = wheel_speed(sf[WL], m0, bp[B_MAX_SPEED], bp[B_ALPHA], ideal)
    right = wheel_speed(sf[WR], m1, bp[B_MAX_SPEED], bp[B_ALPHA], ideal)
    sf[WL], sf[WR] = left, right
    pose = arc(sf[X], sf[Y], sf[TH], sf[COS], sf[SIN], left, right, bp[B_WHEEL_BASE], dt)
    sf[X], sf[Y], sf[TH], sf[COS], sf[SIN] = pose
    return pose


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
        th = pose[i, 2]
        c, s = math.cos(th), math.sin(th)
        x, y, th, _, _ = arc(pose[i, 0], pose[i, 1], th, c, s, left[i], right[i], wheel_base, dt)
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
