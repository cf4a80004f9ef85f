"""Scripted people who teach the robot in the window's robot's-eye view (the teaching study).

They were written, and frozen, before any learning setting was chosen, and they are never tuned
by the score of the robot they teach: the study measures the window's defaults with them. The
module keeps their decisions exactly as frozen; only the input schemes moved out, into the
window's controls (`huntgather.live.controls`), which the people work like a person would.

The window in teach mode fogs the map and draws only what the robot can sense: the parts of
obstacles / walls inside the two obstacle sectors and the balls touching the two target sectors
(apex at the front mount, 0.18 m ahead of the axle; beams 60 deg wide at +-15 deg; within range
1 m), plus the four readings as bars. The robot itself is drawn (so the person sees its speed,
turning and when it bumps). `robots_eye.RobotsEyeView` computes exactly that from the world
state: obstacle boundaries are sampled every 2 cm (discs, polygon edges, segments, arena walls)
and a sample is drawn if it lies inside an obstacle sector within range; a ball is drawn (whole,
it is small) if any part of it lies inside a target sector within range, labelled with the
target sectors it touches. The person decides ONLY from that view (positions relative to the
robot, in the robot frame) and the bars; nothing that left the view is remembered (the only lag
is the 0.2 s reaction delay). Ball identity is kept only while the ball stays in view.

Every person: decisions at 60 Hz, DELAY_FRAMES = 12 (0.2 s reaction delay), slips 0.25/s of
0.1-0.4 s (a wrong key or a jerk of the stick), a preferred side drawn per seed. This module is
the driver they share (`Person`); the devices they work, and so the people by name, are in
`devices`.

Intent each frame (fwd* in [-0.5, 1], turn* in [-1, 1], left positive):
  * stuck (in contact > 0.3 s, or meaning fwd > 0.3 while moving < 0.02 m/s for 1 s):
    reverse (fwd* = -0.5) 0.6 s, then spin 0.6 s away from the side whose obstacle bar is
    higher (bars within 0.1: the preferred side).
  * ball: among the drawn balls, the one minimising distance + 0.25 |bearing| (robot frame,
    from the axle), kept while drawn unless another costs < 0.7 x. Its bearing: if it touches
    both target sectors, the ball is ahead (bearing as drawn, |bearing| <= 15 deg); in one only,
    the bearing as drawn (towards that side). gap = front-to-ball-centre distance.
    At the ball (gap < 0.10 and |bearing| < 0.35): REST until it is gathered.
  * direction: 13 candidate headings theta in [-90, 90] deg; free(theta) = how far the body
    (radius 0.10 + 0.03 margin) can go that way (<= 1 m) past the DRAWN obstacle samples only
    (fogged space counts as free). score = cos(theta - goal) + 0.02 side tie-break, minus
    (2 - free) where free < min(0.45, gap + 0.08), minus 1.5 * (1 - free) * prox where the
    candidate points towards drawn obstacles (prox = the nearer obstacle bar on that side):
    a closer obstacle turns the person more sharply. goal = ball bearing, or with no ball
    drawn the wander heading.
  * turn* = clip(theta / 0.6, -1, 1) (+ wander curve when no ball and theta = 0);
    fwd* = clip((gap - 0.10) / 0.35, 0, 1) * max(0, cos theta)^2, 0 if |theta| > 1 rad,
    capped by clip((free(0) - 0.05) / 0.4, 0, 1) (gap infinite when no ball drawn).
  * wander (nothing drawn that matters): forward with a gentle curve, turn* = w; w is redrawn
    every U(2, 5) s: side' * U(0.05, 0.3), side' = the preferred side with probability 0.8.

Correcting (`Person.take_over`, added after the rest was frozen and frozen in its turn before
any lesson used it): while the network drives, the person compares the wheels they would ask
for (their intent through the window's `wheels(fwd*, turn*)`, 0 at a ball) with the wheels the
network gives, shown in the panel. They take over when the two differ by more than 0.5 on
either wheel, when the robot bumps, or when it rolls on (a wheel above 0.1) where they would
rest at a ball; they hold on for at least 1 s and let go once the two agree within 0.25. The
decision reaches the take-over key with the same 0.2 s reaction delay as every other.

"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from huntgather.experiments.robots_eye import (
    CANDIDATES,
    RAY_LEN,
    REACH,
    SENSOR_DIR,
    RobotsEyeView,
    free_candidates,
)
from huntgather.live.graded import wheels

__all__ = [
    "DELAY_FRAMES",
    "FPS",
    "KEYS",
    "Person",
]

FPS = 60
FRAME = 1.0 / FPS
DELAY_FRAMES = 12  # 0.2 s reaction delay
SLIP_RATE = 0.25  # slips per second
SLIP_LEN = (0.1, 0.4)  # seconds
KEYS = ("up", "down", "left", "right", "space")
#: Correcting: take over above this wheel difference, let go below TAKE_OFF after TAKE_HOLD s;
#: a wheel above TAKE_ROLLING where they would rest at a ball is rolling on through it.
TAKE_ON, TAKE_OFF, TAKE_HOLD, TAKE_ROLLING = 0.5, 0.25, 1.0, 0.1
#: The candidate headings, and the side each points to (1 left, -1 right, 0 ahead).
_HEADINGS, _SIGNS = CANDIDATES.tolist(), np.sign(CANDIDATES).tolist()


class Person:
    """The shared sensible driver from the robot's-eye view: an intent each frame, then a device.

    The input device is the subclasses' (`devices`; copied unchanged from round 1).
    """

    def __init__(self, seed: int) -> None:
        self.rng = np.random.default_rng([seed, 20])
        self.side = 1.0 if self.rng.random() < 0.5 else -1.0
        #: The side tie-break of each candidate heading's score.
        self._tie = (0.02 * self.side * np.sign(CANDIDATES)).tolist()
        #: The window's graded keyboard scheme, when this person works one (set by the driver).
        self.scheme: Any = None

    # --- called by the driver
    def reset(self, world_cfg) -> None:
        """Get ready for a lesson in a world.

        Its robot's-eye view, a reaction queue full of neutral outputs, and a new round.
        """
        self.eye = RobotsEyeView(world_cfg)
        self.queue: list = [self.neutral()] * DELAY_FRAMES
        self.wander, self.wander_left = 0.0, 0.0
        self.new_round()
        self.slip_left, self.slip_value = 0.0, None
        self.holding, self.held_for, self.takes = False, 0.0, None

    def new_round(self) -> None:
        """Start a round afresh, as the robot is put down somewhere else.

        No ball chosen, driving (not backing off), and no contact or stall counted.
        """
        self.ball = -1
        self.mode, self.mode_left = "drive", 0.0
        self.contact_time, self.slow_time = 0.0, 0.0

    def frame(self, view: dict):
        """Decide from the view at this frame; return the device output applied NOW.

        It was decided 0.2 s earlier (the reaction delay, DELAY_FRAMES).
        """
        fwd, turn, rest = self.intent(view)
        self.wanted = (fwd, turn, rest)
        out = self.device(fwd, turn, rest, view)
        if self.slip_left > 0:
            self.slip_left -= FRAME
            out = self.slip_value
        elif self.rng.random() < SLIP_RATE * FRAME:
            self.slip_left = self.rng.uniform(*SLIP_LEN)
            self.slip_value = self.slip()
            out = self.slip_value
        self.queue.append(out)
        return self.queue.pop(0)

    _last_fwd = 0.0
    #: How far before the resting gap (0.10 m) the person starts slowing for a ball, m.
    APPROACH = 0.35
    #: Correcting: whether they hold the take-over key, for how long, and the delayed decisions.
    holding, held_for = False, 0.0
    takes: list | None = None

    def take_over(self, view: dict, network_wheels) -> bool:
        """Whether the take-over key is held NOW, while the network drives (after `frame`).

        Args:
            view: what the window shows this frame.
            network_wheels: the wheels (left, right) the network gives now, each in [-1, 1].
        """
        fwd, turn, rest = self.wanted
        want = np.zeros(2) if rest else wheels(fwd, turn)
        net = np.asarray(network_wheels, dtype=float)
        differ = float(np.maximum.reduce(np.abs(want - net)))
        if self.holding:
            self.held_for += FRAME
            if self.held_for >= TAKE_HOLD and differ < TAKE_OFF:
                self.holding = False
        elif (
            differ > TAKE_ON
            or view["in_contact"]
            or (rest and float(np.maximum.reduce(np.abs(net))) > TAKE_ROLLING)
        ):
            self.holding, self.held_for = True, 0.0
        if self.takes is None:
            self.takes = [False] * DELAY_FRAMES
        self.takes.append(self.holding)
        return bool(self.takes.pop(0))

    def intent(self, v: dict):
        """The intent at this frame: forward speed fwd* in [-0.5, 1], turn* in [-1, 1], and rest.

        Stuck (in contact for 0.3 s, or slow for 1 s while driving on), the person backs off for
        0.6 s, then spins away from the nearer obstacle for 0.6 s. Otherwise they head for the
        cheapest ball they can see (distance plus a quarter of its bearing; the one chosen stays
        unless another costs 30% less) along the free direction that best points at it, wander
        gently when they see none, and rest (True) at the ball.
        """
        bars = np.asarray(
            v["readings"], dtype=float
        )  # obstacle_left, obstacle_right, target_left, target_right
        # wander curve (person's own habit, not world memory)
        self.wander_left -= FRAME
        if self.wander_left <= 0:
            side = self.side if self.rng.random() < 0.8 else -self.side
            self.wander = side * self.rng.uniform(0.05, 0.3)
            self.wander_left = self.rng.uniform(2.0, 5.0)
        # stuck?
        self.contact_time = self.contact_time + FRAME if v["in_contact"] else 0.0
        if self.mode == "drive" and self._last_fwd > 0.3 and v["speed"] < 0.02:
            self.slow_time += FRAME
        else:
            self.slow_time = 0.0
        if self.mode == "drive" and (self.contact_time > 0.3 or self.slow_time > 1.0):
            self.mode, self.mode_left = "reverse", 0.6
            self.contact_time = self.slow_time = 0.0
        if self.mode == "reverse":
            self.mode_left -= FRAME
            if self.mode_left <= 0:
                ol, orr = bars[0], bars[1]
                self.spin = self.side if abs(ol - orr) < 0.1 else (-1.0 if ol > orr else 1.0)
                self.mode, self.mode_left = "spin", 0.6
            self._last_fwd = -0.5
            return -0.5, 0.0, False
        if self.mode == "spin":
            self.mode_left -= FRAME
            if self.mode_left <= 0:
                self.mode = "drive"
            self._last_fwd = 0.0
            return 0.0, self.spin, False
        sight = self.eye.see(v["pose"], v["balls"], v["ball_r"])
        # the ball (only drawn ones)
        gap, goal, have = math.inf, 0.0, False
        drawn = (sight.ball_left | sight.ball_right).nonzero()[0].tolist()
        if drawn:
            ids = v["ball_ids"]
            bear = np.arctan2(sight.ball_y, sight.ball_x)
            cost = (np.hypot(sight.ball_x, sight.ball_y) + 0.25 * np.abs(bear)).tolist()
            cur = [b for b in drawn if ids[b] == self.ball]
            best = min(drawn, key=cost.__getitem__)
            k = best if (not cur or cost[best] < 0.7 * cost[cur[0]]) else cur[0]
            self.ball = int(ids[k])
            goal = float(bear[k])
            if sight.ball_left[k] and sight.ball_right[k]:
                goal = max(-SENSOR_DIR, min(SENSOR_DIR, goal))  # ahead
            gap = math.hypot(float(sight.ball_x[k]) - REACH, float(sight.ball_y[k]))
            have = True
        else:
            self.ball = -1
        if have and gap < 0.10 and abs(goal) < 0.35:
            self._last_fwd = 0.0
            return 0.0, 0.0, True
        free = free_candidates(sight.obst_x, sight.obst_y).tolist()
        need = min(0.45, gap + REACH - 0.1)
        theta = _HEADINGS[self._heading(free, goal, need, float(bars[0]), float(bars[1]))]
        turn = max(-1.0, min(1.0, theta / 0.6))
        if not have and theta == 0.0:
            turn = self.wander
        fwd = min(1.0, max(0.0, (gap - 0.10) / self.APPROACH)) * max(0.0, math.cos(theta)) ** 2
        if abs(theta) > 1.0:
            fwd = 0.0
        ahead = free[len(CANDIDATES) // 2]
        fwd = min(fwd, min(1.0, max(0.0, (ahead - 0.05) / 0.4)))
        self._last_fwd = fwd
        return fwd, turn, False

    def _heading(
        self, free: list[float], goal: float, need: float, prox_l: float, prox_r: float
    ) -> int:
        """The index of the best candidate heading (the first of the best, as np.argmax).

        score = cos(theta - goal) + the side tie-break, minus (2 - free) where free < need, minus
        1.5 (1 - free) times the obstacle bar on the candidate's side (the higher bar straight
        ahead). Scored one candidate at a time in floats, which rounds as the arrays would.
        """
        cosines = np.cos(CANDIDATES - goal).tolist()
        ahead = max(prox_l, prox_r)
        best, top = 0, -math.inf
        for j, (f, sign) in enumerate(zip(free, _SIGNS, strict=True)):
            score = cosines[j] + self._tie[j]
            if f < need:
                score = score - (2.0 - f)
            # towards drawn obstacles: penalise in proportion to the nearer bar on that side
            toward = prox_l if sign > 0 else prox_r if sign < 0 else ahead
            score = score - 1.5 * (1.0 - f / RAY_LEN) * toward
            if score > top:
                best, top = j, score
        return best

    # --- device (subclasses)
    def neutral(self):
        """The output of a device nobody touches (no key held).

        The reaction queue starts full of it.
        """
        return frozenset()

    def device(self, fwd, turn, rest, view):
        """The device output that carries out the intent (fwd*, turn*, rest).

        Each subclass is one input device.
        """
        raise NotImplementedError

    def slip(self):
        """A slip of the hand: one of the five keys held at random."""
        return frozenset({KEYS[int(self.rng.integers(len(KEYS)))]})
