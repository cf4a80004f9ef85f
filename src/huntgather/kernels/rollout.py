"""The fused episode loop: sense, controller, motors, kinematics and events in one kernel.

Each robot's whole episode runs inside compiled code, robots spread over threads (they are
independent, so the result does not depend on the thread count). The threads are Python
threads each running the compiled kernel on a range of robots with the GIL released; numba's
`prange` ran as fast but took about seven seconds longer to compile. The loop body is the
stepwise Simulator's step, made of the same functions (sensing.sense_robot, control.act,
step.move, step.settle), so the fused and stepwise paths give the same numbers bit for bit.

What it does not do (runner.run_batch falls back to the stepwise Simulator for these): noisy
presence sensors, whose per-world numpy Generators cannot enter compiled code, and
`on_gather: replace`, whose new target places come from the world's Python placer.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from huntgather.kernels.constants import (
    BODY_CLEARANCE,
    COS,
    DONE,
    EV_GATHER,
    REST,
    SIN,
    TH,
    W_CELLS_X,
    W_CELLS_Y,
    W_DISCS_MOVE,
    W_TARGETS_MOVE,
    X,
    Y,
)
from huntgather.kernels.control import Controllers, act
from huntgather.kernels.jit import helper, inlined, loop
from huntgather.kernels.layout import DiscSet, State, WorldArrays
from huntgather.kernels.motion import locate
from huntgather.kernels.nearby import (
    ALL,
    KEEP,
    OBSTACLES,
    TARGETS,
    TURN,
    NearLists,
    forget,
    near_lists,
)
from huntgather.kernels.sensing import group_leads, reading_terms, sense_robot, world_row
from huntgather.kernels.step import cover_start, move, settle
from huntgather.kernels.threads import chunks, pool

F64 = NDArray[np.float64]
I64 = NDArray[np.int64]
#: The body table (layout.body_table) as a tuple of its entries.
Body = tuple[float, ...]


class Schedule(NamedTuple):
    """Which processes sample at each step (sample and hold)."""

    sensors: NDArray[np.bool_]  # (steps, S)
    any_sensor: NDArray[np.bool_]  # (steps,)
    controller: NDArray[np.bool_]  # (steps,)


class Record(NamedTuple):
    """Per-step logs; with on False the arrays are empty and nothing is written."""

    on: bool
    poses: F64  # (B, steps + 1, 3)
    readings: F64  # (B, steps, S)
    outputs: F64  # (B, steps, U)
    motors: F64  # (B, steps, 2)
    rest: F64  # (B, steps)


class EventLog(NamedTuple):
    """Events per robot, up to a capacity; count keeps counting past it."""

    kind: NDArray[np.int8]  # (B, cap): constants.EV_*
    step: I64  # (B, cap)
    # index and count are fields, which a type checker takes for tuple's methods of those names.
    index: I64  # type: ignore[assignment]  # (B, cap): the target gathered, or -1
    xy: F64  # (B, cap, 2): where the robot was
    count: I64  # type: ignore[assignment]  # (B,)


def new_record(on: bool, b: int, steps: int, s: int, u: int) -> Record:
    """Log arrays for B robots over steps (empty when not recording)."""
    n, m = (b, steps) if on else (0, 0)
    return Record(
        on,
        np.empty((n, m + 1 if on else 0, 3)),
        np.empty((n, m, s)),
        np.empty((n, m, u)),
        np.empty((n, m, 2)),
        np.empty((n, m)),
    )


def new_events(b: int, cap: int) -> EventLog:
    """An empty event log for B robots with room for cap events each."""
    return EventLog(
        np.empty((b, cap), dtype=np.int8),
        np.empty((b, cap), dtype=np.int64),
        np.empty((b, cap), dtype=np.int64),
        np.empty((b, cap, 2)),
        np.zeros(b, dtype=np.int64),
    )


@inlined
def any_event(ev: np.ndarray) -> bool:
    """Whether a step's report (see step.settle) holds any event."""
    return ev[0] != 0 or ev[1] != 0 or ev[2] >= 0 or ev[3] != 0


@helper
def log_events(log: EventLog, b: int, ev: np.ndarray, step: int, x: float, y: float) -> None:
    """Append a step's events (see step.settle) for robot b, in the order they happened.

    Events beyond the log's capacity are dropped but counted. (A call, made only for a step
    with events: most steps have none.)
    """
    for code in range(4):
        happened = ev[code] >= 0 if code == EV_GATHER else ev[code] != 0
        if happened:
            n = log.count[b]
            if n < log.kind.shape[1]:
                log.kind[b, n], log.step[b, n] = code, step
                log.index[b, n] = ev[code] if code == EV_GATHER else -1
                log.xy[b, n, 0], log.xy[b, n, 1] = x, y
            log.count[b] = n + 1


@helper
def record_step(
    rec: Record, b: int, k: int, sf: np.ndarray, readings: np.ndarray, out: np.ndarray,
    motors: np.ndarray,
) -> None:  # fmt: skip
    """Log step k of robot b: what it read and did, and where it got to."""
    for i in range(readings.shape[0]):
        rec.readings[b, k, i] = readings[i]
    for u in range(out.shape[0]):
        rec.outputs[b, k, u] = out[u]
    rec.motors[b, k, 0], rec.motors[b, k, 1] = motors[0], motors[1]
    rec.poses[b, k + 1, 0], rec.poses[b, k + 1, 1], rec.poses[b, k + 1, 2] = sf[X], sf[Y], sf[TH]
    rec.rest[b, k] = sf[REST]


class Scratch(NamedTuple):
    """Working arrays for one thread's robots, one at a time."""

    sf: F64  # the robot's float state
    si: I64  # and integer state
    present: NDArray[np.bool_]
    dxs: F64  # disc centres now
    dys: F64
    txs: F64  # target centres now
    tys: F64
    ranges: F64  # the sensors' ranges (their cutoffs)
    inverse: F64  # 1 / range
    presence: NDArray[np.bool_]  # which sensors' readings are presence (sensing.reading)
    leads: NDArray[np.bool_]  # which sensors lead a group (sensing.group_leads)
    readings: F64
    fresh: F64  # what the sensors read this step, before sample and hold
    previous: F64  # unit outputs: the last (recurrence), this step's
    out: F64
    motors: F64
    lists: NearLists  # objects close enough to matter, kept over steps (nearby.NearLists)
    ev: I64  # a step's events
    visited: NDArray[np.bool_]  # coverage cells of the robot being run
    always: bool  # every sensor and the controller sample at every step: no schedule to read


@helper
def copy_rows(
    sf: np.ndarray, si: np.ndarray, present: np.ndarray, to_sf: np.ndarray, to_si: np.ndarray,
    to_present: np.ndarray,
) -> None:  # fmt: skip
    """Copy one robot's state rows (float and integer state, target flags) into others.

    A robot's rows of the batch into the working rows, or back (one compiled copy serves both).
    """
    for i in range(sf.shape[0]):
        to_sf[i] = sf[i]
    for i in range(si.shape[0]):
        to_si[i] = si[i]
    for i in range(present.shape[0]):
        to_present[i] = present[i]


def scratch(
    w: WorldArrays, discs: DiscSet, targets: DiscSet, sens: np.ndarray, ctl: Controllers,
    st: State, timing: Schedule, steps: int, cells_x: int, cells_y: int,
) -> Scratch:  # fmt: skip
    """Working arrays for one range of robots, run one at a time (`drive`) for up to steps steps.

    Coverage is marked in one grid of cells_x by cells_y cells, cleared for each robot (st.visited
    is not used: only the count is kept).
    """
    n_s, n_u, n_d, n_t = sens.shape[0], ctl.bias.shape[1], discs.x0.shape[1], targets.x0.shape[1]
    ranges, inverse, presence = reading_terms(sens)
    return Scratch(
        np.empty(st.sf.shape[1]), np.empty(st.si.shape[1], dtype=np.int64),
        np.empty(st.present.shape[1], dtype=np.bool_), np.empty(n_d), np.empty(n_d),
        np.empty(n_t), np.empty(n_t), ranges, inverse, presence, group_leads(sens, ranges),
        np.empty(n_s), np.empty(n_s),
        np.empty(n_u), np.empty(n_u), np.empty(2),
        near_lists(n_s, max(n_d, n_t), w.seg.shape[1], KEEP, TURN),
        np.empty(4, dtype=np.int64),
        np.empty((cells_x, cells_y), dtype=np.bool_),
        bool(timing.controller[:steps].all() and timing.sensors[:steps].all()),
    )  # fmt: skip


@loop
def drive(
    lo: int, hi: int, w: WorldArrays, discs: DiscSet, targets: DiscSet, sens: np.ndarray,
    bp: Body, ctl: Controllers, timing: Schedule, st: State, rec: Record, log: EventLog,
    steps: int, dt: float, work: Scratch, worlds: np.ndarray,
) -> None:  # fmt: skip
    """The whole episodes of robots lo .. hi - 1, one after the other, for up to `steps` steps.

    Each robot runs from its own start.

    Runs without the GIL, so that threads can share a batch, each range in working arrays of
    its own (`scratch`). Each robot's state is worked on in the scratch copies (no
    cache lines shared between threads) and written back at the end. Robot b runs in world
    worlds[b] (a row of the world, disc and target arrays, which a batch of a few layouts
    holds once).
    """
    sf, si, present, readings, fresh = work.sf, work.si, work.present, work.readings, work.fresh
    dxs, dys, txs, tys, ranges = work.dxs, work.dys, work.txs, work.tys, work.ranges
    inverse, presence = work.inverse, work.presence
    previous, out, motors = work.previous, work.out, work.motors
    lists = work.lists
    n_s = sens.shape[0]
    sens_due, ctl_due, any_due = timing.sensors, timing.controller, timing.any_sensor
    every = work.always
    index, recurrent = ctl.index, ctl.recurrent
    for b in range(lo, hi):
        copy_rows(st.sf[b], st.si[b], st.present[b], sf, si, present)
        readings[:], previous[:], out[:], motors[:] = 0.0, 0.0, 0.0, 0.0
        m0 = m1 = 0.0  # the motor commands, held between the controller's updates
        x, y, c, s = sf[X], sf[Y], sf[COS], sf[SIN]  # the pose, carried from step to step
        forget(lists.made, sens, ALL)
        sf[BODY_CLEARANCE] = 0.0  # the body is tested against the discs afresh
        visited = work.visited
        visited[:, :] = False
        r = worlds[b]  # the robot's world: its row of the world arrays
        width, height = w.wf[r, 0], w.wf[r, 1]
        locate(discs, r, 0.0, width, height, dxs, dys)
        locate(targets, r, 0.0, width, height, txs, tys)
        row = world_row(w, r, dxs, dys, discs.r[r], txs, tys, targets.r[r], present)
        d_move, t_move = w.wi[r, W_DISCS_MOVE] != 0, w.wi[r, W_TARGETS_MOVE] != 0
        weights, bias, mm, threshold = ctl.weights[b], ctl.bias[b], ctl.motors[b], ctl.threshold[b]
        cover_start(sf, si, visited, row.wi, bp)
        if rec.on:
            rec.poses[b, 0, 0], rec.poses[b, 0, 1], rec.poses[b, 0, 2] = sf[X], sf[Y], sf[TH]
        for k in range(steps):
            if si[DONE]:
                break
            if every or any_due[k]:
                sense_robot(
                    x, y, c, s, sens, row, ranges, work.leads, readings if every else fresh,
                    lists, inverse, presence, True,
                )  # fmt: skip
                if not every:  # sample and hold: only the sensors due take the new readings
                    for i in range(n_s):
                        if sens_due[k, i]:
                            readings[i] = fresh[i]
            if every or ctl_due[k]:
                m0, m1 = act(
                    weights, bias, mm, threshold, index, recurrent, readings, previous, out, motors
                )  # fmt: skip
            live = si[DONE] == 0
            x, y, c, s = move(sf, si, m0, m1, bp, dt)
            if d_move:
                locate(discs, r, (k + 1) * dt, width, height, dxs, dys)
                forget(lists.made, sens, OBSTACLES)
            if t_move:
                locate(targets, r, (k + 1) * dt, width, height, txs, tys)
                forget(lists.made, sens, TARGETS)
            settle(sf, si, visited, row, bp, live, k + 1, dt, c, s, work.ev, not d_move)
            if any_event(work.ev):
                log_events(log, b, work.ev, k + 1, sf[X], sf[Y])
                if work.ev[EV_GATHER] >= 0:
                    forget(lists.made, sens, TARGETS)
            if rec.on:
                record_step(rec, b, k, sf, readings, out, motors)
        copy_rows(sf, si, present, st.sf[b], st.si[b], st.present[b])


def rollout(
    w: WorldArrays, discs: DiscSet, targets: DiscSet, sens: np.ndarray, bp: np.ndarray,
    ctl: Controllers, timing: Schedule, st: State, rec: Record, log: EventLog, steps: int,
    dt: float, worlds: np.ndarray | None = None,
) -> None:  # fmt: skip
    """Every robot's episode, in parallel over robots (kernels.set_threads sets how many).

    Robot b runs in row worlds[b] of the world arrays w, discs and targets (default: row b).
    Robots are independent, so each gets the same result whichever thread runs it.
    """
    cells = int(w.wi[:, W_CELLS_X].max(initial=0)), int(w.wi[:, W_CELLS_Y].max(initial=0))
    rows = np.arange(st.sf.shape[0]) if worlds is None else np.asarray(worlds, dtype=np.int64)
    body = tuple(float(v) for v in bp)  # a tuple of numbers: held in registers, not reloaded
    args = (w, discs, targets, sens, body, ctl, timing, st, rec, log, steps, dt)
    parts = chunks(st.sf.shape[0])

    def run_part(part: tuple[int, int]) -> None:
        work = scratch(w, discs, targets, sens, ctl, st, timing, steps, *cells)
        lo, hi = part
        drive(lo, hi, *args, work, rows)

    if len(parts) == 1:
        run_part(parts[0])
    else:
        list(pool().map(run_part, parts))
