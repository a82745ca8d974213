"""Tables and computed sentences of the report's "Answer" part (the first cells of
notebooks/01_field_and_fleet.ipynb, so that it costs no kernel start of its own): what
to fly, from where and when, read from the run's results (bases, containers, fleet, the
deliveries' schedule and summary, the campaign's first day, summary.csv and the flight
plans), before the paper's replication."""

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
                f"({getattr(r, margin):.2f} km to spare on the path as flown)"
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


def files_text(
    bases: Sequence[int],
    missions_dir: str,
    kml: str,
    geojson: str,
    delivery_dir: str | None = None,
) -> str:
    """The other files to load (markdown list): every sortie's plan in ``missions_dir``, the
    campaign's KML and GeoJSON, with ``delivery_dir`` (results/delivery) the delivery
    timetable, plans and paths, and each base's briefing and zip (:data:`BRIEFING_PDF`,
    :data:`BRIEFING_ZIP`, written by the briefing rule)."""
    lines = [
        f"- every sortie's QGroundControl plan: `{missions_dir}/` (`plans.csv` lists them)",
        f"- the whole campaign for Google Earth or a GIS: `{kml}` (KML) and `{geojson}` (GeoJSON)",
    ]
    if delivery_dir is not None:
        lines += [
            f"- the delivery timetable of every day: `{delivery_dir}/schedule.csv`, and its "
            f"plans out and back of every sortie: `{delivery_dir}/missions/`",
            f"- the delivery paths as flown: `{delivery_dir}/paths.kml` (KML) and "
            f"`{delivery_dir}/paths.geojson` (GeoJSON)",
        ]
    for b in bases:
        lines.append(
            f"- base {b}'s printable briefing (with its delivery timetable) and its zip of "
            f"plans, KML and briefing: `{BRIEFING_PDF.format(base=b)}`, "
            f"`{BRIEFING_ZIP.format(base=b)}`"
        )
    return "\n".join(lines)


def _packages(packages: object) -> str:
    """``MED1:2;MED3:1`` (results/delivery/schedule.csv) as ``2 MED1, 1 MED3``."""
    if not isinstance(packages, str) or not packages:
        return ""
    return ", ".join(f"{n} {p}" for p, n in (item.split(":") for item in packages.split(";")))


def _shortfalls(text: object) -> list[tuple[str, float]]:
    """``PRCH:1.23;HPS:0.40`` (results/delivery/summary.csv) as [(destination, km short)]."""
    if not isinstance(text, str) or not text:
        return []
    return [(d, float(km)) for d, km in (item.split(":") for item in text.split(";"))]


def delivery_timetable(schedule: pd.DataFrame, base: int, day: int | None = None) -> pd.DataFrame:
    """The delivery timetable of ``base`` on ``day`` (default the schedule's first day;
    results/delivery/schedule.csv), in take-off order: drone (type and number within the
    base), its sortie, destination, packages, load (lb), take-off from and landing back at
    the base (local time), the path as flown out loaded and back empty (km), the sortie's
    range margin as flown (km) and its out and back plan files."""
    if day is None:
        day = int(schedule["day"].min()) if len(schedule) else 1
    own = schedule[(schedule["base"] == int(base)) & (schedule["day"] == int(day))]
    own = own.sort_values(["takeoff_h", "drone"], kind="stable")
    return pd.DataFrame(
        {
            "drone": [
                f"{t} #{int(d)}" for t, d in zip(own["drone_type"], own["drone"], strict=True)
            ],
            "sortie": own["sortie"].astype(int).to_numpy(),
            "destination": own["destination"].astype(str).to_numpy(),
            "packages": [_packages(p) for p in own["packages"]],
            "load (lb)": own["load_lb"].astype(float).to_numpy(),
            "take-off (local)": [clock(t) for t in own["takeoff_local"]],
            "landing (local)": [clock(t) for t in own["landing_local"]],
            "out km": own["path_km"].astype(float).to_numpy(),
            "back km": own["back_km"].astype(float).to_numpy(),
            "margin km": own["margin_km"].astype(float).to_numpy(),
            "plans": [f"{o}, {b}" for o, b in zip(own["out_plan"], own["back_plan"], strict=True)],
        }
    )


def deliveries_table(summary: pd.DataFrame) -> pd.DataFrame:
    """One row per base of results/delivery/summary.csv: its delivery drone (and whether it
    also films), on the first day the drones flying, sorties, drone-hours, first take-off
    and latest landing (local); over every day the worst range margin as flown (km) and the
    surge capacity (the smallest whole multiple of the daily demand its delivery drones fly
    inside a day's windows); the supporting days, the stock-out date and the destinations out
    of reach as flown (km short)."""
    rows = []
    for base, own in summary.sort_values(["base", "day"]).groupby("base", sort=True):
        first = own.iloc[0]
        short = dict(s for text in own["shortfalls"] for s in _shortfalls(text))
        rows.append(
            {
                "base": int(base),
                "delivery drone": str(first["delivery_drone"])
                + (" (also films)" if bool(first["shared"]) else ""),
                "drones": int(first["drones"]),
                "sorties a day": int(first["sorties"]),
                "drone-hours a day": float(first["drone_hours"]),
                "first take-off": clock(first["first_takeoff_local"]),
                "latest landing": clock(first["latest_landing_local"]),
                "worst margin as flown (km)": float(own["worst_margin_km"].min()),
                "surge capacity (x daily demand)": int(own["surge_multiple"].min()),
                "supporting days": float(first["supporting_days"]),
                "stock runs out": first["stock_out_date"]
                if isinstance(first["stock_out_date"], str)
                else "",
                "out of reach as flown": ", ".join(
                    f"{d} ({km:.2f} km short)" for d, km in short.items()
                ),
            }
        )
    return pd.DataFrame(rows)


def delivery_sentence(schedule: pd.DataFrame, summary: pd.DataFrame) -> str:
    """How the deliveries go (results/delivery/schedule.csv and summary.csv): the days of the
    horizon, how many destinations are out of reach as flown, the first day's sorties and
    destinations, when its last delivery drone lands,
    the worst margin as flown (where), the smallest surge capacity and the first stock-out."""
    if schedule.empty:
        return "**No delivery is flown:** no destination is within range as flown."
    day = schedule[schedule["day"] == schedule["day"].min()]
    worst = schedule.loc[schedule["margin_km"].idxmin()]
    last = day.loc[day["landing_h"].idxmax()]
    dated = summary[[isinstance(d, str) and bool(d) for d in summary["stock_out_date"]]]
    surge = summary.sort_values(["surge_multiple", "base"], kind="stable").iloc[0]
    short = {d for text in summary["shortfalls"] for d, _ in _shortfalls(text)}
    left = f" ({len(short)} out of reach as flown: see the warnings)" if short else ""
    return (
        f"Every day of the horizon ({schedule['day'].nunique()} days), the bases' delivery "
        f"drones carry the day's demand of every destination within range as flown{left}: "
        f"on the first day **{len(day)} sorties** "
        f"to {day['destination'].nunique()} destinations, from "
        f"{clock(day.sort_values('takeoff_h')['takeoff_local'].iloc[0])} until the last "
        f"lands at {clock(last['landing_local'])} (base {int(last['base'])}). The tightest "
        f"sortie leaves **{float(worst['margin_km']):.2f} km** of range as flown "
        f"({worst['destination']} from base {int(worst['base'])}). Surge: base "
        f"{int(surge['base'])}'s delivery drones fly at most "
        f"**{int(surge['surge_multiple'])}x** its daily demand inside a day's windows, the "
        f"least of the bases.{stock_out_sentence(dated)}"
    )


def stock_out_sentence(summary: pd.DataFrame) -> str:
    """`` The first container to run out is base <b>'s, on **<date>**.`` of the summary rows
    that have a stock-out date; '' when none has."""
    if summary.empty:
        return ""
    out = summary.sort_values(["stock_out_date", "base"], kind="stable").iloc[0]
    return (
        f" The first container to run out is base {int(out['base'])}'s, on "
        f"**{out['stock_out_date']}**."
    )


def delivery_warnings(
    summary: pd.DataFrame, schedule: pd.DataFrame, tight_margin_km: float
) -> list[str]:
    """The delivery warnings (markdown, one each), those that apply only: destinations no load
    split brings within range as flown (results/delivery/summary.csv ``shortfalls``: left out
    of the schedule), sorties flown with a margin under ``tight_margin_km``
    (fleet.tight_margin_km; results/delivery/schedule.csv ``margin_km``, the smallest per
    base and destination) and containers whose stock runs out within the summary's days."""
    out = []
    short: dict[tuple[int, str], float] = {}
    for row in summary.itertuples():
        for destination, km in _shortfalls(row.shortfalls):
            short[(int(row.base), destination)] = km
    if short:
        out.append(
            "**Out of reach as flown:** "
            + ", ".join(f"{d} from base {b} ({km:.2f} km short)" for (b, d), km in short.items())
            + "; no load split brings them within range, so the delivery schedule leaves them "
            "out (`delivery.on_shortfall: warn`)."
        )
    tight = schedule[schedule["margin_km"] < float(tight_margin_km)]
    if len(tight):
        worst = tight.groupby(["base", "destination", "drone_type"], sort=True)["margin_km"].min()
        out.append(
            f"**Tight delivery margins as flown** (under `fleet.tight_margin_km` = "
            f"{float(tight_margin_km):g} km): "
            + ", ".join(
                f"{d} from base {int(b)} with drone {t} ({km:.2f} km to spare)"
                for (b, d, t), km in worst.items()
            )
            + "."
        )
    last = str(summary["date"].max()) if len(summary) else ""
    dated = summary[[isinstance(d, str) and bool(d) for d in summary["stock_out_date"]]]
    runs_out = dated[dated["stock_out_date"].astype(str) <= last].drop_duplicates("base")
    if len(runs_out):
        out.append(
            "**Stock runs out within the horizon:** "
            + ", ".join(f"base {int(r.base)} on {r.stock_out_date}" for r in runs_out.itertuples())
            + "."
        )
    return out
