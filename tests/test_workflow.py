"""End-to-end: the Snakemake workflow on config/test.yaml, in temporary working directories.

The tests that read a plain run of config/test.yaml read the session's shared run
(``shared_run``, tests/conftest.py) and never change it; the others run their own variant:
another config, a failure, or a rerun in a copy of the shared run."""

from __future__ import annotations

import json
import re
import shutil

import geopandas as gpd
import nbformat
import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pyogrio
import pytest
import rasterio
import yaml
from matplotlib.image import imread

from browser import check_report_in_browser
from helpers import (
    OVERPASS_ROADS,
    OVERPASS_STATUS,
    ROOT,
    check_plan,
    copy_run,
    run_workflow,
    write_tile,
    write_yaml,
)
from validators import check_placements, check_route

pytestmark = pytest.mark.e2e
RULES = [
    "retrieve_elevation",
    "retrieve_roads",
    "retrieve_land",
    "retrieve_contours",
    "build_field",
    "compute_ranges",
    "pack_cargo_bays",
    "cluster_bases",
    "select_fleet",
    "pack_containers",
    "simulate_walks",
    "collect_walks",
    "export_best_routes",
    "combine_routes",
    "fit_sensitivity",
    "export_missions",
    "learn_experience",
    "compare_learning",
    "compute_distances",
    "plan_routes",
    "summarise_plans",
    "export_planned_routes",
    "export_planned_missions",
    "plan_sorties",
    "plan_campaign",
    "summarise_campaigns",
    "write_briefing",
    "render_report",
]
EXPERIMENTS = ["preliminary", "modified", "k4", "k12"]


def test_every_rule_ran_and_logged(shared_run):
    for rule in RULES:
        log = shared_run / "logs" / f"{rule}.log"
        logs = [log] if log.is_file() else list((shared_run / "logs" / rule).rglob("*.log"))
        assert logs and all(p.stat().st_size > 0 for p in logs), f"no log for {rule}"


def test_field_outputs(shared_run):
    with rasterio.open(shared_run / "results/field/field.tif") as src:
        assert src.descriptions == (
            "elevation",
            "importance",
            "land",
            "elevation_source",
            "no_fly",
        )
        assert src.res == (100.0, 100.0)
        land = src.read(3)
        source = src.read(4)
        no_fly = src.read(5)
    summary = json.loads((shared_run / "results/field/summary.json").read_text())
    # field.no_fly is null in the test config: no zone, nothing taken out.
    assert not no_fly.any() and summary["no_fly"]["cells"] == 0
    assert summary["shape"] == {"rows": land.shape[0], "columns": land.shape[1]}
    assert summary["land_cells"] == int(land.sum()) > 10_000
    # The test region straddles 66 W: both SRTM and contour-filled cells.
    assert set(np.unique(source[land == 1])) == {1, 2}
    assert summary["road_cells"] > 500
    assert [d["id"] for d in summary["destinations"]] == ["HPS", "PRCH", "T1"]
    roles = {p["role"]: p for p in summary["provenance"]}
    assert set(roles) == {"elevation_tile", "roads", "land", "contours"}
    assert all(f["sha256"] and f["licence"] for p in roles.values() for f in p["files"])
    picture = imread(shared_run / "results/field/field.png")
    assert picture.shape[0] > 500 and picture.shape[1] > 500
    assert picture[..., :3].std() > 0.05  # not blank


def test_bad_config_value_names_the_key(tmp_path):
    bad = write_yaml(tmp_path / "bad.yaml", {"field": {"cell_size_m": 0}})
    result = run_workflow(tmp_path, bad)
    assert result.returncode != 0
    assert "config key field.cell_size_m: 0 is less than the minimum of 1" in result.stderr


def test_destination_at_sea_fails_and_leaves_no_output(tmp_path, mirror):
    dests = tmp_path / "dest.csv"
    dests.write_text(
        "id,name,lat,lon,MED1,MED2,MED3\nHPS,h,18.44,-66.07,1,1,0\nBOAT,at sea,18.49,-66.10,1,0,0\n"
    )
    result = run_workflow(
        tmp_path,
        write_yaml(tmp_path / "c.yaml", {"destinations": str(dests), "bases": {"k_max": 2}}),
    )
    assert result.returncode != 0
    assert "destination BOAT (18.49, -66.1) lies on a sea cell" in result.stderr
    assert not (tmp_path / "results" / "field").exists() or not any(
        (tmp_path / "results" / "field").iterdir()
    )


def test_corrupt_mirror_fails_before_copying(tmp_path, mirror):
    fake = tmp_path / "mirror"
    for path in mirror.rglob("*"):
        if path.is_file():
            target = fake / path.relative_to(mirror)
            target.parent.mkdir(parents=True, exist_ok=True)
            target.symlink_to(path)
    tile = fake / "elevation/srtm1/N18W066.hgt.zip"
    tile.unlink()
    data = bytearray((mirror / "elevation/srtm1/N18W066.hgt.zip").read_bytes())
    data[1000] ^= 0xFF
    tile.write_bytes(bytes(data))
    work = tmp_path / "work"
    config = write_yaml(tmp_path / "c.yaml", {"data": {"source": "mirror", "mirror": str(fake)}})
    result = run_workflow(work, config)
    assert result.returncode != 0
    assert "N18W066.hgt.zip" in result.stderr and "sha256 mismatch" in result.stderr
    assert not (work / "resources/data/elevation").exists()


@pytest.fixture(scope="module")
def download_run(tmp_path_factory, make_httpserver, mirror):
    """The working directory of one run of two variants of the test config merged, up to the
    deliveries:
    data.source = download, with tiles, Overpass and a land file all served on 127.0.0.1; and a
    destination that no drone can serve in one sortie (T1's daily MED3 demand raised to 9) with one
    reweighting of the bases. Each test of it checks what its own change makes: the downloads
    the field's data and provenance, the raised demand the drones' plans and the assignment."""
    tmp_path = tmp_path_factory.mktemp("download")
    httpserver = make_httpserver
    httpserver.clear()
    default_status = httpserver.no_handler_status_code
    httpserver.no_handler_status_code = 404
    for name, west in (("n19w067", -67.0), ("n19w066", -66.0)):
        tile = write_tile(tmp_path / f"{name}.tif", west=west, north=19.0, size=120, res=1 / 120)
        httpserver.expect_request(f"/tiles/{name}/USGS_1_{name}.tif").respond_with_data(
            tile.read_bytes()
        )
    httpserver.expect_request("/api/status").respond_with_data(OVERPASS_STATUS)
    httpserver.expect_request("/api/interpreter", method="POST").respond_with_json(
        json.loads(OVERPASS_ROADS.read_text())
    )
    httpserver.expect_request("/land/island.gpkg").respond_with_data(
        (mirror / "land/pr_osm_island.gpkg").read_bytes()
    )
    dests = tmp_path / "dest.csv"
    dests.write_text(
        (ROOT / "config/test/destinations.csv")
        .read_text()
        .replace(
            'T1,"Test point (Guaynabo), not a real destination",18.36,-66.11,1,0,1',
            'T1,"Test point (Guaynabo), not a real destination",18.36,-66.11,1,0,9',
        )
    )
    config = write_yaml(
        tmp_path / "download.yaml",
        {
            "data": {
                "source": "download",
                "http": {"timeout_s": 10, "retries": 1, "backoff_s": 0},
                "download": {
                    "elevation_url": httpserver.url_for("/tiles") + "/{tile}/USGS_1_{tile}.tif",
                    "land": httpserver.url_for("/land/island.gpkg"),
                    "contours": None,
                    "overpass_url": httpserver.url_for("/api"),
                    "use_cache": False,
                },
            },
            "destinations": str(dests),
            "bases": {"max_reweights": 1},
        },
    )
    work = tmp_path / "work"
    # Only what its tests read (the field, the fleet and bases, the containers and the
    # deliveries): the walks, planner, campaign and report are the shared run's to test.
    targets = ("results/field/summary.json", "results/containers/containers.csv")
    targets += ("results/delivery/schedule.csv",)
    try:
        result = run_workflow(work, config, extra=("--cores", "2", *targets))
    finally:
        httpserver.clear()
        httpserver.no_handler_status_code = default_status
    assert result.returncode == 0, result.stderr[-4000:]
    return work


def test_download_mode_against_local_servers(download_run):
    """data.source = download: tiles, Overpass and a land file, all served on 127.0.0.1."""
    work = download_run
    summary = json.loads((work / "results/field/summary.json").read_text())
    assert summary["elevation_source_share"]["dem_tile"] == 1.0
    assert {c for r in summary["road_cells_per_weight"] for c in r["classes"]} == {
        "motorway",
        "secondary",
    }
    modes = {p["role"]: p["mode"] for p in summary["provenance"]}
    assert modes == {"elevation_tile": "download", "roads": "download", "land": "download"}
    elevation = next(p for p in summary["provenance"] if p["role"] == "elevation_tile")
    assert len(elevation["files"]) == 2
    assert not (work / "resources/data/contours").exists()


def test_fleet_outputs(shared_run):
    plans = pd.read_csv(shared_run / "results/fleet/drone_plans.csv")
    assert set(plans["destination"]) == {"HPS", "PRCH", "T1"}
    assert {
        "destination",
        "drone",
        "bay",
        "MED1",
        "MED2",
        "MED3",
        "weight_lb",
        "D_km",
        "feasible",
        "reason",
    } <= set(plans.columns)
    placements = json.loads((shared_run / "results/fleet/bay_placements.json").read_text())
    for by_drone in placements.values():
        for placement in by_drone.values():
            check_placements(
                placement["bay_in"],
                [
                    (b["name"], b["x"], b["y"], b["z"], b["dx"], b["dy"], b["dz"])
                    for b in placement["boxes"]
                ],
            )
    fleet = pd.read_csv(shared_run / "results/fleet/fleet.csv")
    assert "reconnaissance" in " ".join(fleet["role"]) and "delivery" in " ".join(fleet["role"])
    assert (fleet.loc[fleet["role"] == "tethered", "count"] == 2).all()
    for name in ("bay_packings.png", "delivery_packings.png"):
        assert imread(shared_run / "results/fleet" / name)[..., :3].std() > 0.02


def test_bases_outputs(shared_run):
    layers = dict(pyogrio.list_layers(shared_run / "results/bases/bases.gpkg"))
    assert layers == {"bases": "Point", "destinations": "Point"}
    bases = gpd.read_file(shared_run / "results/bases/bases.gpkg", layer="bases")
    assert bases.crs.to_epsg() == 4326 and len(bases) == bases["k"].iloc[0]
    table = pd.read_csv(shared_run / "results/bases/bases.csv")
    assert {
        "base",
        "lat",
        "lon",
        "x",
        "y",
        "k",
        "destinations",
        "margins_round_trip_km",
        "margins_paper_km",
    } <= set(table.columns)
    assignment = pd.read_csv(shared_run / "results/bases/base_destinations.csv")
    assert assignment["status"].str.startswith("reachable").all()
    by_k = pd.read_csv(shared_run / "results/bases/bases_by_k.csv")
    assert by_k["chosen"].sum() == 1
    # Every margin is the one of the drone that delivers there (docs/model.md sections 5 and
    # 13): the fewest sorties of its load splits whose heaviest load reaches the path as flown,
    # D(l) at the flown speed (72 km/h at most), 10 % of the battery kept; round trip 2 r <= D,
    # paper r <= D. The fleet flies that same drone.
    splits = pd.read_csv(shared_run / "results/fleet/load_splits.csv")
    drones = pd.read_csv(ROOT / "config/fleet/drones.csv").set_index("drone")
    fleet = pd.read_csv(shared_run / "results/fleet/fleet.csv")
    delivery = fleet[fleet["role"].str.contains("delivery")].set_index("base")["drone"]
    for row in assignment.itertuples():
        assert row.delivery_drone == delivery.loc[row.base]
        assert row.distance_km >= row.straight_km - 0.15  # cell centre to cell centre
        d = drones.loc[row.delivery_drone]
        mdc = 1.3 * d["payload_lb"]
        speed = min(d["speed_kmh"], 20 * 3.6)
        mine = splits[
            (splits["destination"] == row.destination)
            & (splits["drone"] == row.delivery_drone)
            & splits["feasible"]
        ].sort_values("sorties")
        loads = mine["max_load_lb"].to_numpy()
        reach = (loads - mdc) / (loads - 2 * mdc) * speed * d["flight_time_min"] / 30 * 0.9
        for model, radius in (("round_trip", reach / 2), ("paper", reach)):
            first = np.flatnonzero(radius >= row.distance_km)[0]
            margin = getattr(row, f"margin_{model}_km")
            assert margin == pytest.approx(radius[first] - row.distance_km, abs=2e-4)
            if model == "round_trip":
                assert row.sorties == mine["sorties"].iloc[first]
        assert bool(row.tight) == (row.margin_round_trip_km < 1.0)  # fleet.tight_margin_km


def test_container_outputs(shared_run):
    summary = pd.read_csv(shared_run / "results/containers/containers.csv")
    items = pd.read_csv(shared_run / "results/containers/items.csv")
    assert (summary["fill_ratio"] >= 0.85).all()
    assert (summary["supporting_days"] <= summary["supporting_days_volume_bound"]).all()
    for base, group in items.groupby("base"):
        check_placements(
            (231, 92, 94), group[["name", "x", "y", "z", "dx", "dy", "dz"]].itertuples(index=False)
        )
        row = summary.set_index("base").loc[base]
        for name in ("MED1", "MED2", "MED3"):
            assert (group["name"] == name).sum() == row[name]
    assert set(items["rotation"]) <= {"LWH", "LHW", "WLH", "WHL", "HLW", "HWL"}


def test_k_max_above_destinations_stops_the_run(tmp_path):
    config = write_yaml(tmp_path / "c.yaml", {"bases": {"k_max": 4}})
    result = run_workflow(tmp_path, config)
    assert result.returncode != 0
    assert "config key bases.k_max: 4 bases for 3 destination(s)" in result.stderr
    assert not (tmp_path / "results").exists()


def test_a_day_no_drone_carries_in_one_sortie_is_split_and_delivered(download_run):
    """T1's daily demand (MED3 = 9, 27 lb) fits no drone in one sortie: its one-sortie plans
    are infeasible, but split into sorties it is reached (docs/model.md section 13), and the run
    finishes (download_run) with the containers packed and T1's 9 MED3 delivered every day."""
    plans = pd.read_csv(download_run / "results/fleet/drone_plans.csv")
    assert not plans.loc[plans["destination"] == "T1", "feasible"].any()
    assignment = pd.read_csv(download_run / "results/bases/base_destinations.csv").set_index(
        "destination"
    )
    assert assignment.loc["T1", "status"].startswith("reachable")
    assert assignment.loc["T1", "sorties"] >= 2
    schedule = pd.read_csv(download_run / "results/delivery/schedule.csv")
    to_t1 = schedule[schedule["destination"] == "T1"]
    counts = to_t1["packages"].str.extract(r"MED3:(\d+)")[0].astype(int)
    assert counts.groupby(to_t1["day"]).sum().eq(9).all()
    assert (download_run / "results/containers/containers.csv").is_file()


def test_walk_outputs(shared_run):
    bases = pd.read_csv(shared_run / "results/bases/bases.csv")
    for experiment in EXPERIMENTS:
        for base in bases["base"]:
            shards = sorted((shared_run / f"results/walks/{experiment}/{base}").glob("*.parquet"))
            assert [p.name for p in shards] == [f"shard_{i}.parquet" for i in range(3)]
            walkers = [pq.read_table(p, columns=["walker"]).column(0).to_pylist() for p in shards]
            assert walkers == [list(range(0, 250)), list(range(250, 500)), list(range(500, 600))]
            assert (
                shared_run / f"benchmarks/simulate_walks/{experiment}/{base}/shard_0.tsv"
            ).is_file()
        walks = pd.read_parquet(shared_run / f"results/walks/{experiment}/walks.parquet")
        assert len(walks) == 600 * len(bases)
        assert set(walks["outcome"].astype(str)) <= {"home", "exhausted", "trapped", "stalled"}
        summary = pd.read_csv(shared_run / f"results/walks/{experiment}/summary.csv")
        assert len(summary) == len(bases) and summary["feasible_share"].between(0, 1).all()
        for row in summary.itertuples():
            home = walks[(walks["base"] == row.base) & (walks["outcome"] == "home")]
            assert row.feasible_routes == len(home)
            assert row.trivial_share_feasible == pytest.approx(
                (home["moves"] <= 2).mean(), abs=1e-6
            )
            assert row.median_distance_feasible_m == pytest.approx(
                home["distance_m"].median(), rel=1e-6
            )
        routes = gpd.read_file(shared_run / f"results/routes/{experiment}/best_routes.geojson")
        assert routes.crs.to_epsg() == 4326 and len(routes) > 0
        assert set(routes.geometry.geom_type) == {"LineString"}
        assert {"base", "rank", "walker", "alpha", "beta", "coverage", "distance_m"} <= set(
            routes.columns
        )
        base = bases.set_index("base").loc[routes["base"].iloc[0]]
        start = routes.geometry.iloc[0].coords[0]
        assert abs(start[0] - base["lon"]) < 1e-3 and abs(start[1] - base["lat"]) < 1e-3
        assert routes.geometry.iloc[0].coords[-1] == start  # feasible routes end at home
        best = walks[walks["outcome"] == "home"]["coverage"].max()
        assert routes["coverage"].max() == pytest.approx(best)
        picture = imread(shared_run / f"results/routes/{experiment}/best_routes.png")
        assert picture[..., :3].std() > 0.02


def test_every_feasible_route_is_a_valid_route_within_mfd(shared_run):
    """Every feasible route the run wrote (every experiment's shards and the learning second
    batches) goes base to base by K moves over land, with its recorded distance equal to an
    independent 3-D length and at most MFD (docs/model.md section 6 step 7)."""
    from dronego.data.field import read_field

    field = read_field(shared_run / "results/field/field.tif")
    drones = pd.read_csv(ROOT / "config/fleet/drones.csv").set_index("drone")
    mfd_m = drones.loc["B", "speed_kmh"] * drones.loc["B", "flight_time_min"] / 60 * 1000
    bases = pd.read_csv(shared_run / "results/bases/bases.csv").set_index("base")
    # the configuration the run used, experiments resolved (walks.defaults + overrides)
    config = yaml.safe_load((shared_run / "results/report/config.yaml").read_text())
    settings = config["walks"]["experiments"]
    learned_k = settings[config["learning"]["experiment"]]["K"]
    tables = [
        (settings[e]["K"], path)
        for e in EXPERIMENTS
        for path in (shared_run / f"results/walks/{e}").glob("*/shard_*.parquet")
    ]
    tables += [
        (learned_k, p) for p in (shared_run / "results/learning").glob("*/second_batch.parquet")
    ]
    checked = 0
    for K, path in tables:
        walks = pd.read_parquet(path)
        for walk in walks[walks["outcome"] == "home"].itertuples():
            base = bases.loc[walk.base]
            origin = int(base["row"]) * field.grid.width + int(base["col"])
            check_route(
                walk.route,
                origin,
                field.land,
                field.elevation,
                field.grid.cell_size,
                mfd_m,
                K,
                walk.distance_m,
            )
            checked += 1
        assert (walks.loc[walks["outcome"] == "home", "distance_m"] <= mfd_m).all(), path
    assert checked > 1000


def test_same_walks_with_other_shards_and_cores(shared_run, tmp_path):
    """Re-running modified with one shard of 600 on one core gives the same walks (in a copy
    of the shared run, the walks of modified deleted: one shard per base walks again)."""
    config = write_yaml(
        tmp_path / "c.yaml",
        {
            "walks": {
                "experiments": {"modified": {"walkers_per_base": 600, "walkers_per_shard": 600}}
            }
        },
    )
    # In a copy of the shared run without modified's walks: the field and the bases are the
    # shared run's, the walks are walked again.
    work = copy_run(shared_run, tmp_path / "work")
    shutil.rmtree(work / "results/walks/modified")
    result = run_workflow(
        work, config, extra=("--cores", "1", "results/walks/modified/walks.parquet")
    )
    assert result.returncode == 0, result.stderr[-3000:]
    output = result.stdout + result.stderr
    walked = re.findall(r"Walking shard (\d+) of experiment (\S+) from base", output)
    bases = pd.read_csv(shared_run / "results/bases/bases.csv")
    assert sorted(walked) == [("0", "modified")] * len(bases)
    again = pd.read_parquet(work / "results/walks/modified/walks.parquet")
    first = pd.read_parquet(shared_run / "results/walks/modified/walks.parquet")
    pd.testing.assert_frame_equal(again, first)


def test_combine_outputs(shared_run):
    bases = pd.read_csv(shared_run / "results/bases/bases.csv")
    for experiment in EXPERIMENTS:
        folder = shared_run / f"results/combine/{experiment}"
        pairs = pd.read_csv(folder / "pairs.csv")
        assert set(pairs["kind"]) == {"max_ccr", "max_nc"}
        assert (pairs["CCR"] <= 1 + 1e-9).all() and (pairs["NC"] > 0).all()
        best = pairs.set_index(["base", "kind"])
        for base in bases["base"]:
            assert best.loc[(base, "max_nc"), "NC"] >= best.loc[(base, "max_ccr"), "NC"] - 1e-9
            assert best.loc[(base, "max_ccr"), "CCR"] >= best.loc[(base, "max_nc"), "CCR"] - 1e-9
        fleet_routes = pd.read_csv(folder / "fleet_routes.csv")
        assert (
            fleet_routes.groupby("base")["union_NC"]
            .apply(lambda v: v.is_monotonic_increasing)
            .all()
        )
        island = pd.read_csv(folder / "island.csv")
        assert 0 < island["share"].iloc[0] < 1
        routes = gpd.read_file(folder / "chosen_routes.geojson")
        assert routes.crs.to_epsg() == 4326
        assert set(routes["role"]) == {"max_ccr_pair", "max_nc_pair", "fleet"}


def test_sensitivity_outputs(shared_run):
    folder = shared_run / "results/sensitivity"
    regression = pd.read_csv(folder / "regression.csv")
    assert set(regression["experiment"]) == {"modified", "k4", "k12"}  # alpha, beta vary
    assert set(regression["parameter"]) == {"alpha", "beta"}
    assert set(regression["population"]) == {"feasible routes", "all walkers"}
    fits = pd.read_csv(folder / "lognormal_fits.csv")
    assert (fits["fitted_mean"] > 0).all() and fits["lilliefors_p"].between(0, 1).all()
    assert set(fits["population"]) == {"feasible routes"}
    rules = pd.read_csv(folder / "neighbour_rules.csv").set_index("experiment")
    assert sorted(rules["K"]) == [4, 8, 8, 12]
    assert (rules["feasible_share_lo"] <= rules["feasible_share"]).all()
    # recomputed from the walk tables, feasible routes only
    for experiment in EXPERIMENTS:
        walks = pd.read_parquet(shared_run / f"results/walks/{experiment}/walks.parquet")
        home = walks[walks["outcome"] == "home"]
        row = rules.loc[experiment]
        assert row["feasible_routes"] == len(home)
        assert row["mean_coverage_feasible"] == pytest.approx(home["coverage"].mean(), rel=1e-5)
        assert row["trivial_share_feasible"] == pytest.approx((home["moves"] <= 2).mean(), rel=1e-5)
        kept = fits[(fits["experiment"] == experiment) & (fits["parameter"] == "beta")]
        if len(kept):
            threshold = kept["coverage_threshold"].iloc[0]
            assert kept["n"].iloc[0] == ((home["coverage"] >= threshold) & (home["beta"] > 0)).sum()
    assert imread(folder / "sensitivity.png")[..., :3].std() > 0.02


def test_geojson_layers_are_named_after_their_files(shared_run):
    """GIS tools show the GeoJSON ``name`` as the layer name: not the temporary file's."""
    paths = sorted((shared_run / "results").rglob("*.geojson"))
    assert len(paths) >= 3 * len(EXPERIMENTS)
    for path in paths:
        assert json.loads(path.read_text())["name"] == path.stem, path


def test_learning_outputs(shared_run):
    """Per base a network, a training history and a second batch walked by new walkers
    (after the first batch's 600) three times; the comparison pairs them."""
    from dronego.analysis.learning import Elman

    bases = pd.read_csv(shared_run / "results/bases/bases.csv")
    comparison = pd.read_csv(shared_run / "results/learning/comparison.csv")
    assert len(comparison) == 3 * len(bases)
    for base in bases["base"]:
        folder = shared_run / f"results/learning/{base}"
        for name in ("network.npz", "control_network.npz"):
            network = Elman.load(folder / name)
            assert network.shape == (20, 16, 8)  # K = 8 of experiment modified
        history = pd.read_csv(folder / "training.csv")
        assert set(history["network"]) == {"learned", "control"}
        assert history["epoch"].max() == 4  # config/test.yaml
        batch = pd.read_parquet(folder / "second_batch.parquet")
        assert batch.groupby("learning").size().to_dict() == {
            "without": 600,
            "with": 600,
            "control": 600,
        }
        assert set(batch["walker"]) == set(range(600, 1200))
        mine = comparison[comparison["base"] == base].set_index("learning")
        without = batch[batch["learning"] == "without"]
        assert mine.loc["without", "mean_coverage_all"] == pytest.approx(without["coverage"].mean())
        feasible = without[without["outcome"] == "home"]
        assert mine.loc["without", "mean_coverage_feasible"] == pytest.approx(
            feasible["coverage"].mean()
        )
        assert mine.loc["without", "best_coverage_feasible_hi"] <= feasible["coverage"].max()
    assert imread(shared_run / "results/learning/learning.png")[..., :3].std() > 0.02


def test_every_planned_route_is_valid_and_measured_on_the_field(shared_run):
    """Every planned route (docs/model.md section 9) passes the walk's route validator with
    K = 8 and the MFD, its coverage is the importance of its distinct cells and each
    problem's set coverage that of the union, recomputed here from the field."""
    from dronego.data.field import read_field

    field = read_field(shared_run / "results/field/field.tif")
    importance = field.importance.ravel().astype(float)
    drones = pd.read_csv(ROOT / "config/fleet/drones.csv").set_index("drone")
    mfd_m = drones.loc["B", "speed_kmh"] * drones.loc["B", "flight_time_min"] / 60 * 1000
    bases = pd.read_csv(shared_run / "results/bases/bases.csv").set_index("base")
    fleet = pd.read_csv(shared_run / "results/fleet/fleet.csv")
    plans = pd.concat(
        [pd.read_parquet(p) for p in sorted((shared_run / "results/plans").glob("*.parquet"))]
    )
    assert set(plans["base"]) == set(bases.index)
    assert (plans["outcome"] == "planned").all() and (plans["experiment"] == "planner").all()
    for plan in plans.itertuples():
        base = bases.loc[plan.base]
        origin = int(base["row"]) * field.grid.width + int(base["col"])
        check_route(
            plan.route, origin, field.land, field.elevation, 100.0, mfd_m, 8, plan.distance_m
        )
        assert plan.coverage == pytest.approx(importance[np.unique(plan.route)].sum())
        assert plan.moves == len(plan.route) - 1
    for (base, problem), group in plans.groupby(["base", "problem"]):
        union = np.unique(np.concatenate(group["route"].to_list()))
        assert group["set_coverage"].iloc[0] == pytest.approx(importance[union].sum())
        assert group["set_coverage"].iloc[0] <= group["bound"].iloc[0] + 1e-6
        assert group["bound"].iloc[0] <= group["bound_model"].iloc[0] + 1e-6
        # the solver's claim counts visited cells only: the flown route films at least that
        assert group["set_coverage"].iloc[0] >= group["claimed"].iloc[0] - 1e-6
        recon = fleet[(fleet["base"] == base) & fleet["role"].str.contains("reconnaissance")]
        shares = recon["count"] / (recon["role"].str.count(r"\+") + 1)
        expected = 1 if problem == "single" else max(1, round(float(shares.sum())))
        assert len(group) == expected, (base, problem)


def test_the_planner_beats_the_walk_on_the_test_region(shared_run):
    """With an iteration limit (config/test.yaml) the plans are deterministic: at every base
    the single route covers more than the walk's best feasible route and the fleet set more
    than the walk's greedy set; the summary's figures are those of the plans and the walk's
    own tables."""
    summary = pd.read_csv(shared_run / "results/plans/summary.csv")
    plans = pd.concat(
        [pd.read_parquet(p) for p in sorted((shared_run / "results/plans").glob("*.parquet"))]
    )
    walk = pd.read_csv(shared_run / "results/walks/modified/summary.csv").set_index("base")
    walk_sets = pd.read_csv(shared_run / "results/combine/modified/fleet_routes.csv")
    assert set(summary["problem"]) == {"single", "fleet"}
    for row in summary.itertuples():
        mine = plans[(plans["base"] == row.base) & (plans["problem"] == row.problem)]
        assert row.coverage == pytest.approx(mine["set_coverage"].iloc[0])
        if row.problem == "single":
            assert row.walk_coverage == pytest.approx(walk.loc[row.base, "best_coverage_feasible"])
        else:
            last = walk_sets[walk_sets["base"] == row.base].sort_values("order").iloc[-1]
            assert row.walk_coverage == pytest.approx(last["union_NC"])
        assert row.coverage > row.walk_coverage, (row.base, row.problem)
        assert row.ratio == pytest.approx(row.coverage / row.walk_coverage)
        assert row.iteration_limit == 1000
    progress = pd.concat(
        [pd.read_csv(p) for p in (shared_run / "results/plans").glob("*_progress.csv")]
    )
    for _, curve in progress.groupby(["base", "problem"]):
        assert curve["set_coverage"].is_monotonic_increasing


def test_mission_plans_match_their_routes(shared_run):
    from dronego.data.field import read_field

    field = read_field(shared_run / "results/field/field.tif")
    for experiment in [*EXPERIMENTS, "planner"]:
        folder = shared_run / f"results/missions/{experiment}"
        routes = gpd.read_file(folder / "routes.geojson")
        assert routes.crs.to_epsg() == 4326 and len(routes) > 0
        assert (folder / "routes.kml").read_text().count("<Placemark>") == len(routes)
        pattern = "*.parquet" if experiment == "planner" else "*/shard_*.parquet"
        source = "plans" if experiment == "planner" else f"walks/{experiment}"
        walks = pd.concat(
            [
                pq.read_table(p).to_pandas()
                for p in sorted((shared_run / f"results/{source}").glob(pattern))
            ]
        ).set_index(["base", "walker"])
        for row in routes.itertuples():
            plan = json.loads((folder / row.plan).read_text())
            cells = np.asarray(walks.loc[(row.base, row.walker), "route"])
            check_plan(plan, field, cells, row.height_m)


def test_every_campaign_sortie_is_valid_and_the_schedule_consistent(shared_run):
    """Both campaigns (docs/model.md section 10): every sortie passes the route validator
    (base to base, K8 moves over land, 3-D length within the MFD and equal to the table's);
    no drone flies two sorties at once and each take-off is the turnaround after the drone's
    landing before; every sortie lands within 24 h, inside a daylight window, its local times
    the start plus its hours; the new coverage and the island share are
    recomputed here from the field in take-off and landing order; the planner flies its pools'
    candidates and films at least the walk's share."""
    from dronego.data.field import read_field

    field = read_field(shared_run / "results/field/field.tif")
    importance = field.importance.ravel().astype(float)
    island = float(importance[field.land.ravel() == 1].sum())
    width = field.grid.width
    drones = pd.read_csv(ROOT / "config/fleet/drones.csv").set_index("drone")
    speed = drones.loc["B", "speed_kmh"]
    plan_kmh = min(speed / 3.6, 20.0) * 3.6
    mfd_m = speed * drones.loc["B", "flight_time_min"] / 60 * 1000
    bases = pd.read_csv(shared_run / "results/bases/bases.csv").set_index("base")
    pool = shared_run / "results/campaign/planner/pool"
    pools = pd.concat([pd.read_parquet(p) for p in pool.glob("*.parquet")]).set_index(
        ["base", "walker"]
    )
    shares = {}
    for source in ("planner", "walk"):
        folder = shared_run / "results/campaign" / source
        sorties = pd.read_parquet(folder / "sorties.parquet")
        schedule = pd.read_csv(folder / "schedule.csv")
        assert len(sorties) == len(schedule) > 0
        assert sorties["takeoff_h"].is_monotonic_increasing
        assert (sorties["landing_h"] <= 24.0 + 1e-9).all()
        # daylight (the default): every sortie takes off and lands inside one flying window,
        # and its local times are the start (2017-09-21T06:00 AST) plus its hours
        windows = pd.read_csv(folder / "windows.csv")
        assert len(windows) == 2 and windows["start_h"].iloc[0] == 0.0
        assert windows["start_local"].iloc[1].startswith("2017-09-22T05:5")
        for row in sorties.itertuples():
            inside = (windows["start_h"] <= row.takeoff_h + 1e-9) & (
                row.landing_h <= windows["end_h"] + 1e-9
            )
            assert inside.any(), f"sortie {row.plan} outside every flying window"
        start = pd.Timestamp("2017-09-21T06:00-04:00")
        local = pd.to_datetime(schedule["takeoff_local"])
        expected = start + pd.to_timedelta(schedule["takeoff_h"], unit="h")
        assert (abs(local - expected) <= pd.Timedelta(seconds=1)).all()
        filmed: set[int] = set()
        for row in sorties.itertuples():
            base = bases.loc[row.base]
            origin = int(base["row"]) * width + int(base["col"])
            length = check_route(row.route, origin, field.land, field.elevation, 100.0, mfd_m, 8)
            assert length == pytest.approx(row.length_km * 1000, rel=1e-6)
            # in the air for its flight plan's length at drone B's speed capped at 20 m/s
            assert row.landing_h - row.takeoff_h == pytest.approx(row.flight_km / plan_kmh)
            cells = set(np.asarray(row.route).tolist())
            assert row.new_coverage == pytest.approx(
                sum(importance[c] for c in cells - filmed), abs=1e-3
            )
            assert row.new_coverage > 0
            filmed |= cells
            if source == "planner":
                assert np.array_equal(pools.loc[(row.base, row.candidate), "route"], row.route)
        for _, own in sorties.groupby(["base", "drone"]):
            own = own.sort_values("takeoff_h")
            assert own["sortie"].tolist() == list(range(1, len(own) + 1))
            gaps = own["takeoff_h"].to_numpy()[1:] - own["landing_h"].to_numpy()[:-1]
            assert (gaps >= 0.5 - 1e-9).all(), "a take-off within 30 min of the landing before"
        # the island share once each sortie has landed, in landing order
        landed: set[int] = set()
        for row in sorties.sort_values("landing_h", kind="stable").itertuples():
            landed |= set(np.asarray(row.route).tolist())
            at = sum(importance[c] for c in landed) / island
            assert row.cum_share_island == pytest.approx(at, rel=1e-6)
        assert sorties["cum_share_reach"].max() <= 1.0 + 1e-9
        curve = pd.read_csv(folder / "curve.csv")
        every = curve[curve["scope"] == "all"]
        assert every["share"].is_monotonic_increasing and every["share"].iloc[0] == 0
        assert sorties["cum_share_reach"].max() == pytest.approx(every["share"].max())
        shares[source] = every["share"].max()
        assert (
            schedule.drop(columns="plan").columns == sorties.drop(columns=["plan", "route"]).columns
        ).all()
    assert shares["planner"] >= shares["walk"]


def test_campaign_summary_and_flight_plans(shared_run):
    """The summary's hours are the curve's first landings at the targets; one QGroundControl
    plan per sortie matching its route, the GeoJSON and the KML with one feature each."""
    from dronego.data.field import read_field

    field = read_field(shared_run / "results/field/field.tif")
    summary = pd.read_csv(shared_run / "results/campaign/summary.csv")
    assert set(summary["source"]) == {"planner", "walk"}
    for source in ("planner", "walk"):
        folder = shared_run / "results/campaign" / source
        curve = pd.read_csv(folder / "curve.csv")
        for row in summary[summary["source"] == source].itertuples():
            points = curve[curve["scope"] == row.scope]
            for target in (50, 80, 95):
                reached = points.loc[points["share"] >= target / 100 - 1e-12, "hours"]
                expected = reached.min() if len(reached) else np.nan
                assert getattr(row, f"hours_to_{target}") == pytest.approx(expected, nan_ok=True)
                clock = getattr(row, f"clock_to_{target}")
                if expected == expected:
                    at = pd.Timestamp("2017-09-21T06:00-04:00") + pd.Timedelta(hours=expected)
                    assert abs(pd.Timestamp(clock) - at) <= pd.Timedelta(seconds=1)
            assert row.share_filmed_before == 0.0
            assert row.share <= row.pool_share + 1e-9
        sorties = pd.read_parquet(folder / "sorties.parquet")
        features = gpd.read_file(folder / "sorties.geojson")
        assert features.crs.to_epsg() == 4326 and len(features) == len(sorties)
        assert (folder / "sorties.kml").read_text().count("<Placemark>") == len(sorties)
        plans = sorted(p.name for p in (folder / "missions").glob("*.plan"))
        assert plans == sorted(sorties["plan"])
        for row in sorties.itertuples():
            check_plan(
                json.loads((folder / "missions" / row.plan).read_text()),
                field,
                np.asarray(row.route),
                50.0,
            )


def test_briefings_of_every_base(shared_run):
    """Each base's flight briefing (issue 23), read back with pypdf: the base named on page 1,
    its first-day sorties on page 2; its zip holds every plan the schedule names for it, its
    KML with one placemark each and the PDF."""
    import zipfile

    import pypdf

    from dronego.briefing.pdf import ROWS_PER_PAGE
    from dronego.campaign.summary import first_day

    folder = shared_run / "results/campaign/planner"
    schedule = pd.read_csv(folder / "schedule.csv")
    day = first_day(schedule, pd.read_csv(folder / "windows.csv"))
    for base in pd.read_csv(shared_run / "results/bases/bases.csv")["base"]:
        pdf = shared_run / f"results/briefings/base_{base}.pdf"
        reader = pypdf.PdfReader(pdf)
        assert len(reader.pages) >= 2
        assert f"Base {base} —" in reader.pages[0].extract_text()
        on_day = day.loc[day["base"] == base, "plan"].tolist()
        page2 = reader.pages[1].extract_text()
        assert page2.count(".plan") == min(len(on_day), ROWS_PER_PAGE - 3)
        plans = schedule.loc[schedule["base"] == base, "plan"].tolist()
        deliveries = pd.read_csv(shared_run / "results/delivery/schedule.csv")
        own = deliveries[deliveries["base"] == base]
        delivery = set(own["out_plan"]) | set(own["back_plan"])
        assert len(reader.pages) >= 3 if len(own) else 2
        if len(own):  # the delivery timetable page names every sortie's destination
            text = "".join(page.extract_text() for page in reader.pages[2:])
            assert all(d in text for d in own["destination"])
        with zipfile.ZipFile(shared_run / f"results/briefings/base_{base}.zip") as archive:
            names = set(archive.namelist())
            kml = archive.read(f"base_{base}.kml").decode()
        assert names == (
            {f"plans/{p}" for p in plans}
            | {f"delivery/{p}" for p in delivery}
            | {f"base_{base}.kml", pdf.name}
        )
        assert kml.count("<Placemark>") == len(plans)


def test_report_outputs(shared_run):
    """One self-contained HTML report: every section, no code, images and plotly.js inlined,
    the executed notebooks beside it."""
    from bs4 import BeautifulSoup

    from dronego.report.render import SECTIONS

    folder = shared_run / "results/report"
    path = folder / "report.html"
    assert 1e6 < path.stat().st_size < 15e6
    html = path.read_text(encoding="utf-8")
    soup = BeautifulSoup(html, "html.parser")
    headings = [h.get_text().rstrip("¶").strip() for h in soup.find_all("h2")]
    assert [h for h in headings if h in SECTIONS] == list(SECTIONS)
    assert soup.title.get_text() == "DroneGo report: San Juan test region"
    assert not soup.select(".jp-CodeCell .jp-InputArea, .jp-InputPrompt, .jp-OutputPrompt")
    assert "os.chdir(root)" not in html and "report.show_image(" not in html
    assert not soup.find_all("script", src=True)  # nothing from a CDN: plotly.js is inlined
    assert '<script src="https://cdn' not in html
    assert "Plotly.newPlot" in html and "plotly.js v" in html
    images = [img["src"] for img in soup.find_all("img")]
    assert len(images) >= 9 and all(src.startswith("data:image/") for src in images)
    # The interactive map's field background (plotly's JSON writes "/" as \u002f).
    assert re.search(r"data:image(/|\\u002f)jpeg;base64,", html)
    text = soup.get_text()
    assert "© OpenStreetMap contributors, ODbL" in text
    assert "0.82" in text and "8 best, 4 worst" in text
    # The campaign section's sentence and the campaigns' entries of the interactive map.
    assert "The planner's campaign" in text and "The walk's campaign" in text
    assert '"campaign: planner"' in html and '"campaign: walk"' in html
    for name in ("01_field_and_fleet", "02_routes", "03_analyses", "04_planner", "05_campaign"):
        executed = nbformat.read(folder / f"{name}.ipynb", as_version=4)
        assert executed.metadata.papermill.parameters["root"] == str(shared_run)
        assert any(c.get("outputs") for c in executed.cells if c.cell_type == "code")
    config = yaml.safe_load((folder / "config.yaml").read_text())
    assert config["run"]["name"] == "San Juan test region"


def test_report_opens_in_a_browser_offline(shared_run, tmp_path):
    """The report in headless Chromium from file:// with the network off (tests/browser.py):
    nothing requested over the network and no console error, the interactive map drawn (its
    screenshot, map.png in tmp_path, not blank), and a real click on another entry of its
    experiment menu shows that entry's traces; the report opens on its Answer part, whose table
    of hours is results/campaign/summary.csv's."""
    from dronego.report.render import ANSWER_SECTIONS, PARTS

    check_report_in_browser(
        shared_run / "results/report/report.html",
        tmp_path / "map.png",
        shared_run / "results/campaign/summary.csv",
        PARTS,
        ANSWER_SECTIONS,
    )
