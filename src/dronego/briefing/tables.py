"""The tables of a base's briefing, as display tables (strings): the first day's sorties, the
container's contents and the delivery drone's reach to each destination."""

from __future__ import annotations

import pandas as pd

#: Columns of the sortie table, in the order printed.
SORTIE_COLUMNS = [
    "order",
    "drone",
    "sortie",
    "take-off",
    "landing",
    "length km",
    "new importance",
    "reach filmed %",
    "plan file",
]


def clock_text(iso: str) -> str:
    """A local ISO 8601 time (e.g. 2017-09-21T06:05:00-04:00) as day, month and clock time
    (``21 Sep 06:05``); '' for an empty value."""
    if not isinstance(iso, str) or not iso:
        return ""
    return pd.Timestamp(iso).strftime("%d %b %H:%M")


def base_sorties(schedule: pd.DataFrame, base: int) -> pd.DataFrame:
    """The sorties of ``base`` in a campaign schedule (results/campaign/{source}/schedule.csv
    or sorties.parquet), in take-off order, then drone; the index reset."""
    own = schedule[schedule["base"] == int(base)]
    return own.sort_values(["takeoff_h", "drone"], kind="stable").reset_index(drop=True)


def sortie_table(sorties: pd.DataFrame) -> pd.DataFrame:
    """The sortie table (:data:`SORTIE_COLUMNS`) of a base's sorties (schedule rows): the
    order of take-off (1, 2, ...; the map's labels), the drone's number within the base, its
    sortie, take-off and landing local times, the route's length (km), the road importance it
    films first (``new_coverage``), the share of the reach of all bases filmed once it has
    landed (%) and its QGroundControl plan file."""
    return pd.DataFrame(
        {
            "order": [str(i + 1) for i in range(len(sorties))],
            "drone": [str(int(d)) for d in sorties["drone"]],
            "sortie": [str(int(s)) for s in sorties["sortie"]],
            "take-off": [clock_text(t) for t in sorties["takeoff_local"]],
            "landing": [clock_text(t) for t in sorties["landing_local"]],
            "length km": [f"{v:.1f}" for v in sorties["length_km"]],
            "new importance": [f"{v:.1f}" for v in sorties["new_coverage"]],
            "reach filmed %": [f"{100 * v:.1f}" for v in sorties["cum_share_reach"]],
            "plan file": list(sorties["plan"]),
        },
        columns=SORTIE_COLUMNS,
    )


def container_table(containers: pd.DataFrame, fleet: pd.DataFrame, base: int) -> pd.DataFrame:
    """What the container of ``base`` carries (results/containers/containers.csv and
    results/fleet/fleet.csv): one row per drone model with its role and count, one per
    medical package with its count and the destinations' demand per day, then the days of
    demand it supports and how full it is. Columns item, count, note."""
    rows = []
    drones = fleet[fleet["base"] == int(base)]
    for d in drones.itertuples():
        rows.append({"item": f"drone {d.drone}", "count": str(int(d.count)), "note": d.role})
    box = containers[containers["base"] == int(base)]
    if len(box):
        row = box.iloc[0]
        packages = [c for c in box.columns if f"{c}_per_day" in box.columns]
        for name in packages:
            rows.append(
                {
                    "item": f"package {name}",
                    "count": str(int(row[name])),
                    "note": f"{row[f'{name}_per_day']:g} a day to the destinations",
                }
            )
        unplaced = row.get("unplaced_drones")
        if isinstance(unplaced, str) and unplaced:
            rows.append({"item": "drones left out", "count": "", "note": unplaced})
        rows.append(
            {
                "item": "days of demand supported",
                "count": str(int(row["supporting_days"])),
                "note": f"container {100 * row['fill_ratio']:.1f} % full",
            }
        )
    return pd.DataFrame(rows, columns=["item", "count", "note"])


def reach_table(assignment: pd.DataFrame, destinations: pd.DataFrame, base: int) -> pd.DataFrame:
    """The delivery drone's reach to each destination of ``base``
    (results/bases/base_destinations.csv; ``destinations``: the config's destinations table,
    id and name): destination, name, distance (km: the path as flown, or the geodesic under
    ``delivery.path: straight``), delivery drone, margin (km: the reach of the load split flown,
    half its round trip with the battery reserve kept, less the distance; round-trip model) and
    status (reachable, tight or unreachable)."""
    own = assignment[assignment["base"] == int(base)]
    names = destinations.set_index("id")["name"] if len(destinations) else pd.Series(dtype=str)
    return pd.DataFrame(
        {
            "destination": list(own["destination"]),
            "name": [str(names.get(d, "")) for d in own["destination"]],
            "distance km": [f"{v:.1f}" for v in own["distance_km"]],
            "delivery drone": list(own["delivery_drone"]),
            "margin km": ["" if pd.isna(v) else f"{v:.2f}" for v in own["margin_round_trip_km"]],
            "status": list(own["status"]),
        },
        columns=["destination", "name", "distance km", "delivery drone", "margin km", "status"],
    )


def base_title(bases: pd.DataFrame, base: int) -> str:
    """The briefing's title: ``Base <n> — <lat>° N, <lon>° W`` (hemispheres by sign) of
    results/bases/bases.csv."""
    row = bases.set_index("base").loc[int(base)]
    lat, lon = float(row["lat"]), float(row["lon"])
    return (
        f"Base {int(base)} — {abs(lat):.4f}° {'N' if lat >= 0 else 'S'}, "
        f"{abs(lon):.4f}° {'E' if lon >= 0 else 'W'}"
    )


#: Columns of the delivery timetable, in the order printed.
DELIVERY_COLUMNS = [
    "day",
    "sortie",
    "take-off",
    "landing",
    "drone",
    "destination",
    "packages",
    "load lb",
    "out km",
    "back km",
    "margin km",
]

#: Columns of the delivery plans table, in the order printed.
DELIVERY_PLAN_COLUMNS = ["day", "drone", "sortie", "destination", "out plan", "back plan"]

#: Columns of the per-day delivery table, in the order printed.
DELIVERY_DAY_COLUMNS = [
    "day",
    "date",
    "drones",
    "sorties",
    "drone-hours",
    "first take-off",
    "latest landing",
    "worst margin km",
    "surge multiple",
    "out of reach as flown",
]


def packages_text(packages: object) -> str:
    """A schedule's ``packages`` (``MED1:2;MED3:1``) as ``2 MED1, 1 MED3``; '' for none."""
    if not isinstance(packages, str) or not packages:
        return ""
    parts = [p.split(":") for p in packages.split(";") if p]
    return ", ".join(f"{count} {name}" for name, count in parts)


def shortfalls_text(shortfalls: object) -> str:
    """A summary's ``shortfalls`` (``PRCH:1.23;HPS:0.40``) as ``PRCH 1.23 km short, HPS 0.40
    km short``; '' for none."""
    if not isinstance(shortfalls, str) or not shortfalls:
        return ""
    parts = [p.split(":") for p in shortfalls.split(";") if p]
    return ", ".join(f"{name} {float(km):.2f} km short" for name, km in parts)


def base_deliveries(schedule: pd.DataFrame, base: int) -> pd.DataFrame:
    """The delivery sorties of ``base`` (results/delivery/schedule.csv), in take-off order,
    then drone; the index reset."""
    own = schedule[schedule["base"] == int(base)]
    return own.sort_values(["takeoff_h", "drone"], kind="stable").reset_index(drop=True)


def delivery_table(sorties: pd.DataFrame) -> pd.DataFrame:
    """The delivery timetable (:data:`DELIVERY_COLUMNS`) of a base's delivery sorties (rows
    of results/delivery/schedule.csv): the day, take-off from and landing back at the base
    (local), the drone (type and number within the base), the destination, the packages,
    the load (lb), the flown path out (loaded) and back (empty) in km and the sortie's range
    margin (km). Its plan files: :func:`delivery_plans_table`."""
    return pd.DataFrame(
        {
            "day": [str(int(d)) for d in sorties["day"]],
            "sortie": [str(int(d)) for d in sorties["sortie"]],
            "take-off": [clock_text(t) for t in sorties["takeoff_local"]],
            "landing": [clock_text(t) for t in sorties["landing_local"]],
            "drone": [
                f"{t} #{int(d)}"
                for t, d in zip(sorties["drone_type"], sorties["drone"], strict=True)
            ],
            "destination": [str(d) for d in sorties["destination"]],
            "packages": [packages_text(p) for p in sorties["packages"]],
            "load lb": [f"{v:.1f}" for v in sorties["load_lb"]],
            "out km": [f"{v:.2f}" for v in sorties["path_km"]],
            "back km": [f"{v:.2f}" for v in sorties["back_km"]],
            "margin km": [f"{v:.2f}" for v in sorties["margin_km"]],
        },
        columns=DELIVERY_COLUMNS,
    )


def delivery_plans_table(sorties: pd.DataFrame) -> pd.DataFrame:
    """The QGroundControl plans of a base's delivery sorties (:data:`DELIVERY_PLAN_COLUMNS`,
    rows of results/delivery/schedule.csv in their order): day, drone, sortie, destination,
    the plan out to the destination (ending in a landing there) and the plan back."""
    return pd.DataFrame(
        {
            "day": [str(int(d)) for d in sorties["day"]],
            "drone": [
                f"{t} #{int(d)}"
                for t, d in zip(sorties["drone_type"], sorties["drone"], strict=True)
            ],
            "sortie": [str(int(d)) for d in sorties["sortie"]],
            "destination": [str(d) for d in sorties["destination"]],
            "out plan": [str(p) for p in sorties["out_plan"]],
            "back plan": [str(p) for p in sorties["back_plan"]],
        },
        columns=DELIVERY_PLAN_COLUMNS,
    )


def delivery_day_table(summary: pd.DataFrame, base: int) -> pd.DataFrame:
    """The deliveries of ``base`` per day (:data:`DELIVERY_DAY_COLUMNS`, from
    results/delivery/summary.csv): day, date, flying drones, sorties, drone-hours, first
    take-off and latest landing (local), the worst range margin as flown (km), the surge
    multiple (the largest whole multiple of the day's demand its delivery drones fly inside
    the day's windows) and the destinations no load split brings within range as flown."""
    own = summary[summary["base"] == int(base)].sort_values("day", kind="stable")
    return pd.DataFrame(
        {
            "day": [str(int(d)) for d in own["day"]],
            "date": [str(d) for d in own["date"]],
            "drones": [str(int(d)) for d in own["drones"]],
            "sorties": [str(int(s)) for s in own["sorties"]],
            "drone-hours": [f"{v:.2f}" for v in own["drone_hours"]],
            "first take-off": [clock_text(t) for t in own["first_takeoff_local"]],
            "latest landing": [clock_text(t) for t in own["latest_landing_local"]],
            "worst margin km": ["" if pd.isna(v) else f"{v:.2f}" for v in own["worst_margin_km"]],
            "surge multiple": [f"{int(v)}x" for v in own["surge_multiple"]],
            "out of reach as flown": [shortfalls_text(s) or "none" for s in own["shortfalls"]],
        },
        columns=DELIVERY_DAY_COLUMNS,
    )


def stock_text(date: object, days: object) -> str:
    """When the stock runs out: ``2017-10-05 (14.2 days of demand from campaign.start)``;
    ``unknown`` without a date (no supporting days given)."""
    if not isinstance(date, str) or not date:
        return "unknown"
    return f"{date} ({float(days):.1f} days of demand from campaign.start)"


def delivery_facts_table(summary: pd.DataFrame, base: int) -> pd.DataFrame:
    """What the per-day table does not say (results/delivery/summary.csv), columns item and
    value: the base's delivery drone (and whether it also films), the date its stock runs
    out with its supporting days, its surge multiple (the smallest over the days) and the
    destinations no load split brings within range as flown (left out of the schedule)."""
    own = summary[summary["base"] == int(base)].sort_values("day", kind="stable")
    if own.empty:
        return pd.DataFrame({"item": ["deliveries"], "value": ["no day in the summary"]})
    first = own.iloc[0]
    shared = " (also the reconnaissance drone)" if bool(first["shared"]) else ""
    short = list(dict.fromkeys(s for s in own["shortfalls"] if isinstance(s, str) and s))
    rows = [
        ("delivery drone", f"{first['delivery_drone']}{shared}"),
        ("stock runs out on", stock_text(first["stock_out_date"], first["supporting_days"])),
        (
            "surge capacity",
            f"{int(own['surge_multiple'].min())}x the daily demand inside a day's windows",
        ),
        (
            "out of reach as flown",
            "; ".join(shortfalls_text(s) for s in short) + " (left out of the schedule)"
            if short
            else "none",
        ),
    ]
    return pd.DataFrame(rows, columns=["item", "value"])
