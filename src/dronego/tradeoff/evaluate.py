"""One system of the trade-offs, flown (docs/model.md section 14): its deliveries over the
horizon (section 13) and its reconnaissance campaign on the drones' timeline they leave
(section 10), summed up as the figures the trade-off tables carry."""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from dronego.campaign.inputs import CampaignRunSettings
from dronego.campaign.reach import campaign_scopes
from dronego.campaign.run import flight_lengths, fly_campaign, shared_deliveries
from dronego.campaign.schedule import Pool, busy_intervals, hours_to
from dronego.data.field import Field
from dronego.delivery.run import schedule_bases
from dronego.delivery.settings import DeliverySettings
from dronego.fleet.reconnaissance import base_drones, base_origin
from dronego.fleet.tables import Fleet

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class System:
    """What is flown: the ``field``, the ``bases`` (bases.csv's columns base, row, col), the
    destinations' ``assignment`` (base_destinations.csv with the destinations' cells, row,
    col, lon, lat), the load ``splits`` (load_splits.csv), the fleet tables and the cells
    filmed before the campaign (``before``: bool, flat; None: none)."""

    field: Field
    bases: pd.DataFrame
    assignment: pd.DataFrame
    splits: pd.DataFrame
    fleet: Fleet
    before: np.ndarray | None = None

    @property
    def origins(self) -> dict[int, tuple[int, int]]:
        """base -> (row, col) of its cell."""
        return {int(b): base_origin(self.bases, int(b)) for b in self.bases["base"]}


@dataclass(frozen=True)
class Flown:
    """A system flown: the delivery ``schedule`` and ``summary`` (per base and day), the
    destinations no split reaches per base (``shortfalls``), the campaign's ``schedule`` and
    its coverage ``curve`` (every scope of
    :func:`~dronego.campaign.reach.campaign_scopes`)."""

    deliveries: pd.DataFrame
    summary: pd.DataFrame
    shortfalls: dict[int, list]
    campaign: pd.DataFrame
    curve: pd.DataFrame


def fly_system(
    system: System,
    fleet_table: pd.DataFrame,
    pools: Mapping[int, Pool],
    supporting_days: Mapping[int, float],
    delivery: DeliverySettings,
    campaign: CampaignRunSettings,
) -> Flown:
    """Fly ``system`` with the drones of ``fleet_table`` (fleet.csv's rows): every base's
    deliveries (:func:`~dronego.delivery.run.schedule_bases`, the stock of
    ``supporting_days``: base -> days), then the campaign of its reconnaissance drones
    flying the candidate sorties of ``pools`` in the time the deliveries leave on the
    drones they share (a sortie in the air for its flight plan's length; one filming less
    than ``campaign.min_new_share`` of its base's reach is not flown)."""
    deliveries, summary, planned = schedule_bases(
        system.field,
        system.bases,
        system.assignment,
        fleet_table,
        system.splits,
        system.fleet,
        delivery,
        supporting_days,
    )
    origins = system.origins
    drones = {b: base_drones(fleet_table, b, campaign.routes) for b in origins}
    busy = busy_intervals(shared_deliveries(deliveries, campaign.drone)) if len(deliveries) else {}
    schedule, _, curve = fly_campaign(
        pools,
        drones,
        system.field,
        origins,
        campaign.schedule,
        campaign.budget_m,
        flight_lengths(system.field, campaign.missions),
        system.before,
        busy=busy,
        min_new_share=campaign.min_new_share,
        scopes=campaign_scopes(system.field, origins, campaign.budget_m),
    )
    return Flown(deliveries, summary, planned.shortfalls, schedule, curve)


def target_name(target: float) -> str:
    """The column suffix of a share: 0.8 -> ``"80"`` (hours_to_80)."""
    return f"{round(100 * float(target)):d}"


def scope_hours(
    curve: pd.DataFrame,
    scope: str,
    targets: Sequence[float],
    campaign: CampaignRunSettings,
    suffix: str = "",
) -> dict[str, object]:
    """The hours to every share of ``targets`` of ``scope``'s road importance
    (``hours_to_<t><suffix>``, h since campaign.start, NaN: not within the horizon), their
    local times (``clock_to_<t><suffix>``, empty when NaN) and the share filmed at the
    horizon (``share<suffix>``)."""
    out: dict[str, object] = {}
    for target in targets:
        hours = hours_to(curve, scope, float(target))
        out[f"hours_to_{target_name(target)}{suffix}"] = hours
        out[f"clock_to_{target_name(target)}{suffix}"] = (
            campaign.schedule.local(hours) if hours == hours else ""
        )
    rows = curve[curve["scope"] == scope]
    out[f"share{suffix}"] = float(rows["share"].max()) if len(rows) else float("nan")
    return out


def delivery_figures(flown: Flown, base: int) -> dict[str, object]:
    """What the deliveries of ``base`` come to: its sorties on day 1, the smallest surge
    multiple over the days (NaN: no delivery), its destinations no split reaches and
    whether it serves every one."""
    rows = flown.summary[flown.summary["base"] == base]
    short = len(flown.shortfalls.get(base, []))
    return {
        "delivery_sorties_per_day": int(rows["sorties"].iloc[0]) if len(rows) else 0,
        "surge_multiple": float(rows["surge_multiple"].min()) if len(rows) else float("nan"),
        "shortfalls": short,
        "reaches_all": short == 0,
    }
