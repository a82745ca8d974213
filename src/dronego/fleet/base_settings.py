"""Settings of the bases stage (docs/model.md section 5), read from the config in one place."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from dronego.errors import ConfigError
from dronego.fleet.tables import RANGE_MODELS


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

    @classmethod
    def from_config(cls, config: Mapping[str, Any]) -> BaseSettings:
        """The settings of a whole config: ``bases.*``, ``seed``, ``fleet.range_model`` and
        ``fleet.tight_margin_km``."""
        bases, fleet = config["bases"], config["fleet"]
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
        if self.max_reweights < 0:
            raise ConfigError(f"config key bases.max_reweights: {self.max_reweights} is negative")
