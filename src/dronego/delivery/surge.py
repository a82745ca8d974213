"""Surge capacity (docs/model.md section 13): the largest whole multiple of a base's daily
delivery sorties that its delivery drones can fly inside one day's windows.

Each sortie takes off and lands inside one window, and a drone keeps the turnaround on the
ground between two of its sorties (also from one window to the next). The multiple is exact:
an integer programme (:func:`scipy.optimize.milp`, HiGHS) over y[i, d, w], the copies of
sortie i flown by drone d in window w, and the continuous s[d, w], when drone d starts flying
in window w. Drone d's sorties of window w fly back to back from s[d, w] (take-off and landing
inside the window: the window holds them when their hours, each plus the turnaround, fit its
length plus one turnaround), and its sorties of the next window start no earlier than the last
landing of this one plus the turnaround. The programme maximises m with every sortie flown
m times.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import numpy as np
from scipy.optimize import Bounds, LinearConstraint, milp

from dronego.campaign.daylight import Window
from dronego.errors import ConfigError, InputDataError

#: Slack (h) of the windows' capacity, for sorties that fill a window exactly.
EPS = 1e-9


def _check(
    durations: np.ndarray, drones: int, windows: Sequence[Window], turnaround_min: float
) -> None:
    """Raise for no sorties, bad sortie hours, drones, turnaround or windows."""
    if not len(durations):
        raise InputDataError("surge capacity of no delivery sorties: the multiple is undefined")
    if not (np.isfinite(durations).all() and (durations > 0).all()):
        raise InputDataError(f"sortie hours must be finite and > 0, got {durations.tolist()}")
    if drones < 0:
        raise InputDataError(f"a base cannot have {drones} delivery drones")
    if not turnaround_min >= 0:
        raise ConfigError(f"config key campaign.turnaround_min: {turnaround_min} is not >= 0")
    for begin, end in windows:
        if not end > begin:
            raise InputDataError(f"window {begin:g} h to {end:g} h does not end after it starts")
    spans = sorted((float(b), float(e)) for b, e in windows)
    for (_, end), (begin, _) in itertools.pairwise(spans):
        if begin < end:
            raise InputDataError(
                f"the windows overlap: one ends at {end:g} h, one starts at {begin:g} h"
            )


def _fits(sizes: np.ndarray, room: float, floor: float) -> list[np.ndarray]:
    """The count vectors of sorties (``sizes``: hours, each with the turnaround after it)
    whose hours fit ``room`` that matter: those over ``floor`` hours, and of those within it,
    only the ones no sortie more fits within it (``floor`` = ``room``: only those no sortie
    more fits)."""
    order = np.argsort(-sizes, kind="stable")  # the shortest last: its count is chosen
    ordered = sizes[order]
    least = float(sizes.min())
    found: list[np.ndarray] = []

    def emit(counts: list[int]) -> None:
        vector = np.zeros(len(sizes), dtype=np.int64)
        vector[order] = counts
        found.append(vector)

    def extend(j: int, load: float, counts: list[int]) -> None:
        size = float(ordered[j])
        most = int(np.floor((room - load) / size + EPS))
        if j + 1 < len(ordered):
            for n in range(most, -1, -1):
                extend(j + 1, load + n * size, [*counts, n])
            return
        within = int(np.floor((floor - load) / size + EPS)) if floor >= load - EPS else -1
        for n in range(most, within, -1):  # over the floor
            emit([*counts, n])
        if within >= 0 and floor - load - within * size < least - EPS:
            emit([*counts, within])  # within the floor, and nothing more fits there

    extend(0, 0.0, [])
    return found


def _maximal(patterns: np.ndarray) -> np.ndarray:
    """The rows of ``patterns`` that no other row holds (componentwise >=, not equal): taken
    by falling sum, each row checked against the rows kept before it (only a row of a larger
    sum can hold it, and one that does is held by a kept one)."""
    patterns = np.unique(patterns, axis=0)
    patterns = patterns[np.argsort(-patterns.sum(axis=1), kind="stable")]
    kept = np.zeros((0, patterns.shape[1]), dtype=patterns.dtype)
    for row in patterns:
        if not np.all(kept >= row, axis=1).any():
            kept = np.vstack([kept, row])
    return kept


def _group_patterns(kinds: np.ndarray, group: Sequence[Window], turnaround_h: float) -> np.ndarray:
    """The counts of each sortie (rows: one per pattern, columns: ``kinds``) that one drone
    can fly in ``group``, windows closer together than the turnaround: in each window back to
    back from its start, or from the last landing of the window before plus the turnaround;
    only the patterns no other holds."""
    sizes = kinds + turnaround_h
    found: list[np.ndarray] = []

    def fly(w: int, free: float, total: np.ndarray) -> None:
        if w == len(group):
            found.append(total)
            return
        start = max(group[w][0], free)
        room = group[w][1] - start + turnaround_h
        # loads that end before the next window's start leave it the same: only the fullest
        floor = group[w + 1][0] - start if w + 1 < len(group) else room
        for counts in _fits(sizes, room, min(floor, room)):
            fly(w + 1, start + float(np.dot(counts, sizes)), total + counts)

    fly(0, -np.inf, np.zeros(len(kinds), dtype=np.int64))
    patterns = np.array(found, dtype=np.int64)
    return patterns if len(group) == 1 else _maximal(patterns)


def _groups(windows: Sequence[Window], turnaround_h: float) -> list[list[Window]]:
    """The windows in runs whose gaps are shorter than the turnaround (a drone's sorties in
    one run depend on one another; runs do not)."""
    groups: list[list[Window]] = []
    for begin, end in windows:
        if groups and begin - groups[-1][-1][1] < turnaround_h - EPS:
            groups[-1].append((begin, end))
        else:
            groups.append([(begin, end)])
    return groups


def surge_multiple(
    durations_h: Sequence[float],
    drones: int,
    windows: Sequence[Window],
    turnaround_min: float,
) -> int:
    """The largest whole m such that m copies of every sortie of one day (``durations_h``:
    take-off to landing at the base, hours, unload included) are flown by ``drones`` drones
    inside ``windows`` (one day's windows, hours, not overlapping), each sortie inside one
    window and ``turnaround_min`` minutes on the ground between two sorties of a drone (see
    the module docstring). 0 when even one day's sorties do not fit. Raises
    :class:`InputDataError` for no sorties, a sortie of no positive length, or a window that
    does not end after it starts."""
    durations = np.asarray(durations_h, dtype=float).ravel()
    drones = int(drones)
    _check(durations, drones, windows, turnaround_min)
    windows = sorted((float(b), float(e)) for b, e in windows)
    if drones == 0 or not windows:
        return 0
    t = float(turnaround_min) / 60.0
    lengths = np.array([e - b for b, e in windows])
    if durations.max() > lengths.max() + EPS:
        return 0
    kinds, counts = np.unique(durations, return_counts=True)
    # the capacity bound: every drone busy, turnarounds included, in every window
    need = float((counts * (kinds + t)).sum())
    bound = math.floor(drones * float((lengths + t).sum()) / need + EPS)
    if bound < 1:
        return 0
    patterns = [_group_patterns(kinds, g, t) for g in _groups(windows, t)]
    columns = np.concatenate(patterns)  # z[g, p]: the drones flying pattern p in run g
    n = len(columns)
    a = np.zeros((len(patterns) + len(kinds), n + 1))
    at = 0
    for g, group in enumerate(patterns):  # at most every drone in each run
        a[g, at : at + len(group)] = 1.0
        at += len(group)
    a[len(patterns) :, :n] = columns.T  # every sortie flown at least m times
    a[len(patterns) :, n] = -counts
    low = np.concatenate([np.full(len(patterns), -np.inf), np.zeros(len(kinds))])
    high = np.concatenate([np.full(len(patterns), float(drones)), np.full(len(kinds), np.inf)])
    objective = np.zeros(n + 1)
    objective[n] = -1.0
    upper = np.concatenate([np.full(n, float(drones)), [float(bound)]])
    result = milp(
        objective,
        constraints=LinearConstraint(a, low, high),
        integrality=np.ones(n + 1),
        bounds=Bounds(np.zeros(n + 1), upper),
    )
    if result.status != 0 or result.x is None:
        raise RuntimeError(f"the surge programme failed: {result.message}")
    return round(float(result.x[-1]))
