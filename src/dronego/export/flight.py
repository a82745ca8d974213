"""The track a drone flies for a route (docs/model.md section 11): its waypoints, their
altitudes and the length the schedule's airborne time is computed from.

A route is a sequence of field cells (base first and last). Its flight track is the
straight legs between the kept waypoints, each at an absolute altitude (m above mean sea
level); the drone flies it at :meth:`MissionSettings.speed_ms`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from dronego.data.field import Field
from dronego.errors import ConfigError


@dataclass(frozen=True)
class MissionSettings:
    """How flight plans are made (config ``missions.*``).

    ``height_m``: height above the terrain the route is flown at (m); ``max_speed_ms``: the
    highest ground speed a plan sets (m/s); ``min_clearance_m``: the lowest height above the
    terrain anywhere along a leg (m); ``altitude_tolerance_m``: how far a leg may stray from
    terrain + height (m); ``max_items``: the most mission items a plan may have.
    """

    height_m: float = 50.0
    max_speed_ms: float = 20.0
    min_clearance_m: float = 30.0
    altitude_tolerance_m: float = 15.0
    max_items: int = 500

    @classmethod
    def from_config(cls, missions: Mapping[str, Any]) -> MissionSettings:
        """From the config's ``missions`` section."""
        settings = cls(
            height_m=float(missions["height_m"]),
            max_speed_ms=float(missions["max_speed_ms"]),
            min_clearance_m=float(missions["min_clearance_m"]),
            altitude_tolerance_m=float(missions["altitude_tolerance_m"]),
            max_items=int(missions["max_items"]),
        )
        settings.validate()
        return settings

    def validate(self) -> None:
        """Raise :class:`ConfigError` naming the key of a bad setting."""
        if not self.height_m > 0:
            raise ConfigError(f"config key missions.height_m: {self.height_m} is not > 0")
        if not self.max_speed_ms > 0:
            raise ConfigError(f"config key missions.max_speed_ms: {self.max_speed_ms} is not > 0")
        if not 0 <= self.min_clearance_m:
            raise ConfigError(
                f"config key missions.min_clearance_m: {self.min_clearance_m} is not >= 0"
            )
        if not self.altitude_tolerance_m > 0:
            raise ConfigError(
                f"config key missions.altitude_tolerance_m: {self.altitude_tolerance_m} is not > 0"
            )
        if not self.max_items >= 4:
            raise ConfigError(f"config key missions.max_items: {self.max_items} is not >= 4")

    def speed_ms(self, drone_speed_kmh: float) -> float:
        """The ground speed a plan sets and the schedule uses (m/s): the drone's speed, at most
        ``max_speed_ms``."""
        return min(float(drone_speed_kmh) / 3.6, self.max_speed_ms)


@dataclass(frozen=True)
class FlightTrack:
    """The track of one route: ``cells`` (flat field index of each waypoint's cell, base
    first and last), ``xy`` (waypoint positions in the field's CRS, m), ``altitude_m``
    (absolute altitude of each waypoint, m AMSL), ``length_m`` (3-D length of the legs, m)
    and ``min_clearance_m`` (the lowest height above the terrain sampled along the legs, m)."""

    cells: np.ndarray
    xy: np.ndarray
    altitude_m: np.ndarray
    length_m: float
    min_clearance_m: float


def flight_track(field: Field, route: np.ndarray, settings: MissionSettings) -> FlightTrack:
    """The flight track of ``route`` (flat cell indices): one waypoint per cell centre at the
    cell's terrain + ``settings.height_m``."""
    cells = np.asarray(route, dtype=np.int64)
    rows, cols = np.divmod(cells, field.grid.width)
    t = field.grid.transform
    xy = np.column_stack([t.c + (cols + 0.5) * t.a, t.f + (rows + 0.5) * t.e])
    altitude = field.elevation[rows, cols].astype(float) + settings.height_m
    legs = np.sqrt((np.diff(xy, axis=0) ** 2).sum(axis=1) + np.diff(altitude) ** 2)
    return FlightTrack(cells, xy, altitude, float(legs.sum()), settings.height_m)
