"""The world file (``worlds/*.yaml``): arena, obstacles, targets, start pose.

Coordinates are metres in the world frame (origin at the arena's lower-left corner,
x to the right, y up); angles in the file are degrees.

Dynamic objects (discs and targets) either move with a constant ``velocity`` and
bounce off the arena walls, or follow ``waypoints`` at ``speed``: the closed loop
``(x, y)``, ``waypoints[0]``, ..., ``waypoints[-1]`` and back to ``(x, y)``, forever.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from typing import TYPE_CHECKING, Annotated, Any, Literal, Self

from pydantic import ConfigDict, Field, field_validator, model_validator

from huntgather.config.base import ConfigModel, Coordinate, Point, read_yaml, validate
from huntgather.config.errors import FieldProblem
from huntgather.config.limits import bounded, bounded_int
from huntgather.files import by_name

__all__ = [
    "ArenaConfig",
    "DiscObstacle",
    "Obstacle",
    "PolygonObstacle",
    "RandomConfig",
    "SegmentObstacle",
    "StartConfig",
    "TargetConfig",
    "WorldConfig",
    "load_world_config",
]

_EPS = 1e-9

Side = Annotated[float, bounded("arena")]
Radius = Annotated[float, bounded("object_radius")]
Speed = Annotated[float, bounded("speed")]
Angle = Annotated[float, bounded("angle")]
RandomCount = Annotated[int, bounded_int("random_objects")]
_VelocityComponent = Annotated[float, bounded("velocity")]
Velocity = tuple[_VelocityComponent, _VelocityComponent] | None
Waypoints = Annotated[list[Point], Field(min_length=1)] | None


class ArenaConfig(ConfigModel):
    """The rectangular arena ``[0, width] × [0, height]``, in metres."""

    width: Side = 4.0
    height: Side = 4.0

    def bounds(self, strict: bool = False) -> str:
        """Describe the arena for messages, e.g. ``"0 ≤ x ≤ 4, 0 ≤ y ≤ 4"``."""
        le = "<" if strict else "≤"
        return f"0 {le} x {le} {self.width:g}, 0 {le} y {le} {self.height:g}"


class _Moving:
    """Motion checks shared by discs and targets (fields are declared on each model)."""

    if TYPE_CHECKING:  # the fields these checks read, as each model declares them
        x: float
        y: float
        velocity: tuple[float, float] | None
        waypoints: list[tuple[float, float]] | None

    @property
    def dynamic(self) -> bool:
        """True when the object moves (a velocity or waypoints is given)."""
        return self.velocity is not None or self.waypoints is not None

    @model_validator(mode="after")
    def _check_motion(self) -> Self:
        if self.velocity is not None and self.waypoints is not None:
            raise ValueError("give either velocity or waypoints, not both")
        if self.waypoints is not None and len({(self.x, self.y), *self.waypoints}) < 2:
            raise FieldProblem(
                ("waypoints",), "expected at least one point other than (x, y) for a loop"
            )
        return self


class DiscObstacle(_Moving, ConfigModel):
    """A disc-shaped obstacle (static, or dynamic with velocity or waypoints)."""

    shape: Literal["disc"]
    x: Coordinate
    y: Coordinate
    radius: Radius
    velocity: Velocity = None
    waypoints: Waypoints = None
    speed: Speed = 0.1


class SegmentObstacle(ConfigModel):
    """A straight wall from ``from`` to ``to`` (``start``/``end`` in Python)."""

    model_config = ConfigDict(populate_by_name=True)

    shape: Literal["segment"]
    start: Point = Field(alias="from")
    end: Point = Field(alias="to")

    @model_validator(mode="after")
    def _check_length(self) -> SegmentObstacle:
        if math.dist(self.start, self.end) <= _EPS:
            raise ValueError(
                f"'from' and 'to' are the same point {_pt(self.start)}; "
                "expected a segment of length > 0"
            )
        return self


class PolygonObstacle(ConfigModel):
    """A convex polygon; its points are stored counter-clockwise."""

    shape: Literal["polygon"]
    points: Annotated[list[Point], Field(min_length=3)]

    @field_validator("points")
    @classmethod
    def _convex_ccw(cls, points: list[tuple[float, float]]) -> list[tuple[float, float]]:
        n = len(points)
        for i in range(n):
            if math.dist(points[i], points[(i + 1) % n]) <= _EPS:
                raise ValueError(
                    f"points[{i}] and points[{(i + 1) % n}] are the same point; "
                    "expected distinct corners"
                )
        crosses = []
        turning = 0.0
        for i in range(n):
            ax, ay = points[i - 1]
            bx, by = points[i]
            cx, cy = points[(i + 1) % n]
            ux, uy, vx, vy = bx - ax, by - ay, cx - bx, cy - by
            cross = ux * vy - uy * vx
            if abs(cross) <= 1e-12 * math.hypot(ux, uy) * math.hypot(vx, vy):
                raise ValueError(
                    f"points[{i}] lies on the line through its neighbours; "
                    "expected a convex polygon with no straight corners"
                )
            crosses.append(cross)
            turning += math.atan2(cross, ux * vx + uy * vy)
        if not (all(c > 0 for c in crosses) or all(c < 0 for c in crosses)) or (
            abs(abs(turning) - 2 * math.pi) > 1e-6
        ):
            raise ValueError("expected the corners of a convex polygon, in order around it")
        return list(points) if crosses[0] > 0 else list(reversed(points))


Obstacle = Annotated[DiscObstacle | SegmentObstacle | PolygonObstacle, Field(discriminator="shape")]
"""Any obstacle; the ``shape`` key selects the kind."""


class TargetConfig(_Moving, ConfigModel):
    """A target (a ball to gather): a disc, static or dynamic."""

    x: Coordinate
    y: Coordinate
    radius: Radius = 0.04
    velocity: Velocity = None
    waypoints: Waypoints = None
    speed: Speed = 0.1


class StartConfig(ConfigModel):
    """The robot's start pose (axle midpoint); heading in degrees, counter-clockwise from +x."""

    x: Coordinate = 0.5
    y: Coordinate = 0.5
    heading_deg: Angle = 45.0

    @property
    def heading(self) -> float:
        """The heading in radians."""
        return math.radians(self.heading_deg)

    @property
    def pose(self) -> tuple[float, float, float]:
        """``(x, y, heading)`` with the heading in radians."""
        return (self.x, self.y, self.heading)


class RandomConfig(ConfigModel):
    """Extra objects placed at random (from the run's seed) in addition to the fixed ones."""

    obstacles: RandomCount = 0
    targets: RandomCount = 0
    obstacle_radius: tuple[Radius, Radius] = (0.1, 0.3)
    target_radius: Radius = 0.04
    clearance: Annotated[float, bounded("clearance")] = 0.3
    polygons: Annotated[bool, Field(strict=True)] = False

    @model_validator(mode="after")
    def _check_radius_range(self) -> RandomConfig:
        low, high = self.obstacle_radius
        if low > high:
            raise FieldProblem(
                ("obstacle_radius",),
                f"expected [min, max] with min <= max, got [{low:g}, {high:g}]",
            )
        return self


class WorldConfig(ConfigModel):
    """A whole world file."""

    name: Annotated[str, Field(strict=True)] | None = None
    arena: ArenaConfig = ArenaConfig()
    obstacles: list[Obstacle] = Field(default_factory=list)
    targets: list[TargetConfig] = Field(default_factory=list)
    start: StartConfig = StartConfig()
    random: RandomConfig | None = None
    gather: Literal["rest", "touch"] = "rest"
    on_gather: Literal["remove", "replace"] = "remove"
    end_on_collision: Annotated[bool, Field(strict=True)] = False
    walls: Annotated[bool, Field(strict=True)] = True

    @model_validator(mode="after")
    def _check_inside(self) -> WorldConfig:
        arena = self.arena
        sx, sy = self.start.x, self.start.y
        if not (0 < sx < arena.width and 0 < sy < arena.height):
            raise FieldProblem(
                ("start",),
                f"expected a position inside the arena ({arena.bounds(strict=True)}), "
                f"got {_pt((sx, sy))}",
            )
        for i, obstacle in enumerate(self.obstacles):
            _check_object(arena, ("obstacles", i, obstacle.shape), obstacle)
        for i, target in enumerate(self.targets):
            _check_object(arena, ("targets", i), target)
        return self

    @model_validator(mode="after")
    def _check_random_fits(self) -> WorldConfig:
        """Random objects that could never be placed, whatever the seed, are refused here."""
        spec, side = self.random, min(self.arena.width, self.arena.height)
        if spec is None:
            return self
        smallest = {"obstacles": spec.obstacle_radius[0], "targets": spec.target_radius}
        for key, radius in smallest.items():
            if getattr(spec, key) and 2 * (radius + spec.clearance) >= side:
                raise FieldProblem(
                    ("random", key),
                    f"a random {key[:-1]} of radius {radius:g} m with clearance "
                    f"{spec.clearance:g} m does not fit in the {self.arena.width:g} m x "
                    f"{self.arena.height:g} m arena",
                )
        return self


def _pt(point: tuple[float, float]) -> str:
    """Format a point for messages."""
    return f"({point[0]:g}, {point[1]:g})"


def _inside(arena: ArenaConfig, point: tuple[float, float], margin: float = 0.0) -> bool:
    """True when a disc of radius ``margin`` at ``point`` fits in the arena."""
    x, y = point
    return (
        margin - _EPS <= x <= arena.width - margin + _EPS
        and margin - _EPS <= y <= arena.height - margin + _EPS
    )


def _check_object(arena: ArenaConfig, loc: tuple[str | int, ...], obj: object) -> None:
    """Raise a FieldProblem at ``loc`` when a fixed object leaves the arena."""
    where = f"inside the arena ({arena.bounds()})"
    if isinstance(obj, SegmentObstacle):
        for key, point in (("from", obj.start), ("to", obj.end)):
            if not _inside(arena, point):
                raise FieldProblem((*loc, key), f"expected a point {where}, got {_pt(point)}")
        return
    if isinstance(obj, PolygonObstacle):
        for k, point in enumerate(obj.points):
            if not _inside(arena, point):
                raise FieldProblem(
                    (*loc, "points", k), f"expected a corner {where}, got {_pt(point)}"
                )
        return
    assert isinstance(obj, DiscObstacle | TargetConfig)
    kind = "obstacle" if isinstance(obj, DiscObstacle) else "target"
    if not _inside(arena, (obj.x, obj.y), obj.radius):
        raise FieldProblem(
            loc,
            f"expected the {kind} (radius {obj.radius:g}) to lie {where}, "
            f"got centre {_pt((obj.x, obj.y))}",
        )
    for k, point in enumerate(obj.waypoints or []):
        if not _inside(arena, point, obj.radius):
            raise FieldProblem(
                (*loc, "waypoints", k),
                f"expected a point {where} with room for radius {obj.radius:g}, got {_pt(point)}",
            )


def load_world_config(source: str | os.PathLike[str] | Mapping[str, Any]) -> WorldConfig:
    """Read and validate a world file (or mapping).

    Args:
        source: Path to a YAML file, or an already-parsed mapping.

    Returns:
        The validated world.

    Raises:
        ConfigError: The file is missing, not YAML, or does not describe a valid world.
    """
    data, label = read_yaml(by_name("worlds", source), allow_empty=False)
    return validate(WorldConfig, data, label)
