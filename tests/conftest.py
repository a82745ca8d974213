"""Shared fixtures: paths of the project and of the Puerto Rico data (data/puerto-rico), small
synthetic inputs, the one session-wide run of config/test.yaml (``shared_run``) that the
end-to-end tests read; and the markers the test run adds (``mirror``, ``e2e``; registered in
pyproject.toml).

Plain helper functions and constants live in helpers.py; test modules import them from there,
never from this file or from one another."""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

import geopandas as gpd
import pytest

from helpers import MIRROR, ROOT, FinishedRun, field_settings, file_states, run_workflow

# Tests write figures to files: the non-interactive backend, as the workflow's jobs use.
os.environ.setdefault("MPLBACKEND", "Agg")


def pytest_collection_modifyitems(config, items):
    """Mark ``mirror`` every test that uses the Puerto Rico data (the ``mirror`` fixture,
    directly or through another fixture such as ``pr_field``), and ``e2e`` every test that
    reads the shared run (the ``shared_run`` fixture, directly or through another fixture) and
    every test of a module that runs the workflow itself (one that holds the name
    ``run_workflow``), so that ``pytest -m "not e2e and not mirror"`` runs the unit tests
    alone and no workflow."""
    for item in items:
        fixtures = getattr(item, "fixturenames", ())
        if "mirror" in fixtures:
            item.add_marker(pytest.mark.mirror)
        module = getattr(item, "module", None)
        runs = module is not None and hasattr(module, "run_workflow")
        if (runs or SHARED_FIXTURES & set(fixtures)) and item.get_closest_marker("e2e") is None:
            item.add_marker(pytest.mark.e2e)


#: The fixtures that hold the shared run (a test that uses one is end-to-end).
SHARED_FIXTURES = {"shared_run", "shared_run_record"}
#: The record of a finished shared run, written in its working directory.
RECORD = "shared-run.json"


@pytest.fixture(scope="session")
def shared_run_record(tmp_path_factory, mirror):
    """The one run of config/test.yaml of the session (on 2 cores, every target), shared by
    every end-to-end test that only reads its outputs: a :class:`helpers.FinishedRun` (its
    working directory, its wall seconds and Snakemake's output).

    Tests must not change its files: a test that reruns or edits something works in a copy
    (:func:`helpers.copy_run`). The fixture checks that at the end of the session (size and
    modification time of every file) and otherwise reports an error, naming the files, at the
    teardown of the session's last test.

    With ``DRONEGO_TEST_RUN`` set to a directory (``.ci/run`` sets a fresh one for both
    ``make test`` and ``make test-cluster``), the run is made there and kept, and a later
    session that finds its record (``shared-run.json``) reads it instead of running again. That
    directory must not outlive the code it was run with: Snakemake does not rerun jobs when
    the library under src/ changes."""
    kept = os.environ.get("DRONEGO_TEST_RUN")
    workdir = Path(kept) if kept else tmp_path_factory.mktemp("shared_run")
    record = workdir / RECORD
    if record.is_file():
        saved = json.loads(record.read_text())
        run = FinishedRun(workdir, saved["wall_s"], saved["output"])
    else:
        workdir.mkdir(parents=True, exist_ok=True)
        start = time.monotonic()
        result = run_workflow(workdir)
        wall = time.monotonic() - start
        assert result.returncode == 0, result.stderr[-4000:]
        run = FinishedRun(workdir, wall, result.stdout + result.stderr)
        record.write_text(json.dumps({"wall_s": run.wall_s, "output": run.output}))
    before = file_states(workdir)
    yield run
    changed = sorted(set(before.items()) ^ set(file_states(workdir).items()))
    assert not changed, f"tests changed the shared run's files: {sorted({p for p, _ in changed})}"


@pytest.fixture(scope="session")
def shared_run(shared_run_record) -> Path:
    """The working directory of the session's shared run of config/test.yaml (read only)."""
    return shared_run_record.workdir


@pytest.fixture(scope="session")
def root() -> Path:
    """The project root."""
    return ROOT


@pytest.fixture(scope="session")
def mirror() -> Path:
    """The Puerto Rico data in the repository (data/puerto-rico), which every checkout holds:
    a missing manifest is an error, not a skip."""
    assert (MIRROR / "MANIFEST.csv").is_file(), (
        f"{MIRROR}/MANIFEST.csv is missing from the checkout"
    )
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
