"""Shared fixtures: paths of the project and of the real data mirror, small synthetic inputs;
and the markers the test run adds (``mirror``, ``e2e``; registered in pyproject.toml).

Plain helper functions and constants live in helpers.py; test modules import them from there,
never from this file or from one another."""

from __future__ import annotations

import os
from pathlib import Path

import geopandas as gpd
import pytest

from helpers import MIRROR, ROOT, field_settings

# Tests write figures to files: the non-interactive backend, as the workflow's jobs use.
os.environ.setdefault("MPLBACKEND", "Agg")


def pytest_collection_modifyitems(config, items):
    """Mark ``mirror`` every test that uses the real data mirror (the ``mirror`` fixture,
    directly or through another fixture such as ``pr_field``), and ``e2e`` every test of a
    module that runs the workflow (one that holds the name ``run_workflow``), so that
    ``pytest -m "not e2e and not mirror"`` runs the unit tests alone."""
    for item in items:
        if "mirror" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.mirror)
        module = getattr(item, "module", None)
        if module is not None and hasattr(module, "run_workflow"):
            if item.get_closest_marker("e2e") is None:
                item.add_marker(pytest.mark.e2e)


@pytest.fixture(scope="session")
def root() -> Path:
    """The project root."""
    return ROOT


@pytest.fixture(scope="session")
def mirror() -> Path:
    """The shared Puerto Rico mirror (tests that need it are skipped without it)."""
    if not (MIRROR / "MANIFEST.csv").is_file():
        pytest.skip(f"data mirror {MIRROR} not available")
    return MIRROR


@pytest.fixture(scope="session")
def pr_field(mirror):
    """The field of the whole main island from the mirror (100 m cells) and its diagnostics."""
    from dronego.data.field import build_field

    return build_field(
        field_settings((-67.40, 17.85, -65.50, 18.60), margin_m=2000),
        tiles=sorted((mirror / "elevation/srtm1").glob("*.hgt.zip")),
        roads=gpd.read_file(mirror / "roads/osm/pr_osm_highways_2024.gpkg"),
        land=gpd.read_file(mirror / "land/pr_osm_island.gpkg"),
        contours=gpd.read_file(mirror / "elevation/contours/contprl010a_contours.gpkg"),
    )


@pytest.fixture(scope="session")
def fleet(root):
    """The fleet tables of the default config."""
    from dronego.fleet.tables import read_fleet_folder

    return read_fleet_folder(root / "config" / "fleet")


@pytest.fixture(scope="session")
def destinations(root):
    """The five destinations of the default config."""
    from dronego.data.destinations import read_destinations

    return read_destinations(root / "config" / "destinations.csv")
