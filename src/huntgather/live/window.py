"""The live window: a thin pygame loop around a LiveSession.

Each frame reads the events (mode keys, joystick buttons, joysticks coming and going), the held
keys and the joystick's axes, turns them into a drive (graded wheel targets, a plain command or
nothing) through the bindings, advances the session by the real time that passed, and draws;
every VIDEO_EVERY-th frame goes to the video, if one is being made. Everything else lives in
`controls` (the bindings), `graded` (keys and stick to wheel targets), `session` (the
simulation and learning) and `render` (the drawing).
"""

from __future__ import annotations

import inspect
import os
import sys
import time
from collections.abc import Callable, Iterable
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, Protocol

os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import pygame

from huntgather.live.graded import DriveInput
from huntgather.live.help_card import help_lines, teaching_tips
from huntgather.live.render import Renderer, rgb_array
from huntgather.plots.video import VideoWriter

HEADLESS_DRIVERS = ("dummy", "offscreen")
SPEEDS = {"speed-0.25": 0.25, "speed-1": 1.0, "speed-4": 4.0}
#: How long a status message (e.g. "saved ...") stays on screen, wall seconds.
MESSAGE_SECONDS = 4.0
#: Seconds of demonstration the undo key takes back.
UNDO_SECONDS = 3.0
#: A video keeps every this many window frames (60 frames/s -> 15).
VIDEO_EVERY = 4
STICK_LOST = "joystick lost: the stick reads as centred"
STICK_FAULT = "the stick reads NaN or out of range: read as centred"
PLAIN_ONLY = "this session takes the five plain commands only: plain keys, no stick driving"


def takes_graded(session) -> bool:
    """Whether the session's advance takes graded wheel targets as its drive.

    It does when it says so (`takes_graded`), or when its advance's second parameter is the drive
    (not a command).
    """
    said = getattr(session, "takes_graded", None)
    if said is not None:
        return bool(said)
    try:
        params = list(inspect.signature(session.advance).parameters)
    except (TypeError, ValueError):
        return False
    return len(params) > 1 and params[1] == "drive"


class NoDisplay(RuntimeError):
    """There is no display to open a window on."""


class Joystick(Protocol):
    """What the loop reads from a joystick (pygame's, or a test's stand-in)."""

    def get_name(self) -> str:
        """The stick's name, as it reports itself."""

    def get_numaxes(self) -> int:
        """How many axes the stick has."""

    def get_axis(self, i: int) -> float:
        """Axis i's position, in [-1, 1]."""

    def get_numbuttons(self) -> int:
        """How many buttons the stick has."""

    def get_button(self, i: int) -> bool:
        """Whether button i is held."""


def open_window(size: tuple[int, int], title: str = "huntgather drive") -> pygame.Surface:
    """Open (or reuse) the window; NoDisplay with one clear line when there is no display."""
    driver = os.environ.get("SDL_VIDEODRIVER", "").strip().lower()
    has_display = os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    if sys.platform.startswith("linux") and driver not in HEADLESS_DRIVERS and not has_display:
        raise NoDisplay(
            "no display: DISPLAY and WAYLAND_DISPLAY are not set "
            "(set SDL_VIDEODRIVER=dummy to run headless)"
        )
    try:
        pygame.display.init()
        surface = pygame.display.get_surface()
        if surface is None or surface.get_size() != tuple(size):
            surface = pygame.display.set_mode(size)
        pygame.display.set_caption(title)
    except pygame.error as exc:
        pygame.display.quit()
        raise NoDisplay(f"no display: {exc}") from None
    return surface


def pygame_quit() -> None:
    """Close the window and shut pygame down (safe to call more than once)."""
    pygame.quit()


def _beside_recording(session, stem: str, suffix: str) -> Path:
    """A new file <stem>-<UTC time><suffix> beside the recording (or in the working directory).

    Numbered -2, -3 ... rather than overwrite a file.
    """
    recording = getattr(session, "recording", None)
    where = Path(recording).parent if recording else Path.cwd()
    name = f"{stem}-{datetime.now(UTC).strftime('%Y%m%dT%H%M%SZ')}"
    path, n = where / f"{name}{suffix}", 2
    while path.exists():
        path, n = where / f"{name}-{n}{suffix}", n + 1
    return path


def _saved_path(session) -> Path:
    """controller-<UTC time>.yaml beside the recording, or in the working directory."""
    return _beside_recording(session, "controller", ".yaml")


def _key_reader(bindings) -> Callable[[], set[str]]:
    """Held keys, as pygame.key.name spells them, among the keys the bindings use."""
    codes: dict[str, int] = {}
    for name in {*bindings.drive, *bindings.mode}:
        try:
            codes[name] = pygame.key.key_code(name)
        except (ValueError, pygame.error):
            continue  # not a single key (e.g. a chord): only usable as a key press

    def pressed() -> set[str]:
        state = pygame.key.get_pressed()
        return {name for name, code in codes.items() if state[code]}

    return pressed


def _first_joystick() -> Joystick | None:
    try:
        pygame.joystick.init()
        if pygame.joystick.get_count():
            return pygame.joystick.Joystick(0)
    except pygame.error:
        pass
    return None


def _action(event: pygame.event.Event, bindings) -> str | None:
    """The window action an event asks for, if any."""
    if event.type == pygame.QUIT:
        return "quit"
    if event.type == pygame.KEYDOWN:
        name = pygame.key.name(event.key).lower()  # as bindings spell it
        if getattr(event, "mod", 0) & pygame.KMOD_CTRL and f"ctrl+{name}" in bindings.mode:
            return bindings.mode[f"ctrl+{name}"]
        return bindings.mode.get(name)
    if event.type == pygame.JOYBUTTONDOWN:
        return bindings.joystick.buttons.get(event.button)
    return None


def _save(session) -> str:
    """Save the controller (and the best weights kept so far, if the session keeps them)."""
    path = session.save_controller(_saved_path(session))
    save_best = getattr(session, "save_best", None)
    if save_best is None:
        return f"saved {path}"
    best = save_best(path.with_name(f"{path.stem}-best{path.suffix}"))
    return f"saved {path}" + (f" and {best}" if best else "")


def _screenshot(session, renderer: Renderer) -> str:
    """The frame on screen as a PNG beside the recording; the path is printed too."""
    path = _beside_recording(session, "screenshot", ".png")
    pygame.image.save(renderer.surface, str(path))
    print(f"screenshot: {path}", flush=True)
    return f"screenshot: {path}"


def _missing(what: str) -> str:
    return f"{what} is not available in this session"


def _apply(action: str, session, renderer: Renderer, drive: DriveInput) -> None:
    """Carry out a pressed action (quit and the held take-over are the loop's)."""
    if action in ("teach", "watch"):
        session.set_mode(action)
    elif action == "toggle-mode":
        session.toggle_mode()
    elif action == "pause":
        session.toggle_pause()
    elif action == "reset":
        session.reset()
    elif action in SPEEDS:
        session.set_speed(SPEEDS[action])
    elif action == "help":
        renderer.show_help = not renderer.show_help
    elif action == "save":
        renderer.message = _save(session)
    elif action == "new-round":
        new_round = getattr(session, "new_round", None)
        if new_round is None:
            renderer.message = _missing("a new round")
        else:
            new_round()
            drive.keys.reset()
            renderer.message = f"round {getattr(session, 'round', '')}".strip()
    elif action == "undo":
        undo = getattr(session, "undo", None)
        if undo is None:
            renderer.message = _missing("undo")
        else:
            undo(UNDO_SECONDS)
            renderer.message = f"undone: the last {UNDO_SECONDS:g} s of teaching"
    elif action == "screenshot":
        renderer.message = _screenshot(session, renderer)
    elif action == "view":
        renderer.view = "map" if renderer.view_now(session) == "robot" else "robot"
    elif action == "keys":
        if takes_graded(session):
            renderer.message = f"keys: {drive.toggle()}"
        else:
            renderer.message = PLAIN_ONLY


def _stick_input(stick: Joystick, bindings, buttons: list[int]) -> tuple[tuple, bool]:
    """The stick's (turn, forward) axes and whether take-over is held.

    Raises pygame.error when the stick has gone.
    """
    js = bindings.joystick
    n_axes, n_buttons = stick.get_numaxes(), stick.get_numbuttons()
    x = stick.get_axis(js.turn_axis) if js.turn_axis < n_axes else 0.0
    y = stick.get_axis(js.forward_axis) if js.forward_axis < n_axes else 0.0
    held = any(stick.get_button(b) for b in buttons if b < n_buttons)
    return (x, y), held


def run_window(
    session,
    bindings,
    max_seconds: float | None = None,
    fps: int = 60,
    clock: Any = None,
    on_frame: Callable[[int, Any, pygame.Surface], Any] | None = None,
    pressed: Callable[[], Iterable[str]] | None = None,
    joystick: Joystick | bool | None = True,
    renderer: Renderer | None = None,
    view: str | None = None,
    keys: str | None = None,
    video: VideoWriter | None = None,
) -> dict[str, float]:
    """Run the window until quit (or max_seconds of simulated time); returns frame statistics.

    The session is closed and pygame shut down however the loop ends.

    Args:
        session: a LiveSession (or a RobotSession: a robot through the bridge, no map).
        bindings: controls.Bindings.
        max_seconds: stop after this much simulated time; None: only on quit.
        fps: frame rate cap.
        clock: anything with pygame.time.Clock's `tick(fps) -> milliseconds` (tests pass a fake
            one for exact steps); default a pygame clock.
        on_frame: called after each frame as on_frame(frame_number, session, surface); a return
            value of False stops the loop.
        pressed: returns the names of the keys held now; default: pygame.key.get_pressed.
        joystick: a joystick (or stand-in) to read; True: the first one pygame finds, and any
            plugged in later; None: none.
        renderer: the Renderer to draw with; default one for the session's world and robot.
        view: the arena's view ("map", "robot" or "auto"); None: the renderer's.
        keys: the keyboard's scheme ("graded" or "plain"); None: the bindings'.
        video: a VideoWriter that gets every VIDEO_EVERY-th frame; closed when the loop ends
            (what was recorded is kept however it ends).

    Returns:
        {frames, sim_seconds, wall_seconds, fps, realtime_factor, video_frames}.
    """
    frames, sim_seconds, started = 0, 0.0, time.perf_counter()
    try:
        renderer = renderer or Renderer(session.world, session.robot)
        if view is not None:
            renderer.view = view
        graded = takes_graded(session)
        drive_input = DriveInput(bindings, keys if graded else "plain")
        renderer.drive = drive_input
        screen = open_window(renderer.size)  # no pygame.init(): the mixer is not wanted
        renderer.help = help_lines(bindings)
        renderer.tips = teaching_tips(bindings)
        help_keys = [k for k, a in bindings.mode.items() if a == "help"]
        renderer.hint = f"{help_keys[0]}: help" if help_keys else ""
        held_keys = pressed or _key_reader(bindings)
        hot_plug = joystick is True
        stick = _first_joystick() if joystick is True else joystick or None
        takeover_keys = {k for k, a in bindings.mode.items() if a == "takeover"}
        takeover_buttons = [b for b, a in bindings.joystick.buttons.items() if a == "takeover"]
        clock = clock or pygame.time.Clock()
        clock.tick(fps)
        message, message_until, told = "", 0.0, set()

        def tell_once(text: str) -> None:
            if text not in told:
                told.add(text)
                renderer.message = text

        if not graded:
            tell_once(PLAIN_ONLY)

        while True:
            actions = []
            for event in pygame.event.get():
                if hot_plug and event.type == pygame.JOYDEVICEADDED and stick is None:
                    stick = pygame.joystick.Joystick(event.device_index)
                elif hot_plug and event.type == pygame.JOYDEVICEREMOVED and stick is not None:
                    stick = _first_joystick()
                    if stick is None:
                        tell_once(STICK_LOST)
                actions.append(_action(event, bindings))
            if "quit" in actions:
                break
            for action in filter(None, actions):
                _apply(action, session, renderer, drive_input)
            if renderer.message != message:  # a new status line: show it for a while
                message, message_until = renderer.message, time.perf_counter() + MESSAGE_SECONDS
            elif message and time.perf_counter() > message_until:
                renderer.message = message = ""

            held = set(held_keys())
            takeover, axes = bool(held & takeover_keys), None
            if stick is not None:
                try:
                    axes, stick_takeover = _stick_input(stick, bindings, takeover_buttons)
                    name = stick.get_name()
                except pygame.error:  # unplugged between events: read as centred
                    stick, stick_takeover, name = None, False, None
                    tell_once(STICK_LOST)
                takeover = takeover or stick_takeover
            renderer.joystick = name if stick is not None else None

            real_dt = clock.tick(fps) / 1000.0
            # the keyboard wins over the stick; a plain-only session gets no stick drive
            drive = drive_input.update(held, real_dt, axes if graded else None)
            if drive_input.stick_fault:
                drive_input.stick_fault = False
                tell_once(STICK_FAULT)
            if max_seconds is not None:
                real_dt = min(real_dt, (max_seconds - sim_seconds) / session.speed)
            step = getattr(session, "dt", None) or session.sim.dt
            sim_seconds += session.advance(max(real_dt, 0.0), drive, takeover) * step

            screen.blit(renderer.frame(session), (0, 0))
            pygame.display.flip()
            frames += 1
            if video is not None and frames % VIDEO_EVERY == 1:
                video.append(rgb_array(screen))
            if on_frame is not None and on_frame(frames, session, screen) is False:
                break
            if max_seconds is not None and sim_seconds >= max_seconds - 1e-9:
                break
    finally:
        wall = time.perf_counter() - started
        try:
            session.close()
        finally:
            try:
                if video is not None:
                    video.close()
            finally:
                pygame.quit()
    return {
        "frames": frames,
        "sim_seconds": round(sim_seconds, 6),
        "wall_seconds": round(wall, 6),
        "fps": frames / wall if wall > 0 else 0.0,
        "realtime_factor": sim_seconds / wall if wall > 0 else 0.0,
        "video_frames": video.frames if video is not None else 0,
    }
