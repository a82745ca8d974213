"""Paths as flown (dronego.routes.flown, docs/model.md section 13): straight where nothing is in
the way, round a no-fly zone by a detour of known length, over a ridge with the clearance kept,
and never into a zone, checked by sampling every leg independently (numpy and shapely)."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, box

from dronego.errors import InputDataError
from dronego.export.flight import MissionSettings
from dronego.routes.flown import FlownPaths

from helpers import toy_field

SIZE = 41
SETTINGS = MissionSettings(height_m=50, min_clearance_m=30, altitude_tolerance_m=15)


def cell(row: int, col: int) -> int:
    return row * SIZE + col


def grid_points(field, track) -> np.ndarray:
    """The track's waypoints in grid units (col, row): x right, y down from the top-left."""
    t = field.grid.transform
    return np.column_stack([(track.xy[:, 0] - t.c) / t.a, (track.xy[:, 1] - t.f) / t.e])


def sampled_clearance(field, track, step_m: float = 1.0) -> float:
    """The lowest height above the terrain along the track, sampled every ``step_m`` metres of
    every leg (the terrain under a point is its cell's elevation)."""
    cells = grid_points(field, track)
    size = field.grid.cell_size
    low = np.inf
    for k in range(len(cells) - 1):
        n = max(2, int(np.hypot(*(cells[k + 1] - cells[k])) * size / step_m) + 1)
        s = np.linspace(0.0, 1.0, n)
        x = cells[k, 0] + s * (cells[k + 1, 0] - cells[k, 0])
        y = cells[k, 1] + s * (cells[k + 1, 1] - cells[k, 1])
        z = track.altitude_m[k] + s * (track.altitude_m[k + 1] - track.altitude_m[k])
        rows = np.clip(np.floor(y).astype(int), 0, SIZE - 1)
        cols = np.clip(np.floor(x).astype(int), 0, SIZE - 1)
        low = min(low, float((z - field.elevation[rows, cols]).min()))
    return low


def test_a_clear_straight_line_is_flown_straight_at_height():
    field = toy_field(SIZE, {})
    paths = FlownPaths(field, cell(20, 40), SETTINGS)
    track = paths.track(cell(20, 0))
    assert track.length_m == pytest.approx(4000.0)
    assert track.min_clearance_m == pytest.approx(50.0)
    assert paths.track(cell(0, 0)).length_m == pytest.approx(float(np.hypot(2000, 4000)))


def test_a_zone_across_the_line_forces_the_known_detour():
    field = toy_field(SIZE, {})
    field.no_fly[5:35, 20] = 1  # a wall of zone cells, rows 5 to 34
    paths = FlownPaths(field, cell(20, 40), SETTINGS)
    track = paths.track(cell(20, 0))
    # round the wall's end through the centre of cell (35, 20): two legs of 20 x 15 cells
    assert track.length_m == pytest.approx(2 * float(np.hypot(2000, 1500)))
    assert paths.lengths_km(np.array([cell(20, 0)]))[0] == pytest.approx(5.0)
    zones = shapely.union_all([box(20, r, 21, r + 1) for r in range(5, 35)])
    line = LineString(grid_points(field, track))
    assert line.intersection(zones).length == pytest.approx(0.0, abs=1e-9)


def test_a_ridge_raises_the_3d_length_by_its_climb_and_keeps_the_clearance():
    field = toy_field(SIZE, {})
    field.elevation[:, 20] = 200.0
    track = FlownPaths(field, cell(20, 40), SETTINGS).track(cell(20, 0))
    # it must climb from 50 m to at least 230 m over the ridge and back down to 50 m
    climb = 200.0 + SETTINGS.min_clearance_m - SETTINGS.height_m
    assert track.length_m >= 2 * np.hypot(2000.0, climb) - 1e-6
    assert track.length_m > 4000.0 + 2 * climb / 10
    assert sampled_clearance(field, track) >= SETTINGS.min_clearance_m - 1e-6
    flat = FlownPaths(toy_field(SIZE, {}), cell(20, 40), SETTINGS).track(cell(20, 0))
    assert flat.length_m == pytest.approx(4000.0)


def test_rough_terrain_keeps_the_clearance_along_every_leg():
    rng = np.random.default_rng(3)
    field = toy_field(SIZE, {})
    field.elevation[:] = rng.uniform(0, 120, (SIZE, SIZE)).astype(np.float32)
    field.no_fly[10:30, 15:18] = 1
    paths = FlownPaths(field, cell(20, 38), SETTINGS)
    for start in (cell(20, 1), cell(2, 2), cell(39, 5)):
        track = paths.track(start)
        assert sampled_clearance(field, track) >= SETTINGS.min_clearance_m - 1e-6
        assert track.min_clearance_m >= SETTINGS.min_clearance_m - 1e-6
        horizontal = np.hypot(*np.diff(track.xy, axis=0).T).sum()
        assert track.length_m >= horizontal  # the 3-D length counts the climbs
        zones = shapely.union_all(
            [box(c, r, c + 1, r + 1) for r, c in zip(*np.nonzero(field.no_fly), strict=True)]
        )
        line = LineString(grid_points(field, track))
        assert line.intersection(zones).length == pytest.approx(0.0, abs=1e-9)


def test_the_batch_lengths_are_the_tracks_lengths():
    field = toy_field(SIZE, {})
    field.elevation[:] = (np.arange(SIZE) * 7.0)[None, :].astype(np.float32)
    field.no_fly[5:35, 20] = 1
    paths = FlownPaths(field, cell(20, 40), SETTINGS)
    starts = np.array([cell(20, 0), cell(3, 30), cell(39, 39), cell(20, 40)])
    expected = [paths.track(int(s)).length_m / 1000 for s in starts]
    assert paths.lengths_km(starts) == pytest.approx(expected)


def test_a_destination_closed_in_by_zones_is_an_error():
    field = toy_field(SIZE, {})
    field.no_fly[18:23, 18:23] = 1
    field.no_fly[20, 20] = 0  # the destination, walled in
    paths = FlownPaths(field, cell(20, 20), SETTINGS)
    with pytest.raises(InputDataError, match="closes it in"):
        paths.track(cell(0, 0))
    with pytest.raises(InputDataError, match="no-fly zone"):
        FlownPaths(field, cell(18, 18), SETTINGS)
