"""The delivery stage's settings (docs/model.md section 13), read from the config in one place."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from dronego.campaign.schedule import CampaignSettings
from dronego.errors import ConfigError
from dronego.export.settings import MissionSettings
from dronego.fleet.base_settings import BaseSettings
from dronego.fleet.tables import Fleet

#: What a delivery out of range does (config ``delivery.on_shortfall``).
ON_SHORTFALL = ("warn", "error")


@dataclass(frozen=True)
class DeliverySettings:
    """``reach``: how reach is judged (path, load splits, reserve, speed cap: the bases'
    settings); ``schedule``: the campaign's horizon, turnaround, windows and clock;
    ``windows``: ``delivery.windows`` as given (``campaign``, ``daylight``, ``night``, daily
    local windows or None); ``unload_min``: minutes landed at a destination;
    ``on_shortfall``: ``warn`` or ``error``; ``spares_factor``: the fleet's spares (a base's
    flying delivery drones are its delivery drones divided by it); ``missions``: how plans are
    made; ``bbox``: region.bbox (daylight)."""

    reach: BaseSettings
    schedule: CampaignSettings
    windows: Any
    unload_min: float
    on_shortfall: str
    spares_factor: int
    missions: MissionSettings
    bbox: tuple[float, ...] | None = None

    @classmethod
    def from_config(
        cls,
        *,
        reach: Mapping[str, Any],
        delivery: Mapping[str, Any],
        campaign: Mapping[str, Any],
        missions: Mapping[str, Any],
        spares_factor: int,
        bbox: Sequence[float],
        fleet: Fleet,
    ) -> DeliverySettings:
        """From the config's parts: ``reach`` (the fields of
        :meth:`BaseSettings.from_config`, as the rule's params carry them), ``delivery.*``,
        ``campaign`` (hours, turnaround_min, start, timezone, windows), ``missions``,
        ``fleet.spares_factor`` and ``region.bbox``."""
        settings = cls(
            reach=BaseSettings(**reach),
            schedule=CampaignSettings.from_config(campaign, fleet, missions, bbox),
            windows=delivery["windows"],
            unload_min=float(delivery["unload_min"]),
            on_shortfall=str(delivery["on_shortfall"]),
            spares_factor=int(spares_factor),
            missions=MissionSettings.from_config(missions),
            bbox=tuple(float(v) for v in bbox),
        )
        settings.validate()
        return settings

    def validate(self) -> None:
        """Raise :class:`ConfigError` naming the key of a bad setting."""
        if not self.unload_min >= 0:
            raise ConfigError(f"config key delivery.unload_min: {self.unload_min} is not >= 0")
        if self.on_shortfall not in ON_SHORTFALL:
            raise ConfigError(
                f"config key delivery.on_shortfall: {self.on_shortfall!r} is not one of "
                f"{ON_SHORTFALL}"
            )
        if self.spares_factor < 1:
            raise ConfigError(f"config key fleet.spares_factor: {self.spares_factor} is not >= 1")
        self.reach.validate()

    def speed_kmh(self, drone_speed_kmh: float) -> float:
        """The ground speed (km/h) a delivery plan flies at: the drone's, at most
        ``missions.max_speed_ms``."""
        return self.missions.speed_ms(drone_speed_kmh) * 3.6
