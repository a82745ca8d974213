"""The trade-offs' entry points (docs/model.md section 14), with explicit paths: the container
mixes of every base (:func:`run_mixes`, rule list_container_mixes), one mix flown
(:func:`run_mix`, rule evaluate_container_mix), one number of bases flown
(:func:`run_bases_k`, rule evaluate_bases) and the tables with the recommendation
(:func:`run_summary`, rule summarise_tradeoffs)."""

from __future__ import annotations

import logging
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from dronego.campaign.filmed import filmed_before
from dronego.campaign.inputs import CampaignRunSettings, SortieSettings
from dronego.campaign.pools import read_pool
from dronego.campaign.run import plan_pool
from dronego.data.destinations import destinations_on, read_destinations
from dronego.data.field import read_field
from dronego.delivery.run import with_cells
from dronego.delivery.settings import DeliverySettings
from dronego.files import StrPath, atomic_path
from dronego.fleet.base_settings import BaseSettings
from dronego.fleet.base_tables import bases_table, shortfall_text
from dronego.fleet.bases import layout_for_k
from dronego.fleet.reconnaissance import base_drones
from dronego.fleet.run import paper_fleet, reach_by_model
from dronego.fleet.tables import Fleet
from dronego.tradeoff.evaluate import System, delivery_figures, fly_system, scope_hours
from dronego.tradeoff.mixes import container_mixes, mix_fleet
from dronego.tradeoff.recommend import mark_recommended, recommend
from dronego.tradeoff.settings import TradeoffSettings

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class SystemInputs:
    """The files a system is built from: the field GeoTIFF, the destinations CSV,
    results/fleet/load_splits.csv and the routes filmed before (campaign.filmed)."""

    field: StrPath
    destinations: StrPath
    splits: StrPath
    filmed: Sequence[StrPath] = ()


def system_settings(params, fleet: Fleet) -> tuple[DeliverySettings, CampaignRunSettings]:
    """The deliveries' and the campaign's settings of a system from a rule's params (an
    object with the attributes reach, delivery, delivery_campaign, campaign, planner, mfd_km,
    missions, spares_factor, bbox: the config's keys, SYSTEM_PARAMS of the workflow)."""
    delivery = DeliverySettings.from_config(
        reach=params.reach,
        delivery=params.delivery,
        campaign=params.delivery_campaign,
        missions=params.missions,
        spares_factor=params.spares_factor,
        bbox=params.bbox,
        fleet=fleet,
    )
    campaign = CampaignRunSettings.from_config(
        params.campaign, params.planner, params.mfd_km, fleet, params.missions, bbox=params.bbox
    )
    return delivery, campaign


def _system(
    inputs: SystemInputs, bases: pd.DataFrame, assignment: pd.DataFrame, fleet: Fleet, field=None
) -> System:
    """The :class:`System` of ``bases`` and ``assignment`` (base_destinations.csv's rows), on
    ``field`` (None: read from ``inputs.field``)."""
    field = read_field(inputs.field) if field is None else field
    before = filmed_before(field, inputs.filmed) if inputs.filmed else None
    return System(
        field=field,
        bases=bases,
        assignment=with_cells(field, inputs.destinations, assignment),
        splits=pd.read_csv(inputs.splits),
        fleet=fleet,
        before=before,
    )


def write_csv(table: pd.DataFrame, path: StrPath) -> None:
    """Write ``table`` to ``path`` (CSV, 4 decimals), whole or not at all."""
    with atomic_path(path) as tmp:
        table.round(4).to_csv(tmp, index=False)


def run_mixes(
    bases_path: StrPath,
    assignment_path: StrPath,
    splits_path: StrPath,
    destinations_path: StrPath,
    fleet: Fleet,
    base_settings: BaseSettings,
    settings: TradeoffSettings,
    spares_factor: int,
    tethered_per_base: int,
    mixes_path: StrPath,
    items_path: StrPath,
    paper_path: StrPath,
) -> pd.DataFrame:
    """The paper's fleet of every base (written to ``paper_path``, fleet.csv's columns) and
    its container mixes (:func:`~dronego.tradeoff.mixes.container_mixes`: ``mixes_path``,
    one row per mix, and ``items_path``, every mix's packed boxes)."""
    started = time.perf_counter()
    bases, assignment = pd.read_csv(bases_path), pd.read_csv(assignment_path)
    paper = paper_fleet(
        bases,
        assignment,
        pd.read_csv(splits_path),
        fleet,
        base_settings,
        spares_factor,
        tethered_per_base,
    )
    mixes, items = container_mixes(
        paper, assignment, read_destinations(destinations_path), fleet, settings, spares_factor
    )
    for base, own in mixes.groupby("base"):
        log.info(
            "base %d: %d mixes, %s flying reconnaissance drones, %s supporting days",
            base,
            len(own),
            "/".join(str(v) for v in own["flying_reconnaissance"]),
            "/".join(f"{v:g}" for v in own["supporting_days"]),
        )
    write_csv(paper, paper_path)
    write_csv(items, items_path)
    write_csv(mixes, mixes_path)
    log.info("%d mixes packed in %.1f s", len(mixes), time.perf_counter() - started)
    return mixes


def sweep_drones(mixes: pd.DataFrame, base: int) -> int:
    """The largest number of flying reconnaissance drones among ``base``'s mixes: the fleet
    its sweep pool is planned for."""
    own = mixes[mixes["base"] == base]
    if own.empty:
        raise ValueError(f"no container mix of base {base}")
    return int(own["flying_reconnaissance"].max())


def _pools(paths: Sequence[StrPath]) -> dict:
    """base -> the pool of each pool file (results/campaign/planner/pool/{base}.parquet)."""
    tables = [pd.read_parquet(p) for p in paths]
    return {int(t["base"].iloc[0]): read_pool(t) for t in tables if len(t)}


def run_mix(
    base: int,
    mix: int,
    mixes_path: StrPath,
    paper_path: StrPath,
    bases_path: StrPath,
    assignment_path: StrPath,
    pool_paths: Sequence[StrPath],
    inputs: SystemInputs,
    fleet: Fleet,
    delivery: DeliverySettings,
    campaign: CampaignRunSettings,
    out_path: StrPath,
) -> pd.DataFrame:
    """Fly mix ``mix`` of ``base`` (results/tradeoffs/mixes.csv) with the other bases at the
    paper's fill, on the sweep's pools (one per base): write its row of container_mix.csv
    (the mix, its deliveries' figures and the hours to campaign.targets of the base's reach
    and of all bases') to ``out_path``."""
    started = time.perf_counter()
    mixes = pd.read_csv(mixes_path)
    row = mixes[(mixes["base"] == base) & (mixes["mix"] == mix)]
    if row.empty:
        raise ValueError(f"{mixes_path}: no mix {mix} of base {base}")
    row = row.iloc[0]
    paper = pd.read_csv(paper_path)
    table = mix_fleet(paper, {base: int(row["extra_drones"])}, fleet, delivery.spares_factor)
    stock = mixes[mixes["paper"].astype(bool)].set_index("base")["supporting_days"].to_dict()
    stock[base] = float(row["supporting_days"])
    system = _system(inputs, pd.read_csv(bases_path), pd.read_csv(assignment_path), fleet)
    flown = fly_system(system, table, _pools(pool_paths), stock, delivery, campaign)
    out = row.to_dict()
    out.update(delivery_figures(flown, base))
    out["sorties"] = int((flown.campaign["base"] == base).sum())
    out.update(scope_hours(flown.curve, f"base {base}", campaign.targets, campaign))
    out.update(scope_hours(flown.curve, "all", campaign.targets, campaign, suffix="_all"))
    out["hours"] = float(campaign.schedule.hours)
    result = pd.DataFrame([out])
    write_csv(result, out_path)
    log.info(
        "base %d mix %d: %d flying reconnaissance drones, %g days of stock, surge x%g, "
        "%d sorties; %s; %.1f s",
        base,
        mix,
        int(row["flying_reconnaissance"]),
        float(row["supporting_days"]),
        out["surge_multiple"],
        out["sorties"],
        ", ".join(f"{k} {v:.2f}" for k, v in out.items() if k.startswith("hours_to_")),
        time.perf_counter() - started,
    )
    return result


def run_bases_k(
    k: int,
    chosen_bases_path: StrPath,
    plans_path: StrPath,
    inputs: SystemInputs,
    fleet: Fleet,
    base_settings: BaseSettings,
    sorties: SortieSettings,
    delivery: DeliverySettings,
    campaign: CampaignRunSettings,
    tethered_per_base: int,
    out_path: StrPath,
    pool_paths: Sequence[StrPath] = (),
) -> pd.DataFrame:
    """Place ``k`` bases as the bases stage would (:func:`~dronego.fleet.bases.layout_for_k`),
    give them the paper's fleet, and fly their deliveries and campaign: the campaign's pools
    are those of ``pool_paths`` (the main campaign's, for the k it chose: they must be its
    bases) or planned here (section 10's pools with the trade-offs' solver settings,
    ``sorties``: tradeoff.time_limit_s or iteration_limit). A destination
    the k bases leave out of reach is a warning here whatever ``delivery.on_shortfall``: the
    trade-off shows it. Write the row of bases_k.csv to ``out_path``."""
    started = time.perf_counter()
    field = read_field(inputs.field)
    destinations = destinations_on(field, inputs.destinations)
    splits = pd.read_csv(inputs.splits)
    reach = reach_by_model(splits, fleet, base_settings)
    layout = layout_for_k(
        k,
        field=field,
        destinations=destinations,
        plans=pd.read_csv(plans_path),
        settings=base_settings,
        reach=reach,
    )
    bases = bases_table(layout)
    chosen = pd.read_csv(chosen_bases_path)
    is_chosen = len(chosen) == k and (
        chosen[["row", "col"]].to_numpy().tolist() == bases[["row", "col"]].to_numpy().tolist()
    )
    table = paper_fleet(
        bases,
        layout.assignment,
        splits,
        fleet,
        base_settings,
        delivery.spares_factor,
        tethered_per_base,
    )
    system = _system(inputs, bases, layout.assignment, fleet, field)
    if pool_paths:
        if not is_chosen:
            raise ValueError(f"k={k}: the pools given are not those of its bases")
        pools, origin = _pools(pool_paths), "campaign"
    else:
        pools, origin = {}, "planned"
        for b, cell in system.origins.items():
            drones = base_drones(table, b, campaign.routes)
            before = None if system.before is None else system.before.reshape(field.grid.shape)
            pools[b] = plan_pool(b, field, cell, drones, sorties, before)[1]
    # a k that leaves destinations out of reach is a trade-off to show, not an error
    flown = fly_system(system, table, pools, {}, replace(delivery, on_shortfall="warn"), campaign)
    row = _k_row(layout, bases, flown, campaign, is_chosen, origin)
    write_csv(pd.DataFrame([row]), out_path)
    log.info(
        "k=%d: %d unreachable, %d sorties, %s; %.1f s",
        k,
        len(layout.unreachable),
        row["sorties"],
        ", ".join(f"{c} {v:.2f}" for c, v in row.items() if c.startswith("hours_to_")),
        time.perf_counter() - started,
    )
    return pd.DataFrame([row])


def _k_row(layout, bases, flown, campaign, is_chosen: bool, origin: str) -> dict:
    """One row of bases_k.csv (module docstring of :func:`run_bases_k`)."""
    island = flown.curve[flown.curve["scope"] == "island"]
    within = flown.curve[flown.curve["scope"] == "all"]
    row = {
        "k": layout.k,
        "chosen": bool(is_chosen),
        "bases": ";".join(f"({b.lat:.4f}, {b.lon:.4f})" for b in bases.itertuples()),
        "delivery_drones": ";".join(f"{b.base}:{b.delivery_drone}" for b in bases.itertuples()),
        "reaches_all": not layout.unreachable,
        "n_unreachable": len(layout.unreachable),
        "unreachable": ";".join(layout.unreachable),
        "shortfall_km": layout.total_shortfall_km,
        "shortfalls": shortfall_text(layout.shortfalls_km),
        "delivery_shortfalls": sum(len(v) for v in flown.shortfalls.values()),
        "sorties": len(flown.campaign),
    }
    row.update(scope_hours(flown.curve, "all", campaign.targets, campaign))
    row["reach_importance"] = float(within["total"].iloc[0]) if len(within) else np.nan
    row["island_share"] = float(island["share"].max()) if len(island) else np.nan
    row["hours"] = float(campaign.schedule.hours)
    row["pools"] = origin
    return row


def run_summary(
    mix_paths: Sequence[StrPath],
    k_paths: Sequence[StrPath],
    settings: TradeoffSettings,
    container_mix_path: StrPath,
    recommendation_path: StrPath,
    bases_k_path: StrPath,
) -> pd.DataFrame:
    """Gather the mixes' rows into container_mix.csv (with the column ``recommended``), the
    recommendation of every base (:func:`~dronego.tradeoff.recommend.recommend`) and the k
    rows into bases_k.csv. Returns the recommendation."""
    mixes = pd.concat([pd.read_csv(p) for p in mix_paths], ignore_index=True)
    mixes = mixes.sort_values(["base", "mix"]).reset_index(drop=True)
    recommendation = recommend(mixes, settings.target, settings.min_supporting_days)
    mixes = mark_recommended(mixes, recommendation)
    by_k = pd.concat([pd.read_csv(p) for p in k_paths], ignore_index=True).sort_values("k")
    for r in recommendation.itertuples():
        log.info(
            "base %d: mix %d, %d flying reconnaissance drones, %g days of stock, %.2f h to "
            "%g %% (paper's fill: %d drones, %g days, %.2f h): %s",
            r.base,
            r.mix,
            r.flying_reconnaissance,
            r.supporting_days,
            r.hours_to_target,
            100 * r.target,
            r.paper_flying_reconnaissance,
            r.paper_supporting_days,
            r.paper_hours_to_target,
            r.reason,
        )
    write_csv(mixes, container_mix_path)
    write_csv(recommendation, recommendation_path)
    write_csv(by_k.reset_index(drop=True), bases_k_path)
    return recommendation
