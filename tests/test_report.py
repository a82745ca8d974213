"""The report library: paper tables, comparisons, images, the offline map and the rendering of
notebooks (papermill and nbconvert) on tiny notebooks."""

from __future__ import annotations

import contextlib
import io
import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import geopandas as gpd
import nbformat
import numpy as np
import pandas as pd
import pytest
from affine import Affine
from PIL import Image
from shapely.geometry import LineString

from dronego import report
from dronego.data.field import Field
from dronego.data.grid import Grid
from dronego.errors import ReportError

from helpers import ALBERS, MISSIONS, ROOT, map_bases_and_destinations

NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))


# --------------------------------------------------------------------------- paper tables


def drones() -> pd.DataFrame:
    return pd.read_csv(ROOT / "config" / "fleet" / "drones.csv")


def test_paper_ranges_are_the_model_check_values_and_the_formula_reproduces_them():
    # docs/model.md section 3, in the paper's table order.
    assert PAPER_D == [36.00, 31.39, 28.44, 27.19, 40.13, 32.72, 23.21, 18.97, 47.06, 35.16]
    empty = pd.DataFrame(columns=["drone", "load_lb", "D_km"])
    comparison = report.range_comparison(empty, drones(), 1.3)
    assert (comparison["ours_from"] == "formula (load not in this run)").all()
    assert comparison["our_D_km"].round(2).tolist() == PAPER_D
    assert (comparison["difference_km"].abs() < 1e-9).all()


PAPER_D = report.PAPER_RANGES["paper_D_km"].tolist()


def test_range_comparison_takes_our_value_from_ranges_by_drone_and_load():
    ranges = pd.DataFrame(
        {
            "destination": ["X", "X", "Y"],
            "drone": ["B", "A", "C"],
            "load_lb": [5.0, 5.0, 12.0],
            "D_km": [35.0, np.nan, 18.97],  # B 5 lb off by 1 km; A too heavy (no D)
        }
    )
    comparison = report.range_comparison(ranges, drones(), 1.3).set_index(["drone", "load_lb"])
    assert comparison.loc[("B", 5.0), "our_D_km"] == 35.0
    assert comparison.loc[("B", 5.0), "difference_km"] == pytest.approx(-1.0)
    assert comparison.loc[("B", 5.0), "ours_from"] == "ranges.csv"
    assert comparison.loc[("C", 12.0), "ours_from"] == "ranges.csv"
    assert comparison.loc[("F", 7.0), "ours_from"].startswith("formula")


def test_paper_experiment_is_the_modified_model_with_k8():
    experiments = {
        "preliminary": {"model": "preliminary", "K": 8},
        "k4": {"model": "modified", "K": 4},
        "modified": {"model": "modified", "K": 8},
    }
    assert report.paper_experiment(experiments) == "modified"
    assert report.paper_experiment({"a": {"model": "preliminary", "K": 8}}) == "a"
    assert (
        report.paper_experiment({"p": {"model": "preliminary"}, "m": {"model": "modified", "K": 4}})
        == "m"
    )
    with pytest.raises(ValueError):
        report.paper_experiment({})


def test_pair_comparison_shows_both_pairs_beside_the_paper():
    pairs = pd.DataFrame(
        {
            "experiment": "modified",
            "base": [2, 2, 1, 1],
            "kind": ["max_nc", "max_ccr", "max_nc", "max_ccr"],
            "NC": [200.0, 80.0, 77.0, 58.0],
            "A": [224.0, 80.0, 90.0, 58.0],
            "CCR": [0.89, 1.0, 0.85, 1.0],
            "walker_a": [1, 2, 3, 4],
            "walker_b": [5, 6, 7, 8],
            "reach_importance": 1.0,
            "reach_normalised": [0.09, 0.03, 0.013, 0.01],
        }
    )
    out = report.pair_comparison(pairs)
    assert out["base"].tolist() == [1, 1, 2, 2]
    assert out["kind"].tolist() == ["max CCR", "max NC", "max CCR", "max NC"]
    assert (out["paper_CCR"] == 0.82).all()
    assert "reach_normalised" in out and "reach_importance" not in out


def rules_table() -> pd.DataFrame:
    return pd.DataFrame(
        {
            "experiment": ["k4", "modified", "preliminary", "k12"],
            "K": [4, 8, 8, 12],
            "model": ["modified", "modified", "preliminary", "modified"],
            "feasible_share": [0.77, 0.68, 0.99, 0.61],
            "mean_distance_feasible_m": [13960.0, 19510.0, 99999.0, 23971.0],
            "mean_coverage_feasible": [14.0, 17.8, 99.0, 22.6],
        }
    )


def test_k_ranking_ranks_the_modified_model_experiments():
    rules = rules_table()
    assert report.k_ranking(rules, "mean_coverage_feasible") == "12 best, 4 worst"
    assert report.k_ranking(rules, "feasible_share") == "4 best, 12 worst"  # preliminary ignored
    # Without a model filter the first experiment of each K counts (here preliminary for K 8).
    assert report.k_ranking(rules.iloc[[0, 2, 1, 3]], "feasible_share", model=None) == (
        "8 best, 12 worst"
    )
    assert report.k_ranking(rules.iloc[:1], "mean_coverage_feasible") == "(fewer than two rules)"


def test_table_aligns_text_left_and_rounds_floats():
    frame = pd.DataFrame({"name": ["a", "b"], "value": [1.23456, 2.0], "flag": [True, False]})
    html = report.table(frame, precision=3).to_html()
    assert "1.235" in html and "1.23456" not in html
    assert re.search(r"th\.col0 \{\s*text-align: left", html)  # header of the text column
    assert re.search(r"_row0_col0, #T_\w+_row1_col0 \{\s*text-align: left", html)
    assert "col1 {" not in html and "col2 {" not in html  # numbers and flags stay right
    assert ">0<" not in html  # no index column


def test_linear_fit_text():
    assert report.linear({"intercept": 7.3876, "slope": -2.2913}, "beta") == "7.39 - 2.29 beta"
    assert report.linear({"intercept": 5.5, "slope": 1.944}, "alpha") == "5.50 + 1.94 alpha"


def test_value_span():
    assert report.value_span([1.0, 1.0001]) == "1.00"
    assert report.value_span(pd.Series([0.555, 0.9, np.nan])) == "0.56 to 0.90"
    assert report.value_span([]) == "-"


SUMMARY = {
    "shape": {"rows": 235, "columns": 253},
    "cell_size_m": 100.0,
    "land_cells": 35563,
    "land_area_km2": 355.6,
    "road_cells": 2093,
    "road_cells_per_weight": [
        {"weight": 1.0, "classes": ["secondary"], "cells": 674},
        {"weight": 2.0, "classes": ["motorway"], "cells": 1051},
    ],
    "elevation_m": {"min": -4.6, "max": 351.4},
    "elevation_source_share": {"dem_tile": 0.107, "contour_interpolation": 0.893},
    "contours_vs_dem": {"cells": 3786, "bias_m": 7.6, "rmse_m": 19.8, "correlation": 0.968},
    "destinations": [{"id": "HPS"}, {"id": "PRCH"}],
    "road_classes": [
        {"class": "motorway", "weight": 2.0, "ways": 40},
        {"class": "primary", "weight": 1.414214, "ways": 0},
        {"class": "secondary", "weight": 1.0, "ways": 12},
    ],
    "unweighted_road_classes": [{"class": "residential", "ways": 1200}],
    "crs": "+proj=aea +lat_0=18.4",
    "crs_rule": "auto: Albers equal-area centred on region.bbox",
    "land": {
        "rule": "elevation: sea is ...",
        "flyable": "land cells outside every no-fly zone (band land = 1)",
        "landmasses": [{"cells": 35000, "road_cells": 2000}, {"cells": 563, "road_cells": 93}],
        "landmasses_dropped": 2,
        "cells_dropped": 17,
    },
}


def test_field_key_figures():
    figures = report.field_key_figures(SUMMARY).set_index("quantity")["value"]
    assert figures["grid (rows x columns)"] == "235 x 253"
    assert figures["land cells"] == "35,563"
    assert figures["road cells of weight 2 (motorway)"] == "1,051"
    assert figures["land elevation from contour interpolation"] == "89.3 %"
    assert figures["contours against the DEM (bias, RMSE, correlation)"].startswith(
        "+7.6 m, 19.8 m"
    )
    assert figures["destinations"] == "HPS, PRCH"
    # a configured class that no road carries is named, never listed as if it weighed
    assert figures["road class primary (weight 1.41)"].startswith("absent from the roads input")
    assert not any("secondary (weight" in q for q in figures.index)
    assert figures["road classes of the input that weigh nothing"] == "residential (1,200 ways)"
    crs = "+proj=aea +lat_0=18.4 (auto: Albers equal-area centred on region.bbox)"
    assert figures["grid CRS"] == crs
    assert figures["what counts as land"] == "elevation: sea is ..."
    kept = "2 (35,000, 563); 2 without a road cell dropped (17 cells)"
    assert figures["landmasses kept (cells)"] == kept
    assert figures["land the drones may fly over"].startswith("land cells outside")
    old = {k: v for k, v in SUMMARY.items() if k not in ("land", "crs_rule")}
    quantities = set(report.field_key_figures(old).quantity)
    assert not quantities & {"grid CRS", "what counts as land", "land the drones may fly over"}


def test_plan_and_items_summaries():
    plans = pd.DataFrame(
        {
            "destination": ["HPS", "HPS", "HPS", "PRCH", "PRCH"],
            "drone": ["A", "B", "C", "F", "G"],
            "weight_lb": [4.0, 4.0, 4.0, 12.0, 12.0],
            "D_km": [np.nan, 40.13, 32.72, np.nan, np.nan],
            "feasible": [False, True, True, False, False],
            "outcome": ["too heavy", "placed", "placed", "does not fit", "search limit"],
        }
    )
    summary = report.plan_summary(plans).set_index("destination")
    columns = ["plans", "placed", "too heavy", "does not fit", "search limit"]
    assert summary.loc["HPS", columns].tolist() == [3, 2, 1, 0, 0]
    assert summary.loc["HPS", "best drone"] == "B" and summary.loc["HPS", "best D_km"] == 40.13
    assert summary.loc["PRCH", columns].tolist() == [2, 0, 0, 1, 1]  # undecided is visible
    assert summary.loc["PRCH", "best drone"] == ""


def test_reach_sentence_names_shortfalls_and_tight_margins():
    by_k = pd.DataFrame(
        {
            "k": [1, 2],
            "n_unreachable": [1, 0],
            "shortfalls": ["CMC:4.45", ""],
            "chosen": [False, True],
        }
    )
    assignment = pd.DataFrame(
        {
            "destination": ["HPA", "HIMA"],
            "base": [1, 2],
            "delivery_drone": ["B", "F"],
            "margin_round_trip_km": [22.2, 0.08],
            "tight": [False, True],
            "status": ["reachable", "reachable (tight: 0.08 km margin)"],
        }
    )
    text = report.reach_sentence(assignment, by_k, "round_trip")
    assert "**2 base(s)**" in text and "k = 1: 1 out of reach (CMC:4.45 km short)" in text
    assert "HIMA with drone F (0.08 km)" in text and "Not served" not in text
    short = assignment.assign(
        status=["reachable", "out of reach by 0.50 km with drone F (round_trip)"],
        tight=False,
    )
    text = report.reach_sentence(short, by_k, "round_trip")
    assert "**Not served:** HIMA (base 2): out of reach by 0.50 km" in text
    assert "Tight" not in text

    items = pd.DataFrame(
        {
            "base": [1, 1, 1, 2],
            "kind": ["drone", "package", "package", "package"],
            "name": ["H", "MED1", "MED1", "MED3"],
        }
    )
    wide = report.items_summary(items).set_index("base")
    assert wide.loc[1, "package MED1"] == 2 and wide.loc[2, "package MED1"] == 0
    assert wide.loc[1, "drone H"] == 1


def test_headlines_of_a_small_run():
    ranges = pd.DataFrame(
        {
            "drone": ["B", "C"],
            "load_lb": [5.0, 5.0],
            "D_km": [36.0, 31.3885],
            "MFD_km": [52.6667, 37.3333],
        }
    )
    comparison = report.range_comparison(ranges, drones(), 1.3)
    bases = pd.DataFrame(
        {
            "base": [1, 2],
            "lat": [18.3, 18.33],
            "lon": [-66.78, -65.66],
            "destinations": ["HPA", "CMC"],
        }
    )
    fleet = pd.DataFrame(
        {
            "base": [1, 1, 2],
            "drone": ["B", "H", "F"],
            "role": ["delivery+reconnaissance", "tethered", "delivery"],
        }
    )
    containers = pd.DataFrame(
        {"base": [1, 2], "destinations": ["HPA", "CMC"], "supporting_days": [2805.0, 1710.0]}
    )
    pairs = pd.DataFrame(
        {"base": [1, 1, 2, 2], "kind": ["max_ccr", "max_nc"] * 2, "CCR": [1.0, 0.86, 1.0, 0.9]}
    )
    regression = pd.DataFrame(
        {
            "experiment": "modified",
            "population": ["feasible routes"] * 2 + ["all walkers"] * 2,
            "parameter": ["alpha", "beta"] * 2,
            "intercept": [14.6, 1.0, 5.0, 5.0],
            "slope": [6.47, -2.3, 99.0, 99.0],
            "slope_p": [0.0, 0.0, 0.5, 0.5],
            "r2": [0.022, 0.055, 0.9, 0.9],
        }
    )
    fits = pd.DataFrame(
        {
            "experiment": "modified",
            "population": "feasible routes",
            "n": 2041,
            "parameter": ["alpha", "beta"],
            "prior_mean": [0.5, 0.5],
            "prior_variance": [0.7, 0.05],
            "mean": [0.73, 0.61],
            "variance": [0.98, 0.08],
            "fitted_mean": [0.79, 0.61],
            "fitted_variance": [2.16, 0.088],
            "r2_density": [0.988, 0.988],
            "ks_p": [0.02, 0.35],
            "lilliefors_p": [0.0009, 0.0164],
        }
    )
    ours = report.our_headlines(
        SUMMARY,
        ranges,
        comparison,
        bases,
        fleet,
        containers,
        pairs,
        regression,
        fits,
        rules_table(),
        "modified",
        learning_comparison(),
    )
    keys = [key for key, *_ in report.PAPER_HEADLINES]
    assert set(ours) == set(keys)
    assert ours["grid"] == "235 x 253"
    assert ours["mfd"] == "52.67"
    assert ours["ranges"].endswith("(10 of 10 equal to 2 decimals)")
    assert ours["bases"] == "2"
    assert ours["delivery"] == "B (HPA), F (CMC)"
    assert ours["days"] == "2805 (HPA), 1710 (CMC)"
    assert ours["ccr"] == "max-CCR pair per base: 1.00, 1.00; max-NC pair per base: 0.86, 0.90"
    assert ours["regression"].startswith("feasible routes: alpha: slope 6.47 (p < 1e-06), R² 0.022")
    assert "beta: slope -2.30" in ours["regression"]  # not the all-walkers rows
    assert report.p_value(0.0213) == "0.021"
    assert ours["alpha_fit"] == "0.99 (Lilliefors p <= 0.001; 2041 best feasible routes)"
    assert "Lilliefors p 0.016" in ours["beta_fit"]
    assert ours["alpha_variance"].startswith("0.7 -> 2.16 fitted, 0.98 sample")
    assert "mean 0.61, variance 0.08" in ours["beta_fit"]
    assert ours["k_rule"].startswith("feasible routes, by mean distance: 12 best, 4 worst")
    assert ours["learning"] == (
        "with vs without on the same walkers: feasible share (all walkers) 5.0 to 10.0 points; "
        "feasible routes: mean coverage 50 to 100 %, best route 20 %, top-10 20 %; control "
        "network (random routes): mean feasible coverage 0 to 10 %"
    )
    table = report.headline_table(ours)
    assert table["quantity"].tolist() == [q for _, q, _, _ in report.PAPER_HEADLINES]
    ccr = table.set_index("quantity").loc["CCR of the best pair of routes"]
    assert ccr["paper"] == "0.82"
    assert report.headline_table({}).loc[0, "ours"] == "-"


def test_provenance_and_manifest_tables(tmp_path):
    record = {
        "role": "elevation_tile",
        "mode": "mirror",
        "retrieved_at": "2026-12-13T13:12:13+00:00",
        "files": [
            {
                "path": f"t{i}",
                "bytes": 1_000_000,
                "dataset": "SRTM",
                "source": "NASA",
                "licence": "public domain",
            }
            for i in range(3)
        ],
    }
    # Download records carry source (and for roads the licence) at the top, not per file.
    roads = {
        "role": "roads",
        "mode": "download",
        "source": "Overpass",
        "licence": "ODbL 1.0",
        "files": [{"path": "r", "bytes": 2_000_000, "sha256": "x"}],
    }
    tiles = {
        "role": "elevation_tile",
        "mode": "download",
        "source": "https://example.org/{tile}.tif",
        "files": [{"path": "n19w067.tif", "bytes": 500_000}],
    }
    paths = []
    for name, data in (("elevation", record), ("roads", roads), ("tiles", tiles)):
        (tmp_path / name).mkdir()
        paths.append(tmp_path / name / "provenance.json")
        paths[-1].write_text(json.dumps(data))
    table = report.provenance_table(paths)
    assert table[["role", "files", "MB", "licence"]].values.tolist() == [
        ["elevation_tile", 3, 3.0, "public domain"],
        ["roads", 1, 2.0, "ODbL 1.0"],
        ["elevation_tile", 1, 0.5, "(not recorded)"],
    ]
    assert table["dataset"].tolist() == ["SRTM", "(not recorded)", "(not recorded)"]
    assert table["source"].tolist()[1:] == ["Overpass", "https://example.org/{tile}.tif"]
    manifest = tmp_path / "MANIFEST.csv"
    manifest.write_text(
        "path,role,bytes,sha256,dataset,source,licence,notes\n"
        "a,elevation_tile,1,x,SRTM,NASA,public domain,\n"
        "b,elevation_tile,1,x,SRTM,NASA,public domain,\n"
        "c,roads,1,x,OSM,Geofabrik,ODbL 1.0,\n"
    )
    summary = report.manifest_table(manifest)
    assert summary.values.tolist() == [
        ["SRTM", "NASA", "public domain", "elevation_tile", 2],
        ["OSM", "Geofabrik", "ODbL 1.0", "roads", 1],
    ]
    assert report.OSM_ATTRIBUTION == "© OpenStreetMap contributors, ODbL"


# --------------------------------------------------------------------------- images


def test_compact_image_scales_down_and_falls_back_to_jpeg(tmp_path):
    flat = tmp_path / "flat.png"
    Image.new("RGBA", (3000, 1000), (200, 10, 10, 255)).save(flat)
    data, fmt = report.compact_image(flat, max_width=1200)
    assert fmt == "png" and Image.open(io.BytesIO(data)).size == (1200, 400)
    noisy = tmp_path / "noisy.png"
    rng = np.random.default_rng(0)
    Image.fromarray(rng.integers(0, 255, (600, 800, 4), dtype=np.uint8)).save(noisy)
    data, fmt = report.compact_image(noisy, max_width=1600, max_bytes=100_000)
    image = Image.open(io.BytesIO(data))
    assert fmt == "jpeg" and image.format == "JPEG" and image.size == (800, 600)
    shown = report.show_image(flat, width=500, alt="a flat figure")
    assert shown.format == "png" and shown.width == 500 and shown.alt == "a flat figure"


# --------------------------------------------------------------------------- interactive map


def tiny_field() -> Field:
    """A 30 x 40 field of 100 m cells near San Juan: land in the middle, one road row."""
    grid = Grid(
        crs=ALBERS, transform=Affine(100.0, 0, 40000.0, 0, -100.0, 380000.0), width=40, height=30
    )
    rows, cols = np.mgrid[0:30, 0:40]
    land = ((rows > 3) & (rows < 27) & (cols > 3) & (cols < 37)).astype(np.uint8)
    importance = np.where((rows == 15) & (land == 1), 2.0, 0.0).astype(np.float32)
    elevation = np.where(land == 1, 10.0 * cols + rows, 0.0).astype(np.float32)
    return Field(grid, elevation, importance, land, land.copy())


def map_layers(field: Field):
    bases, destinations = map_bases_and_destinations()
    (bx, by), (dx, dy) = bases.geometry.iloc[0].coords[0], destinations.geometry.iloc[0].coords[0]
    line = LineString([(bx, by), (dx, dy), (bx, by)])
    routes = {
        e: gpd.GeoDataFrame(
            {
                "base": [1, 1, 1],
                "role": ["max_ccr_pair", "fleet", "fleet"],
                "walker": [3, 1, 2],
                "coverage": [5.0, 9.0, 7.0],
                "order": [np.nan, 1.0, 2.0],
                "experiment": e,
            },
            geometry=[line, line, line],
            crs="EPSG:4326",
        )
        for e in ("preliminary", "modified")
    }
    return bases, destinations, routes


def test_field_background_is_a_lonlat_image_of_the_field():
    field = tiny_field()
    data, (west, south, east, north) = report.field_background(field, max_width=30)
    image = Image.open(io.BytesIO(data))
    assert image.format == "JPEG" and image.width <= 30
    from pyproj import Transformer

    to_lonlat = Transformer.from_crs(ALBERS, "EPSG:4326", always_xy=True)
    lon, lat = to_lonlat.transform(42000.0, 378500.0)  # the grid's centre
    assert west < lon < east and south < lat < north
    assert 0.02 < east - west < 0.06 and 0.02 < north - south < 0.04  # 4 km x 3 km


def test_interactive_map_traces_menu_and_offline_html():
    field = tiny_field()
    bases, destinations, routes = map_layers(field)
    fig = report.interactive_map(field, bases, destinations, routes, title="test map")
    names = [t.name for t in fig.data]
    # Per experiment: the fleet routes first (one trace per route), then the pair; then the
    # destinations and the bases.
    assert names == ["base 1: fleet routes"] * 2 + ["base 1: max-CCR pair"] + [
        "base 1: fleet routes"
    ] * 2 + [
        "base 1: max-CCR pair",
        "destinations",
        "bases",
    ]
    visible = [t.visible for t in fig.data]
    assert visible == [True, True, "legendonly", False, False, False, True, True]
    assert [t.showlegend for t in fig.data[:3]] == [True, False, True]
    buttons = fig.layout.updatemenus[0].buttons
    assert [b.label for b in buttons] == ["preliminary", "modified"]
    assert buttons[1].args[0]["visible"] == [
        False,
        False,
        False,
        True,
        True,
        "legendonly",
        True,
        True,
    ]
    assert "walker 2, coverage 7.0" in fig.data[1].hovertemplate
    assert "HPS" in fig.data[-2].hovertext[0] and "base 1" in fig.data[-1].hovertext[0]
    assert fig.layout.images[0].source.startswith("data:image/jpeg;base64,")
    assert fig.layout.yaxis.scaleanchor == "x" and fig.layout.yaxis.scaleratio > 1
    assert 400 <= fig.layout.height <= 800
    assert "OpenStreetMap" in fig.layout.annotations[0].text
    html = report.figure_html(fig)
    assert "<script src=" not in html
    assert re.search(r"plotly\.js v\d", html)  # the library itself, inlined
    assert "Plotly.newPlot" in html


# --------------------------------------------------------------------------- rendering


def notebook(path: Path, *cells: str, parameters: str = "value = 1") -> Path:
    nb = nbformat.v4.new_notebook(
        metadata={
            "kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}
        }
    )
    params = nbformat.v4.new_code_cell(parameters)
    params.metadata["tags"] = ["parameters"]
    nb.cells = [nbformat.v4.new_markdown_cell(f"## Section of {path.stem}"), params]
    nb.cells += [nbformat.v4.new_code_cell(c) for c in cells]
    nbformat.write(nb, path)
    return path


def test_render_notebooks_writes_one_self_contained_html(tmp_path, monkeypatch):
    # A JUPYTER_PATH kernel spec named python3 that cannot start: the report's kernel runs on
    # this interpreter whatever kernel specs are installed.
    broken = tmp_path / "jupyter" / "kernels" / "python3"
    broken.mkdir(parents=True)
    (broken / "kernel.json").write_text(
        json.dumps(
            {
                "argv": ["/nonexistent/python", "-f", "{connection_file}"],
                "display_name": "x",
                "language": "python",
            }
        )
    )
    monkeypatch.setenv("JUPYTER_PATH", str(tmp_path / "jupyter"))
    work = tmp_path / "work"
    work.mkdir()
    (work / "data.txt").write_text("from the working directory")
    Image.new("RGB", (50, 40), (0, 120, 200)).save(work / "figure.png")
    first = notebook(
        tmp_path / "01_first.ipynb",
        "import os, sys\nprint('executable', sys.executable)\nprint('cwd', os.getcwd())",
        "SECRET_CODE_TEXT = open('data.txt').read()\nprint(SECRET_CODE_TEXT, value)",
    )
    second = notebook(
        tmp_path / "02_second.ipynb",
        "from dronego import report\nreport.say(f'**computed** {value * 2}')",
        "from dronego import report\nreport.show_image('figure.png', alt='a blue box')",
        parameters="value = 1\nother = 'default'",
    )
    html_path = tmp_path / "out" / "report.html"
    html_path.parent.mkdir()
    html_path.write_text("old report")
    report.render_notebooks(
        [first, second],
        {"value": 21, "unused": "ignored"},
        html_path,
        kernel_name="python3",
        cwd=work,
        title="Tiny report",
        intro="An intro.",
    )
    html = html_path.read_text()
    assert "old report" not in html
    assert "<h1" in html and "Tiny report" in html and "An intro." in html
    assert "Section of 01_first" in html and "Section of 02_second" in html
    assert f"executable {sys.executable}" in html
    assert f"cwd {work}" in html
    assert "from the working directory 21" in html
    assert "<strong>computed</strong> 42" in html
    assert "SECRET_CODE_TEXT" not in html  # no code cell input
    assert not re.search(r"In&nbsp;\[\d|Out\[\d", html)  # no prompts
    assert re.search(r'<img alt="a blue box" src="data:image/png;base64,', html)
    assert not re.search(r"<script[^>]+src=", html)  # no require.js, MathJax or mermaid CDN
    assert 'href="#Section-of-01_first"' in html  # table of contents
    for name in ("01_first.ipynb", "02_second.ipynb"):
        executed = nbformat.read(html_path.parent / name, as_version=4)
        assert executed.metadata.kernelspec.name == "python3"
        assert any("injected-parameters" in c.metadata.get("tags", []) for c in executed.cells)
    injected = nbformat.read(html_path.parent / "02_second.ipynb", as_version=4).cells[2]
    assert "value = 21" in injected.source and "unused" not in injected.source


def test_a_failing_notebook_names_itself_and_leaves_no_report(tmp_path):
    good = notebook(tmp_path / "01_good.ipynb", "print('fine')")
    bad = notebook(
        tmp_path / "02_bad.ipynb", "import pandas as pd\npd.read_csv('results/missing.csv')"
    )
    out = tmp_path / "out"
    out.mkdir()
    html_path = out / "report.html"
    html_path.write_text("an older report")
    with pytest.raises(ReportError) as error:
        report.render_notebooks([good, bad], {}, html_path, cwd=tmp_path)
    message = str(error.value)
    assert message.startswith("notebook 02_bad.ipynb failed at In [2]: FileNotFoundError")
    assert "results/missing.csv" in message and "Traceback" not in message.splitlines()[0]
    assert not html_path.exists()
    assert [p.name for p in out.iterdir()] == ["01_good.ipynb"]  # no partial 02_bad output


def test_a_render_killed_mid_notebook_leaves_nothing_in_the_output_folder(tmp_path):
    # papermill saves the notebook after every cell: a run killed hard (SIGKILL: no finally
    # runs) must leave no half-written notebook in the output folder
    work, out, scratch = tmp_path / "work", tmp_path / "out", tmp_path / "scratch"
    for folder in (work, out, scratch):
        folder.mkdir()
    slow = notebook(
        tmp_path / "01_slow.ipynb",
        "import os\nopen('started', 'w').write(str(os.getpid()))",
        "import time\ntime.sleep(120)",
    )
    (out / ".01_slow.ipynb.abc123.ipynb").write_text("left by an older run")
    code = (
        "from dronego.report.render import render_notebooks\n"
        f"render_notebooks([{str(slow)!r}], {{}}, {str(out / 'report.html')!r}, "
        f"cwd={str(work)!r})"
    )
    env = {**os.environ, "TMPDIR": str(scratch)}
    run = subprocess.Popen([sys.executable, "-c", code], env=env, start_new_session=True)
    started = work / "started"
    try:
        deadline = time.monotonic() + 120
        while not started.exists() and run.poll() is None and time.monotonic() < deadline:
            time.sleep(0.2)
        assert started.exists(), "the notebook's first cell never ran"
        time.sleep(1.0)  # papermill saves after the first cell
        assert list(scratch.rglob("01_slow.ipynb")), "the partial notebook is in TMPDIR"
        os.killpg(run.pid, signal.SIGKILL)
        run.wait(timeout=30)
    finally:
        if run.poll() is None:
            os.killpg(run.pid, signal.SIGKILL)
        if started.exists():
            with contextlib.suppress(ProcessLookupError, ValueError):
                os.kill(int(started.read_text()), signal.SIGKILL)  # the orphaned kernel
    assert sorted(p.name for p in out.iterdir()) == [], "the stale temporary is gone too"


def test_executed_notebooks_never_overwrite_their_sources(tmp_path):
    source = notebook(tmp_path / "01_only.ipynb", "print('fine')")
    with pytest.raises(ValueError, match="would overwrite"):
        report.render_notebooks([source], {}, tmp_path / "report.html")


# --------------------------------------------------------------------------- the notebooks


def test_notebooks_hold_the_report_sections_in_order():
    headings = []
    for path in NOTEBOOKS:
        nb = nbformat.read(path, as_version=4)
        for cell in nb.cells:
            if cell.cell_type == "markdown":
                headings += re.findall(r"^(#{1,2}) (.+)$", cell.source, flags=re.M)
    assert [text for level, text in headings if level == "##"] == list(report.SECTIONS)
    # The Answer part first (its sections, in order, before any other), then "Reproducing the
    # paper" right before "The field".
    assert NOTEBOOKS[0].name == "01_field_and_fleet.ipynb"
    assert headings[0] == ("#", report.PARTS[0])
    answer = list(report.ANSWER_SECTIONS)
    assert [text for _, text in headings[1 : 1 + len(answer)]] == answer
    assert headings[1 + len(answer)] == ("#", report.PARTS[1])
    assert report.SECTIONS[len(answer)] == "The field"


def rule_inputs() -> set[str]:
    """Named inputs of rule render_report (workflow/rules/report.smk)."""
    text = (ROOT / "workflow" / "rules" / "report.smk").read_text()
    block = text[text.index("rule render_report:") :]
    block = block[block.index("input:") : block.index("output:")]
    return set(re.findall(r"^\s{8}(\w+)=", block, flags=re.M))


def test_notebook_parameters_are_what_the_rule_passes():
    import papermill

    passed = rule_inputs() | {"root", "config_file", "run_name", "experiments", "provenance_json"}
    assert {"notebooks", "data"} <= passed
    for path in NOTEBOOKS:
        nb = nbformat.read(path, as_version=4)
        tagged = [c for c in nb.cells if "parameters" in c.metadata.get("tags", [])]
        assert len(tagged) == 1, path.name
        declared = set(papermill.inspect_notebook(str(path)))
        assert declared <= passed, (path.name, declared - passed)
        assert {"root", "config_file", "run_name"} <= declared, path.name
        assert nb.metadata.kernelspec.name == "python3"
        assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code"), path.name


def learning_comparison() -> pd.DataFrame:
    """A results/learning/comparison.csv of two bases."""
    rows = []
    for base, share, cov, best, d_lo in ((1, 0.60, 4.0, 50.0, 1.0), (2, 0.70, 8.0, 100.0, -0.5)):
        for name, s_gain, c_factor, b_factor in (
            ("without", 0.0, 1.0, 1.0),
            ("with", 0.05 if base == 1 else 0.10, 1.5 if base == 1 else 2.0, 1.2),
            ("control", 0.02, 1.0 if base == 1 else 1.1, 1.0),
        ):
            rows.append(
                {
                    "base": base,
                    "learning": name,
                    "feasible_share": share + s_gain,
                    "feasible_share_lo": share + s_gain - 0.01,
                    "feasible_share_hi": share + s_gain + 0.01,
                    "feasible_routes": int(1000 * (share + s_gain)),
                    "mean_coverage_feasible": cov * c_factor,
                    "mean_coverage_feasible_lo": cov * c_factor - 0.5,
                    "mean_coverage_feasible_hi": cov * c_factor + 0.5,
                    "best_coverage_feasible": best * b_factor,
                    "best_coverage_feasible_lo": best * b_factor - 10,
                    "best_coverage_feasible_hi": best * b_factor,
                    "top10_coverage_feasible": 0.8 * best * b_factor,
                    "top10_coverage_feasible_lo": 0.7 * best * b_factor,
                    "top10_coverage_feasible_hi": 0.9 * best * b_factor,
                    "top10_coverage_feasible_difference_lo": 0.0 if name == "without" else 1.0,
                    "paired_feasible_walkers": 500,
                    # all walkers: always clearly positive, so a verdict that read it (instead
                    # of the walkers feasible in both) would say "helps"
                    "paired_coverage_difference_all": 0.0 if name == "without" else 9.0,
                    "paired_coverage_difference_all_lo": 0.0 if name == "without" else 8.0,
                    "paired_coverage_difference_all_hi": 0.0 if name == "without" else 10.0,
                    "paired_coverage_difference_feasible": 0.0 if name == "without" else 2.0,
                    "paired_coverage_difference_feasible_lo": 0.0 if name == "without" else d_lo,
                    "paired_coverage_difference_feasible_hi": 0.0 if name == "without" else 3.0,
                }
            )
    return pd.DataFrame(rows)


def test_learning_table_and_gains():
    comparison = learning_comparison()
    gains = report.learning_gains(comparison)
    assert gains == {
        "feasible_points": "5.0 to 10.0",
        "mean_percent": "50 to 100",
        "best_percent": "20",
        "top10_percent": "20",
        "significant_everywhere": "no",  # base 2's interval reaches below 0
        "top10_significant_everywhere": "yes",
    }
    assert report.learning_gains(comparison, "control")["mean_percent"] == "0 to 10"
    table = report.learning_table(comparison)
    assert list(table["learning"]) == ["without", "with", "control"] * 2
    assert table.loc[1, "feasible share (all walkers)"] == "0.650 [0.640, 0.660]"
    assert table.loc[1, "best (feasible routes, bootstrap)"] == "60.0 [50.0, 60.0]"
    assert table.loc[0, "paired difference (walkers feasible in both)"] == ""
    assert table.loc[4, "paired difference (walkers feasible in both)"] == "+2.00 [-0.50, +3.00]"
    assert table.loc[4, "paired difference (all walkers)"] == "+9.00 [+8.00, +10.00]"


def test_every_figure_the_notebooks_show_is_displayed():
    """A figure built in the middle of a cell shows only when passed to display()."""
    for path in NOTEBOOKS:
        for cell in nbformat.read(path, as_version=4).cells:
            if cell.cell_type != "code":
                continue
            lines = cell.source.rstrip().splitlines()
            for i, line in enumerate(lines):
                if "report.show_image(" in line and i < len(lines) - 1:
                    assert "display(report.show_image(" in line, (path.name, line)


def test_learning_sentence_follows_the_figures():
    comparison = learning_comparison()
    settings = {
        "train_routes": 300,
        "experiment": "modified",
        "mix": 0.5,
        "walkers_per_base": 10000,
    }
    text = report.learning_sentence(comparison, settings)
    assert "learning **does not help at every base**" in text  # base 2's interval reaches 0
    assert "feasible share of all walkers changes by 5.0 to 10.0 points" in text
    assert "the top-10 mean by 20 % (its bootstrap interval is above 0 at every base)" in text
    assert "comes from what the network learnt from the best routes" in text
    better = comparison.copy()
    better.loc[better["learning"] == "with", "paired_coverage_difference_feasible_lo"] = 0.5
    control = better["learning"] == "control"
    better.loc[control & (better["base"] == 2), "mean_coverage_feasible"] = 50.0
    text = report.learning_sentence(better, settings)
    assert "learning **helps**" in text
    assert "matches or beats the learned network at some base" in text


def plans_csv(tmp_path, name, rows):
    """A missions folder with a plans.csv of ``rows`` (items, waypoints, cells, speed,
    length, route, clearance, zones)."""
    folder = tmp_path / name
    folder.mkdir()
    columns = [
        "items",
        "waypoints",
        "cells",
        "speed_ms",
        "length_m",
        "route_m",
        "min_clearance_m",
        "fenced_zones",
    ]
    frame = pd.DataFrame(rows, columns=columns)
    frame["airborne_min"] = frame["length_m"] / frame["speed_ms"] / 60
    frame.insert(0, "plan", [f"p{i}.plan" for i in range(len(frame))])
    frame.to_csv(folder / "plans.csv", index=False)
    return str(folder)


def test_flight_plan_table_and_sentence(tmp_path):
    folders = {
        "walk: modified": plans_csv(
            tmp_path,
            "walk",
            [(10, 7, 20, 20.0, 1500, 2000, 31.5, 2), (30, 27, 60, 20.0, 4500, 5000, 44.0, 2)],
        ),
        "campaign: planner": plans_csv(
            tmp_path, "campaign", [(20, 17, 100, 20.0, 9000, 9900, 30.0, 2)]
        ),
    }
    plans = report.read_plan_tables(folders)
    table = report.flight_plan_table(plans, 500).set_index("export")
    walk = table.loc["walk: modified"]
    assert walk["plans"] == 2
    assert walk["items: median"] == 20.0
    assert walk["items: largest (limit 500)"] == 30
    assert walk["waypoints per route cell"] == pytest.approx(34 / 80)
    assert walk["speed (m/s)"] == "20"
    assert walk["lowest clearance (m)"] == 31.5
    assert walk["track km"] == pytest.approx(6.0) and walk["route km"] == pytest.approx(7.0)
    assert walk["fenced zones"] == "2"
    assert walk["longest airborne (min)"] == pytest.approx(4500 / 20 / 60)
    assert table.loc["campaign: planner", "items: largest (limit 500)"] == 20
    text = report.flight_plan_sentence(plans, MISSIONS, "B", 79.0, 40.0)
    assert "20.0 m/s" in text and "21.9 m/s (79 km/h), capped" in text
    assert "3 plans keep 28% of their routes' cells" in text  # (7 + 27 + 17) / (20 + 60 + 100)
    assert "at most 30 items (limit 500)" in text and "at least 30.0 m above" in text
    assert "Every plan lands within drone B's 40 min flight time." in text
    slow = report.flight_plan_sentence(plans, MISSIONS, "C", 50.0, 3.0)
    assert "capped" not in slow and "drone C's own speed (50 km/h)" in slow
    # 3.75 and 7.5 min in the air (the longer walk plan, the campaign's) against 3 min
    assert "**2 plans are in the air longer than drone C's 3 min flight time**" in slow
    assert "(1 of walk: modified, 1 of campaign: planner)" in slow


def test_windows_and_clock_sentences():
    windows = pd.DataFrame(
        {
            "start_h": [0.0, 23.9],
            "end_h": [12.7, 24.0],
            "start_local": ["2017-09-21T06:00:00-04:00", "2017-09-22T05:52:00-04:00"],
            "end_local": ["2017-09-21T18:42:00-04:00", "2017-09-22T06:00:00-04:00"],
        }
    )
    text = report.windows_sentence(windows, 24)
    assert "21 Sep 06:00 to 18:42 and 22 Sep 05:52 to 06:00" in text
    assert "12.8 h of flying in the 24 h" in text
    round_clock = windows.iloc[:1].assign(end_h=24.0)
    assert "round the clock" in report.windows_sentence(round_clock, 24)
    summary = pd.DataFrame(
        {
            "source": ["planner", "walk"],
            "scope": ["all", "all"],
            "share_filmed_before": [0.25, 0.0],
            "clock_to_50": ["2017-09-21T12:17:54-04:00", None],
            "clock_to_80": ["2017-09-22T08:56:40-04:00", None],
        }
    )
    summary["hours_to_50"] = [6.3, float("nan")]
    summary["hours_to_80"] = [26.9, float("nan")]
    text = report.clock_sentence(summary, [0.5, 0.8])
    assert "starts from 25.0 % filmed before" in text
    assert "50 % at 21 Sep 12:17 and 80 % at 22 Sep 08:56" in text
    assert "The walk's campaign reaches none of the targets." in text
    # day two: half was filmed before, so 50 % holds at the start (0 h)
    again = summary.assign(share_filmed_before=[0.6, 0.0], hours_to_50=[0.0, float("nan")])
    again.loc[0, "clock_to_50"] = "2017-09-22T05:00:00-04:00"
    assert "50 % already at the start and 80 % at 22 Sep 08:56" in report.clock_sentence(
        again, [0.5, 0.8]
    )


# --------------------------------------------------------------------------- the Answer part


def test_answer_bases_table_lists_each_container():
    bases = pd.DataFrame(
        {
            "base": [2, 1],
            "lat": [18.33, 18.29],
            "lon": [-65.66, -66.78],
            "destinations": ["CMC", "HIMA;HPS"],
            "delivery_drone": ["B", "F"],
        }
    )
    containers = pd.DataFrame(
        {
            "base": [1, 2],
            "destinations": ["HIMA;HPS", "CMC"],
            "MED1_per_day": [3.0, 1.0],
            "MED2_per_day": [1.0, 0.0],
            "MED1": [40, 12],
            "MED2": [13, 0],
            "drone_B": [2, 4],
            "supporting_days": [13.0, 12.0],
        }
    )
    fleet = pd.DataFrame(
        {
            "base": [1, 1, 2],
            "drone": ["F", "B", "B"],
            "role": ["delivery", "reconnaissance", "delivery+reconnaissance"],
            "count": [2, 2, 4],
        }
    )
    table = report.answer_bases_table(bases, containers, fleet)
    assert list(table["base"]) == [1, 2]
    first = table.iloc[0]
    assert first["destinations"] == "HIMA, HPS" and first["delivery drone"] == "F"
    assert first["drones in the container"] == "2 F (delivery), 2 B (reconnaissance)"
    assert first["medical packages"] == "40 MED1, 13 MED2"
    assert first["supporting days"] == 13
    assert table.iloc[1]["drones in the container"] == "4 B (delivery+reconnaissance)"
    assert table.iloc[1]["medical packages"] == "12 MED1, 0 MED2"


def campaign_schedule() -> pd.DataFrame:
    """A schedule.csv of four sorties: three on the first day (one window, 06:00 to 18:00),
    one the next morning."""
    return pd.DataFrame(
        {
            "source": "planner",
            "base": [1, 2, 1, 1],
            "drone": [1, 1, 2, 1],
            "drone_model": ["B", "B", "B", "B"],
            "sortie": [1, 1, 1, 2],
            "takeoff_h": [0.0, 0.0, 0.5, 24.0],
            "landing_h": [0.6, 0.7, 1.2, 24.6],
            "takeoff_local": [
                "2017-09-21T06:00:00-04:00",
                "2017-09-21T06:00:00-04:00",
                "2017-09-21T06:30:00-04:00",
                "2017-09-22T06:00:00-04:00",
            ],
            "landing_local": [
                "2017-09-21T06:36:00-04:00",
                "2017-09-21T06:42:00-04:00",
                "2017-09-21T07:12:00-04:00",
                "2017-09-22T06:36:00-04:00",
            ],
            "flight_km": [40.0, 45.5, 50.0, 40.0],
            "new_coverage": [30.0, 20.0, 10.0, 5.0],
            "cum_share_reach": [0.30, 0.50, 0.60, 0.65],
            "plan": [
                "base_1_drone_1_sortie_01.plan",
                "base_2_drone_1_sortie_01.plan",
                "base_1_drone_2_sortie_01.plan",
                "base_1_drone_1_sortie_02.plan",
            ],
        }
    )


def test_first_day_table_sentence_and_plan_files():
    from dronego.campaign.summary import first_day

    schedule = campaign_schedule()
    windows = pd.DataFrame({"start_h": [0.0, 24.0], "end_h": [12.0, 36.0]})
    day = first_day(schedule, windows)
    table = report.first_day_table(day)
    assert len(table) == 3
    assert list(table["base"]) == [1, 2, 1] and list(table["drone"]) == ["B #1", "B #1", "B #2"]
    assert list(table["take-off (local)"]) == ["21 Sep 06:00", "21 Sep 06:00", "21 Sep 06:30"]
    assert list(table["landing (local)"]) == ["21 Sep 06:36", "21 Sep 06:42", "21 Sep 07:12"]
    assert list(table["reach filmed after landing (%)"]) == pytest.approx([30, 50, 60])
    assert list(table["flight km"]) == [40.0, 45.5, 50.0]
    assert table["plan"].iloc[1] == "base_2_drone_1_sortie_01.plan"
    text = report.first_day_sentence(day, schedule, "planner")
    assert "**3 sorties** (of 4 in the whole campaign) from bases 1, 2" in text
    assert "from 21 Sep 06:00 to 21 Sep 07:12 local time" in text
    assert "60.0 % of the road importance" in text
    assert "no sortie" in report.first_day_sentence(day.iloc[:0], schedule, "planner")
    files = report.plan_files_table(day, "results/campaign/planner/missions")
    assert list(zip(files["base"], files["drone"], files["sorties"], strict=True)) == [
        (1, "B #1", 1),
        (1, "B #2", 1),
        (2, "B #1", 1),
    ]
    assert files["first day's plans"].iloc[0] == "base_1_drone_1_sortie_01.plan"
    text = report.files_text([1, 2], "m", "s.kml", "s.geojson")
    assert "`s.kml` (KML) and `s.geojson` (GeoJSON)" in text
    assert "`results/briefings/base_2.pdf`, `results/briefings/base_2.zip`" in text


def test_target_hours_table_is_the_summary_of_one_source():
    nan = float("nan")
    summary = pd.DataFrame(
        {
            "source": ["walk", "planner", "planner", "planner", "planner"],
            "scope": ["all", "base 2", "island", "all", "base 1"],
            "hours_to_50": [9.0, 3.456, 1.0, 2.004, 0.0],
            "hours_to_95": [nan, nan, 2.0, 30.5, 12.25],
            "clock_to_50": [
                "2017-09-21T15:00:00-04:00",
                "2017-09-21T09:27:21-04:00",
                "2017-09-21T07:00:00-04:00",
                "2017-09-21T08:00:14-04:00",
                "2017-09-21T06:00:00-04:00",
            ],
            "clock_to_95": [
                None,
                None,
                "2017-09-21T08:00:00-04:00",
                "2017-09-22T12:30:00-04:00",
                "2017-09-21T18:15:00-04:00",
            ],
        }
    )
    table = report.target_hours_table(summary, [0.5, 0.95], "planner")
    assert list(table["scope"]) == ["all bases", "base 1", "base 2"]
    assert list(table["50 %: hours"]) == ["2.00", "0.00", "3.46"]
    assert list(table["50 %: local time"]) == ["21 Sep 08:00", "21 Sep 06:00", "21 Sep 09:27"]
    assert list(table["95 %: hours"]) == ["30.50", "12.25", "not reached"]
    assert list(table["95 %: local time"]) == ["22 Sep 12:30", "21 Sep 18:15", ""]
    walk = report.target_hours_table(summary, [0.5], "walk")
    assert list(walk["50 %: hours"]) == ["9.00"]


def test_operation_warnings_only_where_they_apply():
    assignment = pd.DataFrame(
        {
            "destination": ["HPA", "HPS", "CMC"],
            "base": [1, 3, 2],
            "delivery_drone": ["B", "F", "B"],
            "margin_round_trip_km": [3.7, 0.07, -4.3],
            "tight": [False, True, False],
            "status": [
                "reachable",
                "reachable (tight: 0.07 km margin)",
                "out of reach by 4.30 km with drone B (round_trip)",
            ],
        }
    )
    plans = pd.DataFrame(
        {
            "plan": ["a.plan", "b.plan", "c.plan", "d.plan"],
            "items": [100, 501, 500, 20],
            "airborne_min": [40.0, 10.0, 39.0, 40.5],
        }
    )
    containers = pd.DataFrame({"base": [1, 2], "unplaced_drones": [None, "H;H"]})
    no_fly = {"zones": [{"label": "airport", "cells": 40}], "road_cells": 12}
    no_fly["road_importance_share"] = 0.034
    found = report.operation_warnings(
        assignment, no_fly, plans, 500, 40.0, "round_trip", containers
    )
    text = report.warnings_text(found)
    assert "**Unreachable destinations:** CMC (base 2): out of reach by 4.30 km" in text
    assert "HPS from base 3 with drone F (0.07 km to spare" in text and "HPA from" not in text
    assert "base 2: H, H" in text and "base 1" not in text.split("container:**")[1]
    assert "**No-fly zones:** 1 (airport), 12 road cells taken out (3.4 % of" in text
    # at the limit is within it: 500 items and 40 min pass; 501 items and 40.5 min do not
    assert "**Flight plans over limits:** 2 of 4" in text
    assert "b.plan (501 items, 10.0 min), d.plan (20 items, 40.5 min)" in text
    assert text.count("\n- ") == 4 and text.startswith("- ")
    calm = assignment.iloc[:1]
    none = report.operation_warnings(
        calm, {"zones": []}, plans.iloc[[0, 2]], 500, 40.0, "round_trip", containers.iloc[:1]
    )
    assert none == []
    assert report.warnings_text(none).startswith("**Warnings: none.**")


def delivery_schedule() -> pd.DataFrame:
    """A results/delivery/schedule.csv of two days: base 1 (drone B, shared with the
    reconnaissance) flies HPA and CMC with one sortie each, base 3 (drone F) HIMA's day in two
    sorties of one drone."""
    rows = []
    for day, date in ((1, "2017-09-21"), (2, "2017-09-22")):
        base_h = 24.0 * (day - 1)
        for base, drone, kind, sortie, dest, packages, load, t0, t1, margin in (
            (3, 1, "F", 2, "HIMA", "MED3:1", 2.0, 1.5, 2.3, 0.8),
            (1, 2, "B", 1, "CMC", "MED1:1;MED3:1", 4.0, 0.0, 1.1, 0.6 if day == 1 else 0.55),
            (1, 1, "B", 1, "HPA", "MED1:2", 4.0, 0.0, 0.9, 3.2),
            (3, 1, "F", 1, "HIMA", "MED1:1;MED2:1", 5.0, 0.5, 1.25, 0.35),
        ):
            start = pd.Timestamp(f"{date}T06:00:00-04:00")
            rows.append(
                {
                    "day": day,
                    "date": date,
                    "base": base,
                    "drone": drone,
                    "drone_type": kind,
                    "sortie": sortie,
                    "destination": dest,
                    "packages": packages,
                    "load_lb": load,
                    "takeoff_h": base_h + t0,
                    "arrival_h": base_h + t0 + 0.3,
                    "departure_h": base_h + t0 + 0.47,
                    "landing_h": base_h + t1,
                    "takeoff_local": (start + pd.Timedelta(hours=t0)).isoformat(),
                    "landing_local": (start + pd.Timedelta(hours=t1)).isoformat(),
                    "path_km": 10.123,
                    "back_km": 10.5,
                    "margin_km": margin,
                    "out_plan": f"b{base}_{dest}_d{day}_s{sortie}_out.plan",
                    "back_plan": f"b{base}_{dest}_d{day}_s{sortie}_back.plan",
                }
            )
    return pd.DataFrame(rows)


def delivery_summary() -> pd.DataFrame:
    """A results/delivery/summary.csv of the two bases over the two days: base 3 leaves PRCH
    and HPS out of reach and runs out of stock on the second day."""
    return pd.DataFrame(
        {
            "base": [3, 3, 1, 1],
            "day": [1, 2, 2, 1],
            "date": ["2017-09-21", "2017-09-22", "2017-09-22", "2017-09-21"],
            "delivery_drone": ["F", "F", "B", "B"],
            "drones": [1, 1, 2, 2],
            "sorties": [2, 2, 2, 2],
            "drone_hours": [1.55, 1.55, 2.0, 2.0],
            "first_takeoff_local": [
                "2017-09-21T06:30:00-04:00",
                "2017-09-22T06:30:00-04:00",
                "2017-09-22T06:00:00-04:00",
                "2017-09-21T06:00:00-04:00",
            ],
            "latest_landing_local": [
                "2017-09-21T08:18:00-04:00",
                "2017-09-22T08:18:00-04:00",
                "2017-09-22T07:06:00-04:00",
                "2017-09-21T07:06:00-04:00",
            ],
            "worst_margin_km": [0.35, 0.35, 0.55, 0.6],
            "surge_multiple": [1, 1, 3, 4],
            "supporting_days": [1, 1, 29, 29],
            "stock_out_date": ["2017-09-22", "2017-09-22", "2017-10-20", "2017-10-20"],
            "shortfalls": ["PRCH:1.234;HPS:0.4", "PRCH:1.234;HPS:0.4", "", ""],
            "shared": [False, False, True, True],
        }
    )


def test_delivery_timetable_is_one_bases_day_in_take_off_order():
    schedule = delivery_schedule()
    table = report.delivery_timetable(schedule, 1)
    assert list(table["drone"]) == ["B #1", "B #2"]  # both at 06:00: by drone
    assert list(table["destination"]) == ["HPA", "CMC"]
    assert list(table["packages"]) == ["2 MED1", "1 MED1, 1 MED3"]
    assert list(table["take-off (local)"]) == ["21 Sep 06:00", "21 Sep 06:00"]
    assert list(table["landing (local)"]) == ["21 Sep 06:54", "21 Sep 07:06"]
    assert list(table["margin km"]) == [3.2, 0.6]
    assert list(table["out km"]) == [10.123, 10.123] and list(table["back km"]) == [10.5, 10.5]
    assert table["plans"].iloc[1] == "b1_CMC_d1_s1_out.plan, b1_CMC_d1_s1_back.plan"
    later = report.delivery_timetable(schedule, 3, day=2)
    assert list(later["sortie"]) == [1, 2]
    assert list(later["take-off (local)"]) == ["22 Sep 06:30", "22 Sep 07:30"]
    assert list(later["load (lb)"]) == [5.0, 2.0]
    assert report.delivery_timetable(schedule, 2).empty  # no such base


def test_deliveries_table_takes_the_first_day_and_the_worst_of_all_days():
    table = report.deliveries_table(delivery_summary())
    assert list(table["base"]) == [1, 3]
    one, three = table.iloc[0], table.iloc[1]
    assert one["delivery drone"] == "B (also films)" and three["delivery drone"] == "F"
    assert one["first take-off"] == "21 Sep 06:00" and three["latest landing"] == "21 Sep 08:18"
    # the worst margin and the surge of every day: base 1's second day
    assert one["worst margin as flown (km)"] == 0.55
    assert one["surge capacity (x daily demand)"] == 3
    assert (one["stock runs out"], one["supporting days"]) == ("2017-10-20", 29)
    assert one["out of reach as flown"] == ""
    assert three["out of reach as flown"] == "PRCH (1.23 km short), HPS (0.40 km short)"


def test_delivery_sentence_names_the_tightest_sortie_surge_and_stock_out():
    text = report.delivery_sentence(delivery_schedule(), delivery_summary())
    assert "Every day of the horizon (2 days)" in text
    assert "within range as flown (2 out of reach as flown: see the warnings)" in text
    assert "on the first day **4 sorties** to 3 destinations, from 21 Sep 06:00" in text
    assert "until the last lands at 21 Sep 08:18 (base 3)" in text
    assert "**0.35 km** of range as flown (HIMA from base 3)" in text
    assert "base 3's delivery drones fly at most **1x**" in text
    assert "base 3's, on **2017-09-22**" in text
    empty = report.delivery_sentence(delivery_schedule().iloc[:0], delivery_summary())
    assert empty.startswith("**No delivery is flown:**")
    reached = delivery_summary().assign(shortfalls="")
    assert "out of reach" not in report.delivery_sentence(delivery_schedule(), reached)
    # a summary read back from CSV without stock-out dates (no supporting days known)
    undated = delivery_summary().assign(stock_out_date=float("nan"), supporting_days=float("nan"))
    assert "run out" not in report.delivery_sentence(delivery_schedule(), undated)
    assert list(report.deliveries_table(undated)["stock runs out"]) == ["", ""]
    assert report.delivery_warnings(undated.assign(shortfalls=""), delivery_schedule(), 0.1) == []


def test_delivery_warnings_only_where_they_apply():
    found = report.delivery_warnings(delivery_summary(), delivery_schedule(), 1.0)
    assert len(found) == 3
    assert found[0].startswith("**Out of reach as flown:** PRCH from base 3 (1.23 km short), ")
    assert "HPS from base 3 (0.40 km short)" in found[0]
    # the smallest margin per base and destination under 1 km; HPA's 3.2 km is not tight
    assert found[1] == (
        "**Tight delivery margins as flown** (under `fleet.tight_margin_km` = 1 km): "
        "CMC from base 1 with drone B (0.55 km to spare), "
        "HIMA from base 3 with drone F (0.35 km to spare)."
    )
    assert found[2] == "**Stock runs out within the horizon:** base 3 on 2017-09-22."
    calm = delivery_summary()
    calm["shortfalls"] = ""
    calm["stock_out_date"] = "2017-12-31"
    assert report.delivery_warnings(calm, delivery_schedule(), 0.3) == []
    text = report.files_text([1], "m", "s.kml", "s.geojson", "results/delivery")
    assert "`results/delivery/schedule.csv`" in text and "`results/delivery/missions/`" in text
    assert "`results/delivery/paths.kml` (KML)" in text
