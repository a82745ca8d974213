"""Re-planning the next day from what was filmed (campaign.filmed), run as the new-region guide
runs a region: in its own working directory (--directory), with the filmed plans named
relative to the project root like every config path."""

from __future__ import annotations

import os

import pandas as pd
import pytest

from helpers import ROOT, copy_run, run_workflow, write_yaml

pytestmark = pytest.mark.e2e


def test_the_next_day_is_planned_from_the_filmed_plans_through_directory(shared_run, tmp_path):
    day1 = shared_run / "results/campaign/planner/missions"
    plans = sorted(day1.glob("base_1_drone_1_sortie_0[12].plan"))
    assert len(plans) == 2
    # Relative to the project root, not to the working directory: resolved from the working
    # directory, these paths name nothing.
    filmed = [os.path.relpath(p, ROOT) for p in plans]
    day2 = copy_run(shared_run, tmp_path / "day2")
    assert not any((day2 / p).exists() for p in filmed)
    override = write_yaml(tmp_path / "day2.yaml", {"campaign": {"filmed": filmed}})
    result = run_workflow(day2, override, extra=("--cores", "2", "results/campaign/summary.csv"))
    assert result.returncode == 0, (result.stdout + result.stderr)[-4000:]
    before = pd.read_csv(shared_run / "results/campaign/summary.csv").set_index(["source", "scope"])
    after = pd.read_csv(day2 / "results/campaign/summary.csv").set_index(["source", "scope"])
    assert (before["share_filmed_before"] == 0).all()
    # Two sorties of day 1 filmed part of base 1's roads: the next day starts from them.
    filmed_share = after.loc[("planner", "base 1"), "share_filmed_before"]
    assert 0 < filmed_share < 1
    assert (
        after.loc[("planner", "base 1"), "importance"]
        == before.loc[("planner", "base 1"), "importance"]
    )
