"""Tables and computed sentences of the report's notebook 01_field_and_fleet: the field's key
figures, the paper's D(l) table beside ours, the cargo-bay plans, the bases' reach and the
containers' items."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from dronego.report.paper import PAPER_RANGES


def field_key_figures(summary: Mapping[str, Any]) -> pd.DataFrame:
    """Key figures of ``results/field/summary.json`` as a (quantity, value) table, with the
    no-fly zones and what they take out when there are any."""
    shape = summary["shape"]
    rows = [
        ("grid (rows x columns)", f"{shape['rows']} x {shape['columns']}"),
        ("cell size (m)", f"{summary['cell_size_m']:g}"),
        ("land cells", f"{summary['land_cells']:,}"),
        ("land area (km²)", f"{summary['land_area_km2']:,.1f}"),
        ("road cells", f"{summary['road_cells']:,}"),
    ]
    rows += land_and_crs_rows(summary)
    for r in summary.get("road_cells_per_weight", []):
        rows.append(
            (
                f"road cells of weight {r['weight']:.3g} ({', '.join(r['classes'])})",
                f"{r['cells']:,}",
            )
        )
    for r in summary.get("road_classes", []):
        if r["ways"] == 0:
            rows.append(
                (
                    f"road class {r['class']} (weight {r['weight']:.3g})",
                    "absent from the roads input: no cell carries this weight",
                )
            )
    unweighted = summary.get("unweighted_road_classes", [])
    if unweighted:
        names = ", ".join(f"{r['class']} ({r['ways']:,} ways)" for r in unweighted)
        rows.append(("road classes of the input that weigh nothing", names))
    elevation = summary["elevation_m"]
    rows.append(("elevation range (m)", f"{elevation['min']:g} to {elevation['max']:g}"))
    for source, share in summary.get("elevation_source_share", {}).items():
        rows.append((f"land elevation from {source.replace('_', ' ')}", f"{100 * share:.1f} %"))
    agreement = summary.get("contours_vs_dem")
    if agreement and agreement.get("cells"):
        rows.append(
            (
                "contours against the DEM (bias, RMSE, correlation)",
                f"{agreement['bias_m']:+.1f} m, {agreement['rmse_m']:.1f} m, "
                f"{agreement['correlation']:.3f} ({agreement['cells']:,} cells)",
            )
        )
    zones = summary.get("no_fly", {})
    if zones.get("zones"):
        names = ", ".join(f"{z['zone']} ({z['cells']:,} cells)" for z in zones["zones"])
        rows.append((f"no-fly zones ({len(zones['zones'])})", names))
        rows.append(
            (
                "taken out by the no-fly zones",
                f"{zones['land_cells']:,} land cells, {zones['road_cells']:,} road cells, "
                f"road importance {zones['road_importance']:,.1f} "
                f"({100 * zones['road_importance_share']:.2f} % of the field's)",
            )
        )
    rows.append(("destinations", ", ".join(d["id"] for d in summary.get("destinations", []))))
    return pd.DataFrame(rows, columns=["quantity", "value"])


def land_and_crs_rows(summary: Mapping[str, Any]) -> list[tuple[str, str]]:
    """The field summary's CRS rule, land rule and landmasses as (quantity, value) rows (none
    for a summary written before they were recorded)."""
    rows = []
    if "crs_rule" in summary:
        rows.append(("grid CRS", f"{summary['crs']} ({summary['crs_rule']})"))
    land = summary.get("land")
    if land:
        rows.append(("what counts as land", land["rule"]))
        if "landmasses" in land:
            cells = ", ".join(f"{m['cells']:,}" for m in land["landmasses"])
            rows.append(
                (
                    "landmasses kept (cells)",
                    f"{len(land['landmasses'])} ({cells}); {land['landmasses_dropped']} "
                    f"without a road cell dropped ({land['cells_dropped']:,} cells)",
                )
            )
        rows.append(("land the drones may fly over", land["flyable"]))
    return rows


def range_comparison(ranges: pd.DataFrame, drones: pd.DataFrame, mdc_factor: float) -> pd.DataFrame:
    """The paper's D(l) table beside ours.

    Like with like: the paper's values are at the drone table's speed, so ours are too
    (``D_catalogue_km`` of ranges.csv, whatever ``fleet.range_speed`` the run flies its ranges
    at; ``D_km`` in a ranges table without that column). D(l) depends only on the drone and
    the load, so our value is taken from ``ranges`` (results/fleet/ranges.csv) where this run
    has a destination with that drone and load, and is otherwise computed with the same
    formula (:func:`dronego.fleet.ranges.round_trip_km`) from ``drones`` (the config's drone
    table, indexed or with a column ``drone``).
    """
    from dronego.fleet.ranges import round_trip_km

    table_ = drones.set_index("drone") if "drone" in drones.columns else drones
    column = "D_catalogue_km" if "D_catalogue_km" in ranges.columns else "D_km"
    ours = ranges.dropna(subset=[column]).drop_duplicates(["drone", "load_lb"])
    ours = ours.set_index(["drone", "load_lb"])[column]
    out = PAPER_RANGES.copy()
    values, sources = [], []
    for r in out.itertuples():
        key = (r.drone, float(r.load_lb))
        if key in ours.index:
            values.append(float(ours.loc[key]))
            sources.append("ranges.csv")
        else:
            d = table_.loc[r.drone]
            values.append(
                float(
                    round_trip_km(
                        r.load_lb, d["payload_lb"], d["speed_kmh"], d["flight_time_min"], mdc_factor
                    )
                )
            )
            sources.append("formula (load not in this run)")
    out["our_D_km"] = values
    out["difference_km"] = out["our_D_km"].round(2) - out["paper_D_km"]
    out["ours_from"] = sources
    return out


#: The outcomes of a cargo-bay plan (results/fleet/drone_plans.csv column ``outcome``).
PLAN_OUTCOMES = ("placed", "too heavy", "does not fit", "search limit")


def plan_summary(plans: pd.DataFrame) -> pd.DataFrame:
    """Per destination, the (drone, bay) plans of results/fleet/drone_plans.csv counted by
    outcome (placed, too heavy, does not fit the bay, search limit: undecided) with the
    longest-range feasible plan."""
    rows = []
    for destination, group in plans.groupby("destination", sort=False):
        feasible = group[group["feasible"].astype(bool)]
        best = feasible.sort_values("D_km", ascending=False).head(1)
        counts = group["outcome"].value_counts()
        rows.append(
            {
                "destination": destination,
                "plans": len(group),
                **{outcome: int(counts.get(outcome, 0)) for outcome in PLAN_OUTCOMES},
                "best drone": best["drone"].iloc[0] if len(best) else "",
                "best D_km": float(best["D_km"].iloc[0]) if len(best) else np.nan,
                "load_lb": float(group["weight_lb"].iloc[0]),
            }
        )
    return pd.DataFrame(rows)


def reach_sentence(assignment: pd.DataFrame, by_k: pd.DataFrame, range_model: str) -> str:
    """What the bases stage says about reach (markdown), judged with each base's delivery
    drone: the chosen k and what every k tried left out of reach (with the shortfall in km),
    then the destinations reached only with a tight margin."""
    chosen = by_k[by_k["chosen"]].iloc[0]
    tried = "; ".join(
        f"k = {r.k}: "
        + (
            f"{r.n_unreachable} out of reach ({r.shortfalls} km short)"
            if r.n_unreachable
            else "all reached"
        )
        for r in by_k.itertuples()
    )
    text = (
        f"**{int(chosen['k'])} base(s)** ({range_model} reach, each destination judged with "
        f"its base's delivery drone). Tried: {tried}."
    )
    short = assignment[~assignment["status"].astype(str).str.startswith("reachable")]
    if len(short):
        text += (
            " **Not served:** "
            + "; ".join(f"{r.destination} (base {r.base}): {r.status}" for r in short.itertuples())
            + "."
        )
    tight = assignment[assignment["tight"].astype(bool)]
    if len(tight):
        margin = f"margin_{range_model}_km"
        text += (
            " **Tight** (margin under the configured `fleet.tight_margin_km`): "
            + ", ".join(
                f"{r.destination} with drone {r.delivery_drone} ({getattr(r, margin):.2f} km)"
                for r in tight.itertuples()
            )
            + "."
        )
    return text


def items_summary(items: pd.DataFrame) -> pd.DataFrame:
    """Boxes per base and item (drone boxes and medical packages) of
    results/containers/items.csv, one row per base."""
    counts = items.groupby(["base", "kind", "name"]).size().rename("count").reset_index()
    counts["item"] = counts["kind"] + " " + counts["name"].astype(str)
    wide = counts.pivot(index="base", columns="item", values="count").fillna(0).astype(int)
    return wide.reset_index().rename_axis(columns=None)
