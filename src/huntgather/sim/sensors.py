"""Proximity sensors: the closest object of a sensor's kind inside its sector (SPEC "Sensors").

A reading is 1 - d/range for the distance d from the mount point to the closest point of any
object of the sensor's kind inside the beam, and 0 when nothing is inside. Target sensors are
not occluded by obstacles; a mount point inside an object (or beyond a boundary wall) reads 1.
The geometry is compiled (kernels/sensing.py, kernels/sectors.py); this module calls it for
whole batches and adds the presence sensors' noise, which draws from each world's own numpy
Generator.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from huntgather.kernels import sensing
from huntgather.sim.moving import DiscArrays
from huntgather.sim.robot import Robot
from huntgather.sim.scene import Scene

F64 = NDArray[np.float64]


def frame(pose: F64) -> F64:
    """Poses (B, 3) as the sensors take them: x, y and the heading's cosine and sine, (B, 4)."""
    pose = np.asarray(pose, dtype=float)
    return np.column_stack([pose[:, 0], pose[:, 1], np.cos(pose[:, 2]), np.sin(pose[:, 2])])


def sense_scene(
    scene: Scene,
    robot: Robot,
    where: F64,
    t: float,
    targets: DiscArrays,
    present: NDArray[np.bool_],
    as_readings: bool,
) -> F64:
    """Readings, or distances, (B, S) of every sensor of robots at frames `where` (B, 4) at time t.

    The engine passes the cosines and sines it keeps; others make frames with `frame`.
    """
    dx, dy = scene.discs.positions(t, scene.width, scene.height)
    tx, ty = targets.positions(t, scene.width, scene.height)
    return sensing.sense_batch(
        scene.arrays,
        scene.discs.r,
        targets.r,
        robot.sensor_table,
        np.ascontiguousarray(where, dtype=float),
        np.ascontiguousarray(dx),
        np.ascontiguousarray(dy),
        np.ascontiguousarray(tx),
        np.ascontiguousarray(ty),
        np.ascontiguousarray(present, dtype=bool),
        as_readings,
        robot.sensor_terms(as_readings),
    )


def sensor_distances(
    scene: Scene,
    robot: Robot,
    pose: F64,
    t: float = 0.0,
    targets: DiscArrays | None = None,
    present: NDArray[np.bool_] | None = None,
) -> F64:
    """Distance seen by every sensor (inf when nothing is in its sector), (B, S).

    Distances are exact at any range (not cut off at the sensor's). targets and present
    default to the scene's own targets, all present.
    """
    targets = scene.targets if targets is None else targets
    present = targets.on if present is None else present
    return sense_scene(scene, robot, frame(pose), t, targets, present, False)


def readings_from_distances(robot: Robot, dist: F64) -> F64:
    """Turn distances into readings: proximity 1 - d/range, or presence 0/1."""
    dist = np.asarray(dist, dtype=float)
    flat = np.ascontiguousarray(dist.reshape(-1, dist.shape[-1]))
    return sensing.readings_of(flat, robot.sensor_table).reshape(dist.shape)


def noisy(
    readings: F64, reliability: F64, rngs: list[np.random.Generator], rows: NDArray[np.intp]
) -> F64:
    """Flip presence readings with probability 1 - reliability, one draw per sensor per frame.

    Only the rows (worlds) listed are drawn for, each from its own generator, so that a world's
    noise does not depend on which other worlds share its batch.
    """
    if np.all(reliability >= 1.0):
        return readings
    out = readings.copy()
    for b in rows:
        flip = rngs[b].random(readings.shape[1]) >= reliability
        out[b] = np.where(flip, 1.0 - out[b], out[b])
    return out
