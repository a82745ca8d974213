"""Container-mix alternatives (docs/model.md section 14): per base, the paper's fill (mix 0,
the fewest drones, then medicine until full) and then ``tradeoff.step_drones`` more flying
reconnaissance drones a step (their spares shipped too), each packed by the section 5
container packing, up to the most that still leave ``tradeoff.min_supporting_days`` of stock
(or ``tradeoff.max_drones`` flying reconnaissance drones)."""

from __future__ import annotations

import logging
from collections.abc import Mapping

import pandas as pd

from dronego.errors import InputDataError
from dronego.fleet.container import ContainerPacking, pack_base_containers
from dronego.fleet.reconnaissance import reconnaissance_drones
from dronego.fleet.selection import add_reconnaissance, reconnaissance_drone
from dronego.fleet.tables import Fleet
from dronego.tradeoff.settings import TradeoffSettings

log = logging.getLogger(__name__)

#: The columns of a mix (results/tradeoffs/mixes.csv) before the packing's counts.
MIX_COLUMNS = (
    "base",
    "mix",
    "paper",
    "reconnaissance_drone",
    "extra_drones",
    "flying_reconnaissance",
    "shipped_drones",
)


def mix_fleet(
    paper: pd.DataFrame, extras: Mapping[int, int], fleet: Fleet, spares_factor: int
) -> pd.DataFrame:
    """The fleet table (results/fleet/fleet.csv) of the paper's fill ``paper`` with
    ``extras`` (base -> extra flying reconnaissance drones) added
    (:func:`~dronego.fleet.selection.add_reconnaissance`)."""
    table = paper
    for base, extra in sorted(extras.items()):
        table = add_reconnaissance(table, int(base), int(extra), fleet, spares_factor)
    return table


def _shipped(packing: ContainerPacking) -> str:
    """``"B:8;H:2"``: the drone boxes of a packing per type."""
    return ";".join(f"{n}:{c}" for n, c in sorted(packing.counts("drone").items()))


def _mix_row(base: int, mix: int, extra: int, table: pd.DataFrame, summary: pd.Series, fleet):
    """One row of the mixes table: the mix and the container it packs to."""
    kept = [c for c in summary.index if c.startswith("drone_") or c in fleet.packages.index]
    packed = {c: summary[c] for c in [*kept, "fill_ratio", "supporting_days"]}
    return {
        "base": base,
        "mix": mix,
        "paper": mix == 0,
        "reconnaissance_drone": reconnaissance_drone(fleet),
        "extra_drones": extra,
        "flying_reconnaissance": round(reconnaissance_drones(table, base)),
        **packed,
    }


def base_mixes(
    paper: pd.DataFrame,
    base: int,
    assignment: pd.DataFrame,
    destinations: pd.DataFrame,
    fleet: Fleet,
    settings: TradeoffSettings,
    spares_factor: int,
) -> tuple[list[dict], list[pd.DataFrame]]:
    """The mixes of ``base`` (module docstring): a row per mix (:data:`MIX_COLUMNS`, then
    the container's counts, fill ratio and supporting days, ``keeps_floor``) and its
    packed items. Mix 0 (the paper's fill) is always one; a mix whose drones do not all
    fit, or that leaves less than the floor, ends the sweep (it is not one). Raises
    :class:`InputDataError` when the paper's fill itself leaves a drone out of the
    container (nothing fits)."""
    mine = paper[paper["base"] == base]
    own = assignment[assignment["base"] == base]
    paper_flying = round(reconnaissance_drones(mine, base))
    rows, items = [], []
    extra = 0
    while True:
        table = add_reconnaissance(mine, base, extra, fleet, spares_factor)
        summary, packed, _ = pack_base_containers(table, own, destinations, fleet)
        row = summary.iloc[0]
        if str(row["unplaced_drones"] or "") not in ("", "nan"):
            if extra == 0:
                raise InputDataError(
                    f"base {base}: the paper's fill leaves drones out of the container "
                    f"({row['unplaced_drones']}); nothing else fits"
                )
            log.info("base %d: +%d drones do not all fit: the sweep ends", base, extra)
            break
        days = float(row["supporting_days"])
        if extra > 0 and days < settings.min_supporting_days:
            log.info(
                "base %d: +%d drones leave %g days (< %g): the sweep ends",
                base,
                extra,
                days,
                settings.min_supporting_days,
            )
            break
        out = _mix_row(base, len(rows), extra, table, row, fleet)
        out["shipped_drones"] = ";".join(
            f"{c.removeprefix('drone_')}:{int(row[c])}"
            for c in sorted(summary.columns)
            if c.startswith("drone_")
        )
        out["keeps_floor"] = days >= settings.min_supporting_days
        rows.append(out)
        items.append(packed.assign(mix=out["mix"]))
        top = settings.max_drones
        if top is not None and paper_flying + extra + settings.step_drones > top:
            break
        extra += settings.step_drones
    return rows, items


def container_mixes(
    paper: pd.DataFrame,
    assignment: pd.DataFrame,
    destinations: pd.DataFrame,
    fleet: Fleet,
    settings: TradeoffSettings,
    spares_factor: int,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Every base's mixes (:func:`base_mixes`), one row each with the container's counts
    (drone and package columns 0 where a mix has none), and all their packed items (base,
    mix, name, kind, corner and edges, in)."""
    rows, items = [], []
    for base in sorted(int(b) for b in paper["base"].unique()):
        own_rows, own_items = base_mixes(
            paper, base, assignment, destinations, fleet, settings, spares_factor
        )
        rows += own_rows
        items += own_items
    table = pd.DataFrame(rows)
    drones = sorted(c for c in table.columns if c.startswith("drone_"))
    table[drones] = table[drones].fillna(0).astype(int)
    first = [*MIX_COLUMNS, *drones]
    table = table[first + [c for c in table.columns if c not in first]]
    return table.reset_index(drop=True), pd.concat(items, ignore_index=True)


def recommended_fleet(
    paper: pd.DataFrame, recommendation_path, fleet: Fleet, spares_factor: int
) -> pd.DataFrame:
    """``fleet.fill: recommended``: the paper's fleet ``paper`` with each base's recommended
    extra reconnaissance drones (results/tradeoffs/recommendation.csv, column
    ``extra_drones``). Raises :class:`InputDataError` naming the file when a base of the
    fleet has no recommendation."""
    table = pd.read_csv(recommendation_path)
    if "extra_drones" not in table.columns:
        raise InputDataError(f"{recommendation_path}: no column extra_drones")
    extras = dict(zip(table["base"].astype(int), table["extra_drones"].astype(int), strict=True))
    missing = sorted(set(int(b) for b in paper["base"]) - set(extras))
    if missing:
        raise InputDataError(f"{recommendation_path}: no recommendation for bases {missing}")
    for base, extra in sorted(extras.items()):
        log.info("base %d: the recommended mix adds %d flying reconnaissance drones", base, extra)
    return mix_fleet(paper, extras, fleet, spares_factor)
