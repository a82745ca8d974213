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
    id and name): destination, name, distance (km, geodesic), delivery drone, round-trip
    margin (km: the drone's round-trip reach less twice the distance) and status (reachable,
    tight or unreachable)."""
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
