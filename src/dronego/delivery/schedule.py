"""The daily delivery schedule (docs/model.md section 13): every day of the horizon, each base's
delivery drones fly its whole list of delivery sorties (each destination's day of demand), as
early as the delivery windows allow.

A delivery sortie flies base -> destination loaded (``out_h`` hours), lands there to unload
(``unload_min`` minutes), flies back empty (``back_h`` hours) and needs ``turnaround_min``
minutes on the ground at the base before the drone's next take-off (also from one day to the
next). It takes off and lands at the base inside one window of its day. Times are hours since
``campaign.start``; a day is a local date (:func:`delivery_days`).

The sorties of a base are taken in the given order, each by the drone that can take off
earliest (ties: the lower drone number), at the earliest time its day's windows allow. Drones
are numbered 1, 2, ... within the base; the caller passes the drones that fly (spares never
do).
"""

from __future__ import annotations

import datetime as dt
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import pandas as pd

from dronego.campaign.daylight import Clock, Window, flying_windows
from dronego.campaign.schedule import busy_intervals
from dronego.errors import ConfigError, InputDataError

__all__ = [
    "DELIVERY_COLUMNS",
    "DELIVERY_TYPES",
    "DeliveryDay",
    "DeliverySortie",
    "busy_intervals",
    "delivery_days",
    "delivery_windows",
    "package_text",
    "schedule_deliveries",
]

#: Columns of the delivery schedule (:func:`schedule_deliveries`) and their types; see
#: docs/outputs.md (results/delivery/schedule.csv).
DELIVERY_TYPES = {
    "day": "int64",
    "date": "object",
    "base": "int64",
    "drone": "int64",
    "sortie": "int64",
    "destination": "object",
    "packages": "object",
    "load_lb": "float64",
    "takeoff_h": "float64",
    "arrival_h": "float64",
    "departure_h": "float64",
    "landing_h": "float64",
    "takeoff_local": "object",
    "landing_local": "object",
    "path_km": "float64",
    "back_km": "float64",
    "margin_km": "float64",
    "out_plan": "object",
    "back_plan": "object",
}
DELIVERY_COLUMNS = list(DELIVERY_TYPES)

#: Slack (h) of every comparison of times.
EPS = 1e-9


@dataclass(frozen=True)
class DeliverySortie:
    """One base -> destination -> base delivery flight of part (or all) of a destination's
    day of demand: ``packages`` (package name -> count carried), ``load_lb`` (pounds carried
    out), ``out_h`` and ``back_h`` (airborne hours out loaded and back empty), ``path_km`` and
    ``back_km`` (flown 3-D lengths out and back, km), ``margin_km`` (the sortie's range
    margin, km) and the names of its flight plans out and back (filled by the caller)."""

    base: int
    destination: str
    packages: Mapping[str, int]
    load_lb: float
    out_h: float
    back_h: float
    path_km: float
    back_km: float
    margin_km: float
    out_plan: str = ""
    back_plan: str = ""

    def hours(self, unload_min: float) -> float:
        """Take-off to landing at the base (h): out, ``unload_min`` minutes landed, back."""
        return self.out_h + unload_min / 60.0 + self.back_h


@dataclass(frozen=True)
class DeliveryDay:
    """One day of the delivery schedule: ``day`` (1, 2, ...), its local ``date``
    (YYYY-MM-DD; empty without a clock) and its delivery ``windows`` (hours since
    campaign.start, in order)."""

    day: int
    date: str
    windows: tuple[Window, ...] = field(default_factory=tuple)


def _complement(windows: Sequence[Window], hours: float) -> tuple[Window, ...]:
    """The hours of [0, ``hours``] outside ``windows`` (in order, not overlapping)."""
    gaps, at = [], 0.0
    for begin, end in windows:
        if begin > at + EPS:
            gaps.append((at, float(begin)))
        at = max(at, float(end))
    if float(hours) > at + EPS:
        gaps.append((at, float(hours)))
    return tuple(gaps)


def delivery_windows(
    setting: str | Sequence[Sequence[str]] | None,
    clock: Clock | None,
    hours: float,
    campaign_windows: tuple[Window, ...] | None,
    bbox: Sequence[float] | None,
) -> tuple[Window, ...] | None:
    """``delivery.windows`` resolved to windows in hours since campaign.start (in order,
    inside [0, ``hours``]): ``campaign``, the campaign's windows as given
    (``campaign_windows``, already resolved; None: round the clock); ``daylight`` and lists
    of daily local windows [HH:MM, HH:MM], as :func:`~dronego.campaign.daylight.flying_windows`
    makes them (``bbox``: region.bbox, for the daylight); ``night``, the hours of the horizon
    outside the daylight windows; None, round the clock (returned as None). A ConfigError
    names ``delivery.windows`` for any other value, or when ``clock`` (campaign.start) is
    missing for local windows."""
    if setting is None:
        return None
    if isinstance(setting, str) and setting == "campaign":
        return None if campaign_windows is None else tuple(campaign_windows)
    if isinstance(setting, str) and setting not in ("daylight", "night"):
        raise ConfigError(
            f"config key delivery.windows: {setting!r} is not campaign, daylight, night, a "
            "list of [HH:MM, HH:MM] or null"
        )
    if clock is None:
        raise ConfigError(
            f"config key delivery.windows: {setting!r} needs local times (campaign.start)"
        )
    try:
        if setting == "night":
            return _complement(flying_windows(clock, hours, "daylight", bbox), hours)
        return flying_windows(clock, hours, setting, bbox)
    except ConfigError as error:
        message = str(error).replace("campaign.windows", "delivery.windows")
        raise ConfigError(message) from error


def _day_bounds(clock: Clock | None, days: int) -> list[float]:
    """The end (h since the start) of each of ``days`` days: the local midnight after each
    local date from the start's (with a clock), or 24, 48, ... (without)."""
    if clock is None:
        return [24.0 * k for k in range(1, days + 1)]
    first, zone = clock.at(0.0).date(), clock.start.tzinfo
    return [
        clock.hours(dt.datetime.combine(first + dt.timedelta(days=k), dt.time(0), tzinfo=zone))
        for k in range(1, days + 1)
    ]


def delivery_days(
    clock: Clock | None, hours: float, windows: tuple[Window, ...] | None
) -> list[DeliveryDay]:
    """The ceil(``hours`` / 24) days of the delivery schedule: day k is the (k-1)-th local
    date after the start's (``clock``), with the pieces of ``windows`` (hours since the
    start; None: round the clock, one window [0, ``hours``]) that start on it: a window is cut
    at every local midnight. Without a clock, day k covers hours [24(k-1), 24k) and has no
    date. Pieces after the last day's midnight belong to no day and are left out."""
    if not hours > 0:
        raise ConfigError(f"config key campaign.hours: {hours} is not > 0")
    count = math.ceil(float(hours) / 24.0 - EPS)
    bounds = _day_bounds(clock, count)
    spans = ((0.0, float(hours)),) if windows is None else tuple(windows)
    pieces: list[list[Window]] = [[] for _ in range(count)]
    for begin, end in spans:
        for k, bound in enumerate(bounds):
            lower = bounds[k - 1] if k else -math.inf
            a, b = max(float(begin), lower), min(float(end), bound)
            if b > a + EPS:
                pieces[k].append((a, b))
    first = clock.at(0.0).date() if clock is not None else None
    return [
        DeliveryDay(
            day=k + 1,
            date=(first + dt.timedelta(days=k)).isoformat() if first is not None else "",
            windows=tuple(pieces[k]),
        )
        for k in range(count)
    ]


def package_text(packages: Mapping[str, int]) -> str:
    """Packages as text, e.g. ``MED1:2;MED3:1``: in the given order, zero counts left out."""
    return ";".join(f"{name}:{int(n)}" for name, n in packages.items() if int(n) != 0)


def _earliest(windows: Sequence[Window], free: float, flight: float) -> float | None:
    """The earliest take-off at or after ``free`` of a sortie of ``flight`` hours taking off
    and landing inside one of ``windows`` (None: none fits)."""
    for begin, end in windows:
        takeoff = max(float(begin), free)
        if takeoff + flight <= end + EPS:
            return takeoff
    return None


def _check(
    sorties: Mapping[int, Sequence[DeliverySortie]],
    drones: Mapping[int, int],
    days: Sequence[DeliveryDay],
    unload_min: float,
    turnaround_min: float,
) -> None:
    """Raise, before anything is scheduled, for bad settings, sorties or drones, and for a
    sortie longer than every window of a day."""
    if not unload_min >= 0:
        raise ConfigError(f"config key delivery.unload_min: {unload_min} is not >= 0")
    if not turnaround_min >= 0:
        raise ConfigError(f"config key campaign.turnaround_min: {turnaround_min} is not >= 0")
    for base, own in sorties.items():
        if own and int(drones.get(base, 0)) < 1:
            raise InputDataError(
                f"base {base} has {len(own)} delivery sorties a day but no delivery drone "
                "that flies"
            )
        for s in own:
            where = f"base {base}, destination {s.destination}"
            if int(s.base) != int(base):
                raise InputDataError(f"{where}: the sortie is of base {s.base}")
            if not (s.out_h >= 0 and s.back_h >= 0):
                raise InputDataError(f"{where}: airborne hours out {s.out_h}, back {s.back_h}")
            if any(int(n) < 0 for n in s.packages.values()):
                raise InputDataError(f"{where}: negative package counts {dict(s.packages)}")
            for day in days:
                longest = max((e - b for b, e in day.windows), default=0.0)
                if s.hours(unload_min) > longest + EPS:
                    raise InputDataError(
                        f"windows too short for one delivery: {where}, day {day.day}: the "
                        f"sortie takes {s.hours(unload_min):.3f} h, the day's longest window "
                        f"{longest:.3f} h"
                    )


def _row(
    day: DeliveryDay, s: DeliverySortie, drone: int, count: int, takeoff: float, unload_h: float
) -> dict[str, Any]:
    arrival = takeoff + s.out_h
    departure = arrival + unload_h
    return {
        "day": day.day,
        "date": day.date,
        "base": int(s.base),
        "drone": drone,
        "sortie": count,
        "destination": s.destination,
        "packages": package_text(s.packages),
        "load_lb": float(s.load_lb),
        "takeoff_h": takeoff,
        "arrival_h": arrival,
        "departure_h": departure,
        "landing_h": departure + s.back_h,
        "path_km": float(s.path_km),
        "back_km": float(s.back_km),
        "margin_km": float(s.margin_km),
        "out_plan": s.out_plan,
        "back_plan": s.back_plan,
    }


def schedule_deliveries(
    sorties: Mapping[int, Sequence[DeliverySortie]],
    drones: Mapping[int, int],
    days: Sequence[DeliveryDay],
    unload_min: float,
    turnaround_min: float,
    clock: Clock | None,
) -> pd.DataFrame:
    """The delivery schedule (see the module docstring): every day of ``days``, every base of
    ``sorties`` (base -> its delivery sorties of one day, flown every day) flies them all with
    its ``drones`` (base -> the number of delivery drones that fly). ``unload_min``: minutes
    landed at a destination; ``turnaround_min``: minutes on the ground at the base after a
    landing; ``clock``: local times (None: none).

    Returns one row per sortie flown (columns :data:`DELIVERY_COLUMNS`; ``sortie`` counts the
    drone's delivery sorties from 1 over the whole horizon; ``arrival_h`` the landing at the
    destination, ``departure_h`` the take-off from it; ``packages`` as :func:`package_text`),
    in take-off order (ties: base, drone). Raises :class:`InputDataError` for a sortie longer
    than every window of its day ("windows too short for one delivery") and for a day whose
    sorties do not all fit its windows (naming the base, the day and what was left)."""
    _check(sorties, drones, days, unload_min, turnaround_min)
    unload_h, turnaround_h = unload_min / 60.0, turnaround_min / 60.0
    free: dict[tuple[int, int], float] = {}
    count: dict[tuple[int, int], int] = {}
    rows = []
    for day in sorted(days, key=lambda d: d.day):
        for base in sorted(sorties):
            own = list(sorties[base])
            for i, s in enumerate(own):
                flight = s.hours(unload_min)
                best: tuple[float, int] | None = None
                for drone in range(1, int(drones[base]) + 1):
                    at = _earliest(day.windows, free.get((base, drone), -math.inf), flight)
                    if at is not None and (best is None or at < best[0] - EPS):
                        best = (at, drone)
                if best is None:
                    left = pd.Series([x.destination for x in own[i:]]).value_counts(sort=False)
                    raise InputDataError(
                        f"base {base}, day {day.day}: {len(own) - i} of the day's {len(own)} "
                        "delivery sorties do not fit its windows with "
                        f"{int(drones[base])} drones (left: "
                        + ", ".join(f"{d} x{n}" for d, n in left.items())
                        + ")"
                    )
                takeoff, drone = best
                count[base, drone] = count.get((base, drone), 0) + 1
                row = _row(day, s, drone, count[base, drone], takeoff, unload_h)
                free[base, drone] = row["landing_h"] + turnaround_h
                rows.append(row)
    table = pd.DataFrame(rows, columns=DELIVERY_COLUMNS)
    local = clock.iso if clock is not None else (lambda hours: "")
    table["takeoff_local"] = [local(h) for h in table["takeoff_h"]]
    table["landing_local"] = [local(h) for h in table["landing_h"]]
    table = table.sort_values(["takeoff_h", "base", "drone"], kind="stable")
    return table.reset_index(drop=True).astype(DELIVERY_TYPES)
