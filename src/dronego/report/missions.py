"""Tables and computed sentences of the report's "Flight plans" section (docs/model.md,
"Missions"): the ``plans.csv`` of every export folder (results/missions/{experiment},
results/missions/planner, results/campaign/{source}/missions) side by side."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd


def read_plan_tables(folders: Mapping[str, str]) -> dict[str, pd.DataFrame]:
    """The ``plans.csv`` of each export folder, by the export's label."""
    from pathlib import Path

    return {label: pd.read_csv(Path(folder) / "plans.csv") for label, folder in folders.items()}


def flight_plan_table(plans: Mapping[str, pd.DataFrame], max_items: int) -> pd.DataFrame:
    """One row per export: its plans, their mission items (median and largest, against
    ``max_items``), the waypoints kept per route cell, the ground speed they set (m/s), the
    lowest clearance above the terrain along any leg (m), the longest time in the air (min),
    the track's length against the route's (km, all plans together) and the no-fly zones each
    plan fences."""
    rows = []
    for label, table in plans.items():
        if table.empty:
            rows.append({"export": label, "plans": 0})
            continue
        speeds = sorted({round(float(s), 2) for s in table["speed_ms"]})
        zones = sorted({int(z) for z in table["fenced_zones"]})
        rows.append(
            {
                "export": label,
                "plans": len(table),
                "items: median": float(np.median(table["items"])),
                f"items: largest (limit {max_items})": int(table["items"].max()),
                "waypoints per route cell": float(table["waypoints"].sum() / table["cells"].sum()),
                "speed (m/s)": ", ".join(f"{s:g}" for s in speeds),
                "lowest clearance (m)": float(table["min_clearance_m"].min()),
                "longest airborne (min)": float(table["airborne_min"].max()),
                "track km": float(table["length_m"].sum() / 1000),
                "route km": float(table["route_m"].sum() / 1000),
                "fenced zones": ", ".join(str(z) for z in zones),
            }
        )
    return pd.DataFrame(rows)


def flight_plan_sentence(
    plans: Mapping[str, pd.DataFrame],
    missions: Mapping[str, float],
    drone: str,
    drone_speed_kmh: float,
    flight_time_min: float,
) -> str:
    """How the plans fly: the speed they set against the drone's (capped by
    ``missions.max_speed_ms``), their height, the clearance they keep, their size, and the
    exports whose plans stay in the air longer than the drone's ``flight_time_min``."""
    tables = [t for t in plans.values() if not t.empty]
    if not tables:
        return "No flight plan was exported."
    every = pd.concat(tables, ignore_index=True)
    own = drone_speed_kmh / 3.6
    speed = float(every["speed_ms"].max())
    capped = own > float(missions["max_speed_ms"]) + 1e-9
    text = f"Every plan sets a ground speed of {speed:.1f} m/s with one DO_CHANGE_SPEED item: " + (
        f"drone {drone} could fly {own:.1f} m/s ({drone_speed_kmh:g} km/h), capped at "
        f"`missions.max_speed_ms` = {missions['max_speed_ms']:g} m/s, and the campaign's "
        "airborne times use the capped speed. "
        if capped
        else f"drone {drone}'s own speed ({drone_speed_kmh:g} km/h), which the campaign's "
        "airborne times use. "
    )
    text += (
        f"The drones fly {missions['height_m']:g} m above the terrain at each waypoint; a "
        f"waypoint is kept where the track turns or where a longer leg would come within "
        f"{missions['min_clearance_m']:g} m of the terrain sampled along it or stray more than "
        f"{missions['altitude_tolerance_m']:g} m from terrain + height, so "
        f"{len(every)} plans keep {every['waypoints'].sum() / every['cells'].sum():.0%} of "
        f"their routes' cells as waypoints, with at most {int(every['items'].max())} items "
        f"(limit {int(missions['max_items'])}) and at least "
        f"{every['min_clearance_m'].min():.1f} m above the terrain along every leg."
    )
    over = {
        label: int((t["airborne_min"] > flight_time_min + 1e-6).sum())
        for label, t in plans.items()
        if not t.empty
    }
    over = {label: n for label, n in over.items() if n}
    if over:
        listed = ", ".join(f"{n} of {label}" for label, n in over.items())
        text += (
            f" **{sum(over.values())} plans are in the air longer than drone {drone}'s "
            f"{flight_time_min:g} min flight time** ({listed}): their routes are planned to the "
            f"MFD at the drone's own speed, so at the capped speed they would run out of "
            "battery. The campaign's sorties are planned to the distance flown in the flight "
            "time at the plans' speed and all fit."
            if not any(label.startswith("campaign") for label in over)
            else f" **{sum(over.values())} plans are in the air longer than drone {drone}'s "
            f"{flight_time_min:g} min flight time** ({listed})."
        )
    else:
        text += f" Every plan lands within drone {drone}'s {flight_time_min:g} min flight time."
    return text
