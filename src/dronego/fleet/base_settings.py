"""Settings of the bases stage (docs/model.md section 5), read from the config in one place."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from dronego.errors import ConfigError
from dronego.export.settings import MissionSettings
from dronego.fleet.tables import RANGE_MODELS

#: How a base-to-destination distance is measured (config ``delivery.path``).
PATHS = ("flown", "straight")


@dataclass(frozen=True)
class BaseSettings:
    """How the bases are placed.

    ``range_model``: the reach model that judges each destination (``fleet.range_model``);
    ``k_max``: largest number of bases tried; ``road_points``: road cells sampled as k-means
    points; ``destination_weight``: the destinations together weigh this many times all
    road points; ``weight_growth`` (> 1) and ``max_reweights``: the reweighting while a
    destination is out of reach of its centroid; ``seed``: of the road sample and k-means;
    ``n_init``: k-means restarts (``bases.kmeans_n_init``); ``tight_margin_km``: a reach
    margin below this (km) is flagged tight (``fleet.tight_margin_km``).

    How reach is judged (docs/model.md section 13; the defaults here are the paper's reading,
    :meth:`from_config` reads the config's): ``path``: ``straight`` (geodesic) or ``flown``
    (the path as flown round the no-fly zones, 3-D); ``split_loads``: whether a day's demand
    may be split into several sorties; ``reserve_share``: battery share left after a
    delivery sortie; ``max_speed_ms``: the ranges' speed cap (m/s; None: the catalogue
    speed); ``mdc_factor``: MDC = k * MPC; ``height_m``, ``min_clearance_m``,
    ``altitude_tolerance_m``: how the path is flown (config ``missions``).
    """

    range_model: str
    k_max: int
    road_points: int
    destination_weight: float
    weight_growth: float
    max_reweights: int
    seed: int
    n_init: int = 10
    tight_margin_km: float = 1.0
    path: str = "straight"
    split_loads: bool = False
    reserve_share: float = 0.0
    max_speed_ms: float | None = None
    mdc_factor: float = 1.3
    height_m: float = 50.0
    min_clearance_m: float = 30.0
    altitude_tolerance_m: float = 15.0

    @classmethod
    def from_config(cls, config: Mapping[str, Any]) -> BaseSettings:
        """The settings of a whole config: ``bases.*``, ``seed``, ``fleet.range_model``,
        ``range_speed``, ``mdc_factor`` and ``tight_margin_km``, ``delivery.path``,
        ``split_loads`` and ``reserve_share``, and ``missions`` (speed cap, height,
        clearance, tolerance)."""
        bases, fleet = config["bases"], config["fleet"]
        delivery, missions = config["delivery"], config["missions"]
        settings = cls(
            range_model=str(fleet["range_model"]),
            k_max=int(bases["k_max"]),
            road_points=int(bases["road_points"]),
            destination_weight=float(bases["destination_weight"]),
            weight_growth=float(bases["weight_growth"]),
            max_reweights=int(bases["max_reweights"]),
            seed=int(config["seed"]),
            n_init=int(bases["kmeans_n_init"]),
            tight_margin_km=float(fleet["tight_margin_km"]),
            path=str(delivery["path"]),
            split_loads=bool(delivery["split_loads"]),
            reserve_share=float(delivery["reserve_share"]),
            max_speed_ms=float(missions["max_speed_ms"])
            if fleet["range_speed"] == "flown"
            else None,
            mdc_factor=float(fleet["mdc_factor"]),
            height_m=float(missions["height_m"]),
            min_clearance_m=float(missions["min_clearance_m"]),
            altitude_tolerance_m=float(missions["altitude_tolerance_m"]),
        )
        settings.validate()
        return settings

    def validate(self) -> None:
        """Raise :class:`ConfigError` naming the key of a bad setting."""
        if self.range_model not in RANGE_MODELS:
            raise ConfigError(
                f"config key fleet.range_model: {self.range_model!r} is not one of {RANGE_MODELS}"
            )
        for key, value in (
            ("k_max", self.k_max),
            ("road_points", self.road_points),
            ("kmeans_n_init", self.n_init),
        ):
            if value < 1:
                raise ConfigError(f"config key bases.{key}: {value} is not at least 1")
        if not self.destination_weight > 0:
            raise ConfigError(
                f"config key bases.destination_weight: {self.destination_weight} is not > 0"
            )
        if not self.weight_growth > 1:
            raise ConfigError(f"config key bases.weight_growth: {self.weight_growth} is not > 1")
        if self.path not in PATHS:
            raise ConfigError(f"config key delivery.path: {self.path!r} is not one of {PATHS}")
        if not 0 <= self.reserve_share < 1:
            raise ConfigError(
                f"config key delivery.reserve_share: {self.reserve_share} is not in [0, 1)"
            )
        if self.max_speed_ms is not None and not self.max_speed_ms > 0:
            raise ConfigError(f"config key missions.max_speed_ms: {self.max_speed_ms} is not > 0")
        if self.max_reweights < 0:
            raise ConfigError(f"config key bases.max_reweights: {self.max_reweights} is negative")

    def missions(self) -> MissionSettings:
        """How the paths are flown: height, clearance and tolerance (the speed cap is the
        ranges' or the plans' default)."""
        return MissionSettings(
            height_m=self.height_m,
            max_speed_ms=self.max_speed_ms or MissionSettings.max_speed_ms,
            min_clearance_m=self.min_clearance_m,
            altitude_tolerance_m=self.altitude_tolerance_m,
        )
