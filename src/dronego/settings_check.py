"""Start-up check of every setting that the config alone decides.

The schema (workflow/schemas/config.schema.yaml) checks each key's type and range; the jobs
then build their settings objects from the keys they read, and each of those checks what the
schema cannot say: a flying window whose start is not before its end, an unknown time zone, a
walk model without its moments, a delivery window setting that needs a campaign start, and so
on. :func:`check_settings` builds them all once, from the merged config and the fleet tables,
before any job runs, so that a bad value stops the run at once, naming its key, instead of
after the walks and the planner have spent minutes. It builds them through the same
constructors as the jobs, so the two cannot disagree.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from types import SimpleNamespace
from typing import Any

from dronego.campaign.inputs import SortieSettings
from dronego.config import resolve_experiments
from dronego.data.field import FieldSettings
from dronego.delivery.schedule import delivery_windows
from dronego.fleet.tables import read_fleet
from dronego.planner.plan import PlannerSettings
from dronego.tradeoff.run import system_settings
from dronego.tradeoff.settings import system_params
from dronego.walk.batch import experiment_walk_settings

#: The fleet tables' config keys, in the order :func:`dronego.fleet.tables.read_fleet` takes.
FLEET_TABLES = ("drones", "bays", "packages", "container")


def check_settings(config: Mapping[str, Any], root: str | os.PathLike[str]) -> None:
    """Build every job's settings from ``config`` (merged and schema-valid; relative paths
    from ``root``): the field's, each walk experiment's that runs, the planner's, the
    campaign's sorties and flights (with their flying windows), the deliveries' (with their
    windows) and the bases' reach. Raises the
    :class:`~dronego.errors.ConfigError` of the first bad key, as the job would."""
    fleet = read_fleet(*(Path(root) / config["fleet"][key] for key in FLEET_TABLES))
    bbox = config["region"]["bbox"]
    FieldSettings.from_config(config["field"], bbox)
    walks = config["walks"]
    for name, experiment in resolve_experiments(config).items():
        experiment_walk_settings(experiment, walks, fleet, name)
    PlannerSettings.from_config(config["planner"], walks["mfd_km"], fleet, config["seed"])
    SortieSettings.from_config(
        config["campaign"],
        config["planner"],
        walks["mfd_km"],
        fleet,
        config["seed"],
        config["missions"],
        bbox,
    )
    delivery, _ = system_settings(SimpleNamespace(**system_params(config)), fleet)
    schedule = delivery.schedule
    delivery_windows(delivery.windows, schedule.clock, schedule.hours, schedule.windows, bbox)
