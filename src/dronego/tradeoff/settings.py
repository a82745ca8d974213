"""The trade-off sweep's settings (config ``tradeoff``, docs/model.md section 14), checked
from the config alone so that a bad key stops the run before anything runs."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass, replace
from typing import Any

from dronego.errors import ConfigError
from dronego.fleet.base_settings import BaseSettings

#: The container fills ``fleet.fill`` may ship.
FILLS = ("paper", "recommended")


@dataclass(frozen=True)
class TradeoffSettings:
    """``min_supporting_days``: the stock floor (days) a mix must keep; ``step_drones``:
    flying reconnaissance drones added per step (their spares added too);
    ``max_drones``: the most flying reconnaissance drones a base's sweep goes to (None: up
    to the stock floor or a full container); ``target``: the share of a base's reach the
    recommendation films soonest; ``time_limit_s`` and ``iteration_limit``: the solver of
    each base's sweep pool; ``k``: the numbers of bases compared (empty: 1 to
    ``bases.k_max``, :func:`check_tradeoff`)."""

    min_supporting_days: float = 30.0
    step_drones: int = 2
    max_drones: int | None = 4
    target: float = 0.8
    time_limit_s: float = 5.0
    iteration_limit: int | None = None
    k: tuple[int, ...] = (1, 2, 3)

    def __post_init__(self) -> None:
        if not self.min_supporting_days >= 0:
            raise ConfigError(
                f"config key tradeoff.min_supporting_days: {self.min_supporting_days} is not "
                ">= 0 (days of stock a container mix must keep)"
            )
        if self.step_drones < 1:
            raise ConfigError(
                f"config key tradeoff.step_drones: {self.step_drones} is not >= 1 (flying "
                "reconnaissance drones added per step)"
            )
        if self.max_drones is not None and self.max_drones < 1:
            raise ConfigError(f"config key tradeoff.max_drones: {self.max_drones} is not >= 1")
        if not 0 < self.target <= 1:
            raise ConfigError(f"config key tradeoff.target: {self.target} is not in (0, 1]")
        if not self.time_limit_s > 0:
            raise ConfigError(f"config key tradeoff.time_limit_s: {self.time_limit_s} is not > 0")
        if any(k < 1 for k in self.k) or len(set(self.k)) != len(self.k):
            raise ConfigError(
                f"config key tradeoff.k: {list(self.k)} is not a list of distinct numbers of "
                "bases >= 1"
            )

    @classmethod
    def from_config(cls, tradeoff: Mapping[str, Any]) -> TradeoffSettings:
        """From the config's ``tradeoff`` section, or the keys of it a rule passes (the
        others keep their defaults: the schema gives every key, checked at start-up by
        :func:`check_tradeoff`)."""
        given = dict(tradeoff)
        casts = {
            "min_supporting_days": float,
            "step_drones": int,
            "max_drones": lambda v: None if v is None else int(v),
            "target": float,
            "time_limit_s": float,
            "iteration_limit": lambda v: None if v is None else int(v),
            "k": lambda v: () if v is None else tuple(int(k) for k in v),
        }
        unknown = sorted(set(given) - set(casts))
        if unknown:
            raise ConfigError(f"config keys tradeoff.{unknown[0]}: not a trade-off setting")
        return cls(**{key: casts[key](value) for key, value in given.items()})

    def pool_campaign(self, campaign: Mapping[str, Any]) -> dict[str, Any]:
        """The ``campaign`` keys with the sweep pool's solver limits in place of the
        campaign's (what :func:`~dronego.campaign.inputs.SortieSettings.from_config` reads)."""
        return {
            **campaign,
            "time_limit_s": self.time_limit_s,
            "iteration_limit": self.iteration_limit,
        }


def check_tradeoff(config: Mapping[str, Any], destinations: int) -> TradeoffSettings:
    """The ``tradeoff`` settings of ``config``, with the cross-key rules: every k of
    ``tradeoff.k`` at most the number of ``destinations`` and ``bases.k_max``, ``fleet.fill``
    one of :data:`FILLS`, and ``tradeoff.target`` one of ``campaign.targets`` (the hours to
    it are the campaign's). ``tradeoff.k`` null is 1 to ``bases.k_max``. Raises
    :class:`ConfigError` naming the key."""
    settings = TradeoffSettings.from_config(config["tradeoff"])
    k_max = int(config["bases"]["k_max"])
    if not settings.k:  # null: every k the bases stage may place
        settings = replace(settings, k=tuple(range(1, k_max + 1)))
    too_many = [k for k in settings.k if k > destinations]
    if too_many:
        raise ConfigError(
            f"config key tradeoff.k: {too_many} bases for {destinations} destination(s); a k "
            "must not exceed the number of destinations"
        )
    if max(settings.k) > k_max:
        raise ConfigError(
            f"config key tradeoff.k: {max(settings.k)} exceeds bases.k_max ({k_max}), the most "
            "containers the run places"
        )
    fill = config["fleet"].get("fill", "paper")
    if fill not in FILLS:
        raise ConfigError(f"config key fleet.fill: {fill!r} is not one of {FILLS}")
    targets = [float(t) for t in config["campaign"]["targets"]]
    if not any(abs(settings.target - t) < 1e-9 for t in targets):
        raise ConfigError(
            f"config key tradeoff.target: {settings.target} is not one of campaign.targets "
            f"({targets}): the campaign reports the hours to those shares only"
        )
    return settings


def system_params(config: Mapping[str, Any]) -> dict[str, Any]:
    """The config keys a system the trade-offs fly reads (the rules' params, SYSTEM_PARAMS of
    the workflow, and what :func:`dronego.tradeoff.run.system_settings` takes): the reach
    (bases), the deliveries and the campaign. Here, apart from the trade-offs' runs, so that
    the workflow, which reads it in every job, imports no stage's code."""
    campaign = config["campaign"]
    return {
        "reach": asdict(BaseSettings.from_config(config)),
        "delivery": config["delivery"],
        "delivery_campaign": {
            k: campaign[k] for k in ("hours", "turnaround_min", "start", "timezone", "windows")
        },
        "campaign": {
            k: campaign[k]
            for k in (
                "hours",
                "turnaround_min",
                "targets",
                "start",
                "timezone",
                "windows",
                "min_new_share",
            )
        },
        "planner": {k: config["planner"][k] for k in ("routes", "reserve_share", "exact_radius_m")},
        "mfd_km": config["walks"]["mfd_km"],
        "missions": config["missions"],
        "spares_factor": config["fleet"]["spares_factor"],
        "bbox": config["region"]["bbox"],
    }
