"""The reconnaissance campaign in time (docs/model.md section 10).

Every reconnaissance drone flies sorties back to back: a sortie whose flight plan is L km
long is in the air L / V hours (V the schedule's speed, km/h: the drone's, at most
``missions.max_speed_ms``), then ``turnaround_min`` minutes on the ground. Sorties take off
and land inside one flying window (:mod:`dronego.campaign.daylight`; round the clock: one
window, the horizon). The sorties are planned in time order: the next drone to be free (ties:
the lower base, then the lower drone number) takes, from its base's pool of candidate routes,
the one that films the most road importance not filmed yet (before the campaign, or by any
sortie planned before it) and that lands before its window ends. A drone free outside a
window waits for the next; one for which nothing that adds anything fits the rest of its
window waits for the next window; it stops when no window is left.

A route's cells are claimed when its sortie is planned (at take-off), so two drones in the air
never film the same cells twice; the footage counts as filmed when the drone lands, so the
coverage curve steps up at landings.

A drone that also flies medical deliveries (docs/model.md section 13) shares one timeline with
them: its delivery sorties come first (``busy`` intervals, take-off to landing at the base),
and a reconnaissance sortie [a, b] keeps the turnaround from each of them, (s, e):
b + turnaround <= s or e + turnaround <= a. A drone free at t with a delivery later in its
window has room until min(window end, s - turnaround); when nothing fits there, it waits until
e + turnaround. A candidate that would film less than its base's ``min_gain`` (road
importance) adds nothing: it is not flown, as one that films nothing new.
"""

from __future__ import annotations

import heapq
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from dronego.campaign.daylight import (
    Clock,
    Window,
    flying_windows,
    parse_start,
    resolve_timezone,
)
from dronego.errors import ConfigError, InputDataError
from dronego.export.settings import MissionSettings
from dronego.fleet.selection import reconnaissance_drone
from dronego.fleet.tables import Fleet
from dronego.routes.geometry import route_cells

#: Columns of a campaign schedule (:func:`schedule_campaign`) and their types, docs/outputs.md.
SCHEDULE_TYPES = {
    "base": "int64",
    "drone": "int64",
    "sortie": "int64",
    "candidate": "int64",
    "takeoff_h": "float64",
    "landing_h": "float64",
    "takeoff_local": "object",
    "landing_local": "object",
    "length_km": "float64",
    "flight_km": "float64",
    "own_coverage": "float64",
    "new_coverage": "float64",
}
SCHEDULE_COLUMNS = list(SCHEDULE_TYPES)


@dataclass(frozen=True)
class CampaignSettings:
    """``hours``: the horizon (h) every sortie lands within; ``turnaround_min``: minutes on
    the ground between a landing and the next take-off of the same drone; ``speed_kmh``: the
    schedule's speed (km/h: the reconnaissance drone's, at most ``missions.max_speed_ms``);
    ``windows``: the flying windows (hours since the start, in order; None: round the clock);
    ``clock``: local times of hours since ``campaign.start`` (None: no local times)."""

    hours: float = 24.0
    turnaround_min: float = 30.0
    speed_kmh: float = 79.0
    windows: tuple[Window, ...] | None = None
    clock: Clock | None = None

    @classmethod
    def from_config(
        cls,
        campaign: Mapping[str, Any],
        fleet: Fleet,
        missions: Mapping[str, Any] | None = None,
        bbox: Sequence[float] | None = None,
    ) -> CampaignSettings:
        """Validated settings from ``campaign.hours`` and ``turnaround_min``, the
        reconnaissance drone's speed (capped at ``missions.max_speed_ms`` when ``missions``
        is given; the only key read there) and, when ``campaign`` has ``start``, the flying
        windows of ``campaign.start``, ``timezone`` and ``windows`` (``bbox``: region.bbox,
        for the daylight and the automatic time zone)."""
        drone = reconnaissance_drone(fleet)
        speed_kmh = float(fleet.drones.loc[drone, "speed_kmh"])
        if missions is not None:
            cap = MissionSettings(max_speed_ms=float(missions["max_speed_ms"]))
            speed_kmh = cap.speed_ms(speed_kmh) * 3.6
        hours = float(campaign["hours"])
        windows, clock = None, None
        if "start" in campaign:
            zone = resolve_timezone(campaign.get("timezone", "auto"), bbox)
            clock = Clock(parse_start(campaign["start"], zone))
            if campaign.get("windows") is not None:
                windows = flying_windows(clock, hours, campaign["windows"], bbox)
        settings = cls(
            hours=hours,
            turnaround_min=float(campaign["turnaround_min"]),
            speed_kmh=speed_kmh,
            windows=windows,
            clock=clock,
        )
        settings.validate()
        return settings

    def validate(self) -> None:
        """Raise :class:`ConfigError` naming the key of a bad setting."""
        if not self.hours > 0:
            raise ConfigError(f"config key campaign.hours: {self.hours} is not > 0")
        if not self.turnaround_min >= 0:
            raise ConfigError(
                f"config key campaign.turnaround_min: {self.turnaround_min} is not >= 0"
            )
        if not self.speed_kmh > 0:
            raise ConfigError(
                f"the reconnaissance drone's speed must be > 0 km/h, got {self.speed_kmh}"
            )
        for begin, end in self.windows or ():
            if not 0 <= begin < end <= self.hours + 1e-9:
                raise ConfigError(
                    f"config key campaign.windows: window {begin:g} h to {end:g} h is not "
                    f"inside the horizon of {self.hours:g} h"
                )

    def flight_windows(self) -> tuple[Window, ...]:
        """The flying windows (hours since the start, in order): ``windows``, or the whole
        horizon when there are none (round the clock)."""
        return ((0.0, float(self.hours)),) if self.windows is None else self.windows

    def local(self, hours: float) -> str:
        """The local ISO 8601 time ``hours`` after the start (empty without a clock)."""
        return self.clock.iso(hours) if self.clock is not None else ""

    def sortie_hours(self, length_m: float) -> float:
        """Time in the air (h) of a sortie whose flight plan is ``length_m`` metres long."""
        return length_m / 1000.0 / self.speed_kmh

    def sorties_per_drone(self, budget_m: float) -> int:
        """Sorties of at most ``budget_m`` metres one drone can always fly within the
        windows: back to back from the start of each window (each a sortie plus a turnaround
        after the one before), every one landing before its window ends."""
        flight = self.sortie_hours(budget_m)
        turnaround = self.turnaround_min / 60.0
        count, free = 0, 0.0
        for begin, end in self.flight_windows():
            takeoff = max(free, begin)
            if takeoff + flight > end + 1e-9:
                continue
            n = int(np.floor((end - takeoff - flight) / (flight + turnaround) + 1e-9)) + 1
            count += n
            free = takeoff + n * flight + n * turnaround
        return count


@dataclass
class Pool:
    """The candidate sorties of one base: ``routes`` (flat cell indices, base first and last),
    their 3-D lengths ``length_m`` (m) and ``ids`` (the walker, or the planned route's number),
    best first: the scheduler breaks ties by this order."""

    routes: list[np.ndarray]
    length_m: np.ndarray
    ids: np.ndarray

    def __post_init__(self) -> None:
        self.length_m = np.asarray(self.length_m, dtype=float)
        self.ids = np.asarray(self.ids, dtype=np.int64)
        if not len(self.routes) == len(self.length_m) == len(self.ids):
            raise ValueError("a pool's routes, lengths and ids differ in number")


def filmed_cells(route: np.ndarray, width: int) -> np.ndarray:
    """The distinct flat cells a route films: those it visits or overflies (docs/model.md
    section 6)."""
    return route_cells(np.asarray(route, dtype=np.int64), width)


class _Candidates:
    """A pool's road cells, concatenated, for the new coverage of every candidate at once."""

    def __init__(self, pool: Pool, importance: np.ndarray, width: int) -> None:
        cells = [filmed_cells(r, width) for r in pool.routes]
        roads = [c[importance[c] > 0] for c in cells]
        self.own = np.array([float(importance[c].sum()) for c in roads])
        keep = np.flatnonzero([len(c) > 0 for c in roads])
        self.index = keep
        self.cells = np.concatenate([roads[i] for i in keep]) if len(keep) else np.zeros(0, int)
        sizes = np.array([len(roads[i]) for i in keep], dtype=np.int64)
        self.starts = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.int64)
        self.weights = importance[self.cells]
        self.left = np.ones(len(keep), dtype=bool)

    def gains(self, filmed: np.ndarray) -> np.ndarray:
        """New coverage of each kept candidate given the ``filmed`` cells (bool, flat)."""
        if not len(self.index):
            return np.zeros(0)
        return np.add.reduceat(np.where(filmed[self.cells], 0.0, self.weights), self.starts)


def _window_at(windows: Sequence[Window], t: float) -> int | None:
    """The index of the first window that ends after ``t`` (None: none is left)."""
    for i, (_, end) in enumerate(windows):
        if t < end - 1e-9:
            return i
    return None


#: A drone's busy intervals: (start_h, end_h) of its other sorties, hours since the start.
Busy = Sequence[tuple[float, float]]


def busy_intervals(schedule: pd.DataFrame) -> dict[tuple[int, int], list[tuple[float, float]]]:
    """(base, drone) -> the (takeoff_h, landing_h) of its sorties in ``schedule`` (a table
    with columns base, drone, takeoff_h and landing_h, hours since the start, e.g. the
    delivery schedule), sorted by take-off. Raises :class:`InputDataError` naming a missing
    column or a row that lands before it takes off."""
    needed = ["base", "drone", "takeoff_h", "landing_h"]
    missing = [c for c in needed if c not in schedule.columns]
    if missing:
        raise InputDataError(f"a schedule of busy intervals lacks the columns {missing}")
    busy: dict[tuple[int, int], list[tuple[float, float]]] = {}
    for i, row in enumerate(schedule[needed].itertuples(index=False)):
        takeoff, landing = float(row.takeoff_h), float(row.landing_h)
        if not takeoff <= landing:
            raise InputDataError(
                f"schedule row {i} (base {row.base}, drone {row.drone}): landing_h {landing} "
                f"is not at or after takeoff_h {takeoff}"
            )
        busy.setdefault((int(row.base), int(row.drone)), []).append((takeoff, landing))
    return {key: sorted(spans) for key, spans in sorted(busy.items())}


def _blocked_until(spans: Busy, t: float, turnaround: float) -> float | None:
    """The end of a busy interval plus the turnaround when a take-off at ``t`` would be
    within the turnaround of it (or during it); None when ``t`` is clear."""
    for start, end in spans:
        if start - turnaround + 1e-9 < t < end + turnaround - 1e-9:
            return end + turnaround
    return None


def _room(spans: Busy, t: float, window_end: float, turnaround: float) -> tuple[float, float]:
    """The latest landing of a sortie taking off at a clear ``t`` (h): the window's end or,
    earlier, the next busy interval's start less the turnaround; and when the drone is free
    again if nothing fits (that interval's end plus the turnaround; NaN: the next window)."""
    for start, end in spans:
        if start - turnaround >= t - 1e-9 and start - turnaround < window_end:
            return start - turnaround, end + turnaround
    return window_end, float("nan")


def _pick(
    pool: Pool,
    cand: _Candidates,
    gains: np.ndarray,
    least: float,
    flight_m: np.ndarray,
    room_m: float,
    flown_m: Callable[[np.ndarray], float] | None,
) -> int | None:
    """The kept candidate of most ``gains`` (ties: the first in pool order), at least
    ``least`` and above 0, whose flight (``flight_m``, m: measured here with ``flown_m`` the
    first time it is a best, NaN until then) fits ``room_m``; None: none."""
    while True:
        fits = (gains > 0) & (gains >= least) & ~(flight_m > room_m)  # NaN: may fit
        if not fits.any():
            return None
        best = int(np.argmax(np.where(fits, gains, -1.0)))
        if not np.isnan(flight_m[best]):
            return best
        route = pool.routes[cand.index[best]]
        length = pool.length_m[cand.index[best]]
        flight_m[best] = float(length if flown_m is None else flown_m(route))


def schedule_campaign(
    pools: Mapping[int, Pool],
    drones: Mapping[int, int],
    importance: np.ndarray,
    width: int,
    settings: CampaignSettings,
    flown_m: Callable[[np.ndarray], float] | None = None,
    filmed_before: np.ndarray | None = None,
    busy: Mapping[tuple[int, int], Busy] | None = None,
    min_gain: Mapping[int, float] | None = None,
) -> tuple[pd.DataFrame, list[np.ndarray]]:
    """The campaign's sorties in take-off order (see the module docstring).

    ``pools``: base -> candidate sorties; ``drones``: base -> number of reconnaissance drones
    (numbered 1, 2, ... within the base); ``importance``: road importance of every field cell
    (flat); ``width``: the field's width in cells; ``flown_m``: the length (m) of the flight
    plan of a route, its airborne time at ``settings.speed_kmh`` (None: the pool's length);
    it is called only for the candidates the scheduler picks, once each; ``filmed_before``:
    the cells (bool, flat) filmed before the campaign, which add nothing; ``busy``: (base,
    drone) -> the drone's other sorties (take-off, landing: hours since the start, e.g. its
    deliveries), which every sortie keeps the turnaround from (None: none); ``min_gain``:
    base -> the least new coverage (road importance) a sortie of the base must film to be
    flown (None: any above 0). Returns the schedule
    (columns :data:`SCHEDULE_COLUMNS`: ``sortie`` counts the drone's sorties from 1,
    ``candidate`` is the pool id of the route flown, ``length_km`` the route's length and
    ``flight_km`` its flight plan's, ``own_coverage`` what it films alone, ``new_coverage``
    what was not filmed before it) and the routes flown, in its row order."""
    settings.validate()
    importance = np.asarray(importance, dtype=float).ravel()
    windows = settings.flight_windows()
    turnaround = settings.turnaround_min / 60.0
    busy = {k: sorted((float(a), float(b)) for a, b in v) for k, v in (busy or {}).items()}
    candidates = {b: _Candidates(pools[b], importance, width) for b in sorted(pools)}
    flights = {b: np.full(len(candidates[b].index), np.nan) for b in candidates}
    filmed = np.zeros(importance.size, dtype=bool)
    if filmed_before is not None:
        filmed |= np.asarray(filmed_before, dtype=bool).ravel()
    free = [(0.0, int(b), d) for b in sorted(drones) if b in pools for d in range(1, drones[b] + 1)]
    heapq.heapify(free)
    count: dict[tuple[int, int], int] = {}
    rows, flown = [], []
    while free:
        takeoff, base, drone = heapq.heappop(free)
        at = _window_at(windows, takeoff)
        if at is None:
            continue  # no window left: the drone stays on the ground
        if takeoff < windows[at][0]:
            heapq.heappush(free, (windows[at][0], base, drone))  # waits for the window
            continue
        spans = busy.get((base, drone), ())
        blocked = _blocked_until(spans, takeoff, turnaround)
        if blocked is not None:
            heapq.heappush(free, (blocked, base, drone))  # waits for its other sortie
            continue
        room_end, after = _room(spans, takeoff, windows[at][1], turnaround)
        pool, cand, flight_m = pools[base], candidates[base], flights[base]
        room_m = (room_end - takeoff) * settings.speed_kmh * 1e3
        gains = np.where(cand.left, cand.gains(filmed), -1.0)
        least = float(min_gain.get(base, 0.0)) if min_gain is not None else 0.0
        pick = _pick(pool, cand, gains, least, flight_m, room_m, flown_m)
        if pick is None:
            if after == after:  # nothing fits before its other sortie: free again after it
                heapq.heappush(free, (after, base, drone))
            elif at + 1 < len(windows):  # nothing that adds fits this window: the next one
                heapq.heappush(free, (windows[at + 1][0], base, drone))
            continue
        cand.left[pick] = False
        route = pool.routes[cand.index[pick]]
        filmed[filmed_cells(route, width)] = True
        landing = takeoff + settings.sortie_hours(float(flight_m[pick]))
        count[base, drone] = count.get((base, drone), 0) + 1
        rows.append(
            {
                "base": base,
                "drone": drone,
                "sortie": count[base, drone],
                "candidate": int(pool.ids[cand.index[pick]]),
                "takeoff_h": takeoff,
                "landing_h": landing,
                "takeoff_local": settings.local(takeoff),
                "landing_local": settings.local(landing),
                "length_km": float(pool.length_m[cand.index[pick]]) / 1000.0,
                "flight_km": float(flight_m[pick]) / 1000.0,
                "own_coverage": float(cand.own[cand.index[pick]]),
                "new_coverage": float(gains[pick]),
            }
        )
        flown.append(np.asarray(route, dtype=np.int64))
        heapq.heappush(free, (landing + turnaround, base, drone))
    return pd.DataFrame(rows, columns=SCHEDULE_COLUMNS).astype(SCHEDULE_TYPES), flown


def coverage_curve(
    schedule: pd.DataFrame,
    routes: Sequence[np.ndarray],
    importance: np.ndarray,
    width: int,
    scopes: Mapping[str, np.ndarray],
    filmed_before: np.ndarray | None = None,
) -> pd.DataFrame:
    """The filmed share of each scope's road importance against hours: a point at 0 h (what
    was filmed before the campaign, ``filmed_before``: bool, flat; None: nothing) and one at
    every landing (columns scope, hours, filmed, total, share). ``scopes``: name -> flat
    cells of the scope (e.g. the road cells within reach of one base, of all bases, or the
    island's); a cell counts once it is filmed by a sortie that has landed."""
    importance = np.asarray(importance, dtype=float).ravel()
    order = np.argsort(schedule["landing_h"].to_numpy(), kind="stable")
    rows = []
    for name, cells in scopes.items():
        member = np.zeros(importance.size, dtype=bool)
        member[np.asarray(cells, dtype=np.int64)] = True
        total = float(importance[member].sum())
        filmed = np.zeros(importance.size, dtype=bool)
        if filmed_before is not None:
            filmed |= np.asarray(filmed_before, dtype=bool).ravel() & member
        done = float(importance[filmed].sum())
        rows.append({"scope": name, "hours": 0.0, "filmed": done, "total": total})
        for i in order:
            cells_i = filmed_cells(routes[i], width)
            new = cells_i[member[cells_i] & ~filmed[cells_i]]
            filmed[new] = True
            done += float(importance[new].sum())
            rows.append(
                {
                    "scope": name,
                    "hours": float(schedule["landing_h"].iloc[i]),
                    "filmed": done,
                    "total": total,
                }
            )
    curve = pd.DataFrame(rows, columns=["scope", "hours", "filmed", "total"])
    curve["share"] = np.where(curve["total"] > 0, curve["filmed"] / curve["total"], np.nan)
    return curve


def pool_shares(
    pools: Mapping[int, Pool],
    importance: np.ndarray,
    width: int,
    scopes: Mapping[str, np.ndarray],
    filmed_before: np.ndarray | None = None,
) -> dict[str, float]:
    """The share of each scope's road importance that all candidates of all pools together
    film, with what was filmed before the campaign (``filmed_before``: bool, flat): the most
    any campaign flying them can reach, whatever its horizon."""
    importance = np.asarray(importance, dtype=float).ravel()
    routes = [filmed_cells(r, width) for pool in pools.values() for r in pool.routes]
    union = np.zeros(importance.size, dtype=bool)
    if filmed_before is not None:
        union |= np.asarray(filmed_before, dtype=bool).ravel()
    if routes:
        union[np.concatenate(routes)] = True
    shares = {}
    for name, cells in scopes.items():
        cells = np.asarray(cells, dtype=np.int64)
        total = float(importance[cells].sum())
        shares[name] = float(importance[cells[union[cells]]].sum()) / total if total else np.nan
    return shares


def hours_to(curve: pd.DataFrame, scope: str, share: float) -> float:
    """The first hour at which ``scope``'s filmed share reaches ``share`` (NaN: never)."""
    points = curve[(curve["scope"] == scope) & (curve["share"] >= share - 1e-12)]
    return float(points["hours"].min()) if len(points) else float("nan")
