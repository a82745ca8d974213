"""Tables and computed sentences of the report's "Answer" part (the first cells of
notebooks/01_field_and_fleet.ipynb, so that it costs no kernel start of its own): what
to fly, from where and when, read from the run's results (bases, containers, fleet, the
campaign's first day, summary.csv and the flight plans), before the paper's replication."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import pandas as pd

from dronego.campaign.summary import clock_column, target_column

#: Where the briefing rule writes each base's printable briefing and its zip (results/briefings;
#: the Answer lists these paths, it does not build them).
BRIEFING_PDF = "results/briefings/base_{base}.pdf"
BRIEFING_ZIP = "results/briefings/base_{base}.zip"


def clock(iso: str) -> str:
    """'21 Sep 06:00' from a local ISO 8601 time (its offset dropped); '' for a missing one."""
    if not isinstance(iso, str) or not iso:
        return ""
    moment = pd.Timestamp(iso)
    return f"{moment.day} {moment.strftime('%b %H:%M')}"


def package_names(containers: pd.DataFrame) -> list[str]:
    """The medical packages of results/containers/containers.csv: the columns ``<p>`` that have
    a ``<p>_per_day`` beside them, in the table's order."""
    return [c for c in containers.columns if f"{c}_per_day" in containers.columns]


def answer_bases_table(
    bases: pd.DataFrame, containers: pd.DataFrame, fleet: pd.DataFrame
) -> pd.DataFrame:
    """One row per base (results/bases/bases.csv): where it is (lat, lon), its destinations, its
    delivery drone, the drones its container ships (results/fleet/fleet.csv: count, model and
    role) and the medical packages it holds (results/containers/containers.csv: count per
    package), with the days of demand they cover."""
    packages = package_names(containers)
    by_base = containers.set_index("base")
    rows = []
    for b in bases.sort_values("base").itertuples():
        mine = fleet[fleet["base"] == b.base]
        drones = ", ".join(f"{int(r.count)} {r.drone} ({r.role})" for r in mine.itertuples())
        row = {
            "base": int(b.base),
            "lat": float(b.lat),
            "lon": float(b.lon),
            "destinations": str(b.destinations).replace(";", ", "),
            "delivery drone": str(b.delivery_drone),
            "drones in the container": drones,
        }
        if b.base in by_base.index:
            c = by_base.loc[b.base]
            row["medical packages"] = ", ".join(f"{int(c[p])} {p}" for p in packages)
            row["supporting days"] = round(float(c["supporting_days"]))
        rows.append(row)
    return pd.DataFrame(rows)


def first_day_table(day: pd.DataFrame) -> pd.DataFrame:
    """The first day's sorties (:func:`dronego.campaign.summary.first_day` of a schedule.csv), in
    take-off order: base, drone (model and number within the base), the drone's sortie,
    take-off and landing in local time, the flight plan's track (km), the road importance it
    films that no earlier sortie does, the share of the road importance within reach of all
    bases filmed once it has landed (%) and its plan file."""
    return pd.DataFrame(
        {
            "base": day["base"].astype(int),
            "drone": [
                f"{m} #{int(d)}" for m, d in zip(day["drone_model"], day["drone"], strict=True)
            ],
            "sortie": day["sortie"].astype(int),
            "take-off (local)": [clock(t) for t in day["takeoff_local"]],
            "landing (local)": [clock(t) for t in day["landing_local"]],
            "flight km": day["flight_km"].astype(float),
            "new coverage": day["new_coverage"].astype(float),
            "reach filmed after landing (%)": 100 * day["cum_share_reach"].astype(float),
            "plan": day["plan"].astype(str),
        }
    )


def first_day_sentence(day: pd.DataFrame, schedule: pd.DataFrame, source: str) -> str:
    """How many sorties the first day flies, from which bases, and the share of the reach
    filmed when its last sortie lands, out of the whole schedule's sorties."""
    if day.empty:
        return f"The {source}'s campaign flies no sortie on its first day."
    bases = sorted(int(b) for b in day["base"].unique())
    last = day.loc[day["landing_h"].idxmax()]
    return (
        f"On the first flying day the {source}'s campaign flies **{len(day)} sorties** "
        f"(of {len(schedule)} in the whole campaign) from base{'s' if len(bases) > 1 else ''} "
        f"{', '.join(map(str, bases))}, from {clock(day['takeoff_local'].iloc[0])} to "
        f"{clock(last['landing_local'])} local time; when the last one lands "
        f"{100 * float(day['cum_share_reach'].max()):.1f} % of the road importance within reach "
        "of the bases is filmed."
    )


def target_hours_table(
    summary: pd.DataFrame, targets: Sequence[float], source: str
) -> pd.DataFrame:
    """One row per scope of ``source`` in results/campaign/summary.csv (all bases, then each
    base; not the island): for each target share, the hours from campaign.start (2 decimals,
    as text; "not reached" when the horizon ends first) and the local clock time it is
    reached."""
    rows = summary[(summary["source"] == source) & (summary["scope"] != "island")]
    rows = rows.sort_values("scope", key=lambda s: s.map(lambda v: (v != "all", v)))
    out = []
    for r in rows.to_dict("records"):
        row = {"scope": "all bases" if r["scope"] == "all" else r["scope"]}
        for t in targets:
            hours = float(r[target_column(t)])
            row[f"{100 * t:g} %: hours"] = "not reached" if math.isnan(hours) else f"{hours:.2f}"
            row[f"{100 * t:g} %: local time"] = clock(r.get(clock_column(t), ""))
        out.append(row)
    return pd.DataFrame(out)


def plans_over_limits(plans: pd.DataFrame, max_items: int, flight_time_min: float) -> pd.DataFrame:
    """The plans of a plans.csv over a limit: more mission items than ``max_items``
    (missions.max_items) or longer in the air than the drone's ``flight_time_min``."""
    if plans.empty:
        return plans
    over = (plans["items"] > max_items) | (plans["airborne_min"] > flight_time_min + 1e-6)
    return plans[over]


def operation_warnings(
    assignment: pd.DataFrame,
    no_fly: Mapping,
    plans: pd.DataFrame,
    max_items: int,
    flight_time_min: float,
    range_model: str,
    containers: pd.DataFrame | None = None,
) -> list[str]:
    """The warnings that matter for operations (markdown, one each), those that apply only:
    destinations no delivery drone of their base reaches, tight delivery margins
    (results/bases/base_destinations.csv ``tight``; margin under fleet.tight_margin_km), drones
    left out of a container, the no-fly zones (the field summary's ``no_fly`` block) and the
    flight plans over limits (:func:`plans_over_limits` of the campaign's plans.csv). An empty list
    when none applies."""
    out = []
    short = assignment[~assignment["status"].astype(str).str.startswith("reachable")]
    if len(short):
        out.append(
            "**Unreachable destinations:** "
            + "; ".join(f"{r.destination} (base {r.base}): {r.status}" for r in short.itertuples())
            + "."
        )
    tight = assignment[assignment["tight"].astype(bool)]
    if len(tight):
        margin = f"margin_{range_model}_km"
        out.append(
            "**Tight delivery margins** (under `fleet.tight_margin_km`): "
            + ", ".join(
                f"{r.destination} from base {r.base} with drone {r.delivery_drone} "
                f"({getattr(r, margin):.2f} km to spare on the round trip)"
                for r in tight.itertuples()
            )
            + "."
        )
    if containers is not None and "unplaced_drones" in containers:
        left = containers[containers["unplaced_drones"].fillna("").astype(str) != ""]
        if len(left):
            out.append(
                "**Drones that do not fit their container:** "
                + "; ".join(
                    f"base {r.base}: {str(r.unplaced_drones).replace(';', ', ')}"
                    for r in left.itertuples()
                )
                + "."
            )
    zones = list(no_fly.get("zones", []) or [])
    if zones:
        names = ", ".join(str(z.get("label", i + 1)) for i, z in enumerate(zones))
        out.append(
            f"**No-fly zones:** {len(zones)} ({names}), {int(no_fly.get('road_cells', 0))} road "
            f"cells taken out ({100 * float(no_fly.get('road_importance_share', 0)):.1f} % of "
            "the road importance); every route avoids them and every flight plan carries them "
            "as geofence exclusions."
        )
    over = plans_over_limits(plans, max_items, flight_time_min)
    if len(over):
        out.append(
            f"**Flight plans over limits:** {len(over)} of {len(plans)} "
            f"(more than {max_items} mission items or over the drone's {flight_time_min:g} min "
            "flight time): "
            + ", ".join(
                f"{r.plan} ({int(r.items)} items, {r.airborne_min:.1f} min)"
                for r in over.itertuples()
            )
            + "."
        )
    return out


def warnings_text(found: Sequence[str]) -> str:
    """The warnings as a markdown list, or the sentence that there are none."""
    if not found:
        return (
            "**Warnings: none.** Every destination is reached by its base's delivery drone with "
            "a comfortable margin, no no-fly zone is set and every flight plan is within its "
            "limits."
        )
    return "\n".join(f"- {w}" for w in found)


def plan_files_table(day: pd.DataFrame, missions_dir: str) -> pd.DataFrame:
    """The flight plans to load, per base and drone: the first day's ``.plan`` files in take-off
    order, in the campaign's missions folder ``missions_dir``."""
    rows = []
    for (base, model, drone), mine in day.groupby(["base", "drone_model", "drone"], sort=True):
        rows.append(
            {
                "base": int(base),
                "drone": f"{model} #{int(drone)}",
                "sorties": len(mine),
                "folder": str(missions_dir),
                "first day's plans": ", ".join(mine["plan"].astype(str)),
            }
        )
    return pd.DataFrame(rows)


def files_text(bases: Sequence[int], missions_dir: str, kml: str, geojson: str) -> str:
    """The other files to load (markdown list): every sortie's plan in ``missions_dir``, the
    campaign's KML and GeoJSON, and each base's briefing and zip (:data:`BRIEFING_PDF`,
    :data:`BRIEFING_ZIP`, written by the briefing rule)."""
    lines = [
        f"- every sortie's QGroundControl plan: `{missions_dir}/` (`plans.csv` lists them)",
        f"- the whole campaign for Google Earth or a GIS: `{kml}` (KML) and `{geojson}` (GeoJSON)",
    ]
    for b in bases:
        lines.append(
            f"- base {b}'s printable briefing and its zip of plans, KML and briefing: "
            f"`{BRIEFING_PDF.format(base=b)}`, `{BRIEFING_ZIP.format(base=b)}`"
        )
    return "\n".join(lines)
