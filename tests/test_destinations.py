"""Destination table: validation and placement on the field."""

from __future__ import annotations

import numpy as np
import pytest

from dronego.data.destinations import locate_destinations, read_destinations
from dronego.data.grid import grid_for_bounds
from dronego.errors import InputDataError

from helpers import ALBERS

HEADER = "id,name,lat,lon,MED1,MED2,MED3\n"


def write(tmp_path, text):
    path = tmp_path / "destinations.csv"
    path.write_text(HEADER + text)
    return path


def test_default_destinations_hold_the_model_data(root):
    table = read_destinations(root / "config" / "destinations.csv")
    assert list(table["id"]) == ["CMC", "HIMA", "HPS", "PRCH", "HPA"]
    assert table.set_index("id").loc["PRCH", ["MED1", "MED2", "MED3"]].tolist() == [2, 1, 2]
    assert table["MED1"].sum() == 7 and table["MED2"].sum() == 2 and table["MED3"].sum() == 4
    assert table.set_index("id").loc["HPA", "lon"] == -66.73


@pytest.mark.parametrize(
    ("row", "message"),
    [
        ("X,x,95,-66,1,0,0", r"line 2 \(X\), column lat: '95'"),
        ("X,x,18,-66,1,-1,0", r"line 2 \(X\), column MED2: '-1'"),
        ("X,x,18,abc,1,0,0", r"column lon: 'abc'"),
        ("X,x,18,-66,1.5,0,0", "column MED1"),
        ("X,x,18,-66,1,0,0\nX,y,18,-66,1,0,0", r"duplicate destination id\(s\) \['X'\]"),
    ],
)
def test_bad_rows_are_named(tmp_path, row, message):
    with pytest.raises(InputDataError, match=message):
        read_destinations(write(tmp_path, row + "\n"))


def test_missing_column_and_file(tmp_path):
    path = tmp_path / "d.csv"
    path.write_text("id,name,lat,lon,MED1,MED2\nX,x,18,-66,1,0\n")
    with pytest.raises(InputDataError, match=r"missing column\(s\) \['MED3'\]"):
        read_destinations(path)
    with pytest.raises(InputDataError, match="not found"):
        read_destinations(tmp_path / "nothing.csv")


def test_locate_outside_grid_and_at_sea(tmp_path):
    table = read_destinations(
        write(tmp_path, "IN,in,18.40,-66.10,1,0,0\nFAR,far,18.9,-66.1,1,0,0\n")
    )
    x, y = grid_for_bounds((0, 0, 1, 1), 1, 0, ALBERS).lonlat_to_xy(-66.10, 18.40)
    grid = grid_for_bounds((x - 1000, y - 1000, x + 1000, y + 1000), 100, 0, ALBERS)
    land = np.ones(grid.shape, np.uint8)
    with pytest.raises(InputDataError, match=r"destination FAR .* outside the field grid"):
        locate_destinations(table, grid, land)
    inside = table.iloc[:1]
    located = locate_destinations(inside, grid, land)
    assert (located["row"].iloc[0], located["col"].iloc[0]) == (10, 10)
    land[10, 10] = 0
    with pytest.raises(InputDataError, match=r"destination IN .* sea cell"):
        locate_destinations(inside, grid, land, source="d.csv")


def test_a_destination_inside_a_no_fly_zone_is_named_with_the_zone(tmp_path):
    table = read_destinations(write(tmp_path, "IN,in,18.40,-66.10,1,0,0\n"))
    x, y = grid_for_bounds((0, 0, 1, 1), 1, 0, ALBERS).lonlat_to_xy(-66.10, 18.40)
    grid = grid_for_bounds((x - 1000, y - 1000, x + 1000, y + 1000), 100, 0, ALBERS)
    land = np.ones(grid.shape, np.uint8)
    no_fly = np.zeros(grid.shape, np.uint8)
    other, airport = np.zeros(grid.shape, bool), np.zeros(grid.shape, bool)
    other[0:3, 0:3] = True
    airport[9:12, 9:12] = True
    no_fly[other | airport] = 1
    land[no_fly == 1] = 0  # as the field has it: zone cells are off the land
    zones = [("other", other), ("the airport", airport)]
    with pytest.raises(
        InputDataError,
        match=r"d.csv: destination IN \(18.4, -66.1\) lies inside no-fly zone the airport "
        r"\(row 10, column 10\)",
    ):
        locate_destinations(table, grid, land, source="d.csv", no_fly=no_fly, zones=zones)
    # Without the zones' labels (fleet stage, from the field's no_fly band): still a zone.
    with pytest.raises(InputDataError, match=r"destination IN .* inside a no-fly zone"):
        locate_destinations(table, grid, land, no_fly=no_fly)
    # Outside every zone it is located.
    no_fly[10, 10], land[10, 10] = 0, 1
    located = locate_destinations(table, grid, land, no_fly=no_fly, zones=zones)
    assert (located["row"].iloc[0], located["col"].iloc[0]) == (10, 10)
