"""How flight plans are made (config ``missions.*``): :class:`MissionSettings`, apart from
the flight-plan code (:mod:`dronego.export.flight`, which re-exports it) so that reading the
config needs no raster or numba import (the workflow reads it in every job)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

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
