"""The trade-offs on the shared run of config/test.yaml (docs/model.md section 14): every mix's
packing, its supporting days and the paper's fill against the containers; the recommendation
against the table; the k comparison against the bases stage and the campaign; the memo read
back from its PDF; the bench."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
from pypdf import PdfReader

from helpers import ROOT, copy_run, dry_run, run_workflow, write_yaml
from validators import check_placements


def read(run, name: str) -> pd.DataFrame:
    return pd.read_csv(run / "results" / name)


@pytest.mark.e2e
def test_every_mix_is_a_valid_packing_with_its_supporting_days(shared_run):
    mixes = read(shared_run, "tradeoffs/container_mix.csv")
    items = read(shared_run, "tradeoffs/mix_items.csv")
    container = pd.read_csv(ROOT / "config" / "fleet" / "container.csv").iloc[0]
    size = tuple(int(container[c]) for c in ("length_in", "width_in", "height_in"))
    door = sorted((int(container["door_width_in"]), int(container["door_height_in"])))
    demand = pd.read_csv(ROOT / "config" / "test" / "destinations.csv").set_index("id")
    assignment = read(shared_run, "bases/base_destinations.csv")
    assert len(mixes) >= 2 * mixes["base"].nunique()  # the paper's fill and at least one more
    for r in mixes.itertuples():
        mine = items[(items["base"] == r.base) & (items["mix"] == r.mix)]
        check_placements(
            size, mine[["name", "x", "y", "z", "dx", "dy", "dz"]].itertuples(index=False)
        )
        assert all(
            sorted(e)[0] <= door[0] and sorted(e)[1] <= door[1]
            for e in mine[["dx", "dy", "dz"]].itertuples(index=False)
        )
        per_day = demand.loc[assignment.loc[assignment["base"] == r.base, "destination"]]
        per_day = per_day[["MED1", "MED2", "MED3"]].sum()
        counts = mine[mine["kind"] == "package"]["name"].value_counts()
        days = min(counts.get(n, 0) / d for n, d in per_day.items() if d > 0)
        assert r.supporting_days == math.floor(days)
        assert r.drone_B == (mine["name"] == "B").sum()
        assert r.keeps_floor == (r.supporting_days >= 30)


@pytest.mark.e2e
def test_the_papers_fill_is_today_s_containers(shared_run):
    mixes = read(shared_run, "tradeoffs/container_mix.csv")
    containers = read(shared_run, "containers/containers.csv").set_index("base")
    paper = mixes[mixes["paper"]].set_index("base")
    assert (paper["mix"] == 0).all() and sorted(paper.index) == sorted(containers.index)
    for column in ("MED1", "MED2", "MED3", "drone_B", "drone_H", "fill_ratio", "supporting_days"):
        assert paper[column].tolist() == containers.loc[paper.index, column].tolist(), column


@pytest.mark.e2e
def test_the_recommendation_is_the_fastest_mix_that_keeps_the_floor(shared_run):
    mixes = read(shared_run, "tradeoffs/container_mix.csv")
    recommendation = read(shared_run, "tradeoffs/recommendation.csv")
    assert mixes.groupby("base")["recommended"].sum().eq(1).all()
    for r in recommendation.itertuples():
        own = mixes[mixes["base"] == r.base]
        ok = own[own["keeps_floor"] & own["reaches_all"] & own["hours_to_80"].notna()]
        if ok.empty:
            assert r.mix == 0
            continue
        fastest = ok["hours_to_80"].min()
        best = ok[ok["hours_to_80"] == fastest].sort_values("supporting_days").iloc[-1]
        assert r.mix == best["mix"]
        assert r.hours_to_target == pytest.approx(best["hours_to_80"])
        assert own.loc[own["recommended"], "mix"].item() == r.mix
        paper = own[own["paper"]].iloc[0]
        assert r.paper_supporting_days == paper["supporting_days"]


@pytest.mark.e2e
def test_the_k_comparison_places_the_chosen_bases_and_flies_the_campaign(shared_run):
    by_k = read(shared_run, "tradeoffs/bases_k.csv").set_index("k")
    assert list(by_k.index) == [1, 2, 3]
    bases = read(shared_run, "bases/bases.csv")
    chosen = by_k[by_k["chosen"]]
    assert list(chosen.index) == [len(bases)]
    coords = ";".join(f"({b.lat:.4f}, {b.lon:.4f})" for b in bases.itertuples())
    assert chosen["bases"].iloc[0] == coords
    assert chosen["pools"].iloc[0] == "campaign"
    # the chosen k flies the run's own system: the campaign's hours within reach
    summary = read(shared_run, "campaign/summary.csv")
    own = summary[(summary["source"] == "planner") & (summary["scope"] == "all")].iloc[0]
    for t in ("50", "80", "95"):
        a, b = chosen[f"hours_to_{t}"].iloc[0], own[f"hours_to_{t}"]
        assert (np.isnan(a) and np.isnan(b)) or a == pytest.approx(b, abs=1e-3), t
    assert chosen["share"].iloc[0] == pytest.approx(own["share"], abs=1e-4)
    assert (by_k.loc[by_k.index != len(bases), "pools"] == "planned").all()
    assert (by_k["n_unreachable"] == by_k["unreachable"].fillna("").str.count("[A-Z0-9]+")).all()


@pytest.mark.e2e
def test_the_figures_are_drawn(shared_run):
    mixes = read(shared_run, "tradeoffs/container_mix.csv")
    folder = shared_run / "results" / "tradeoffs"
    for base in mixes["base"].unique():
        assert (folder / "container_mix" / f"base_{base}.png").stat().st_size > 10_000
    assert (folder / "bases_k.png").stat().st_size > 10_000


@pytest.mark.e2e
def test_the_memo_carries_the_runs_numbers(shared_run):
    pdf = PdfReader(shared_run / "results" / "memo" / "memo.pdf")
    assert len(pdf.pages) <= 2
    text = " ".join(page.extract_text() for page in pdf.pages)
    flat = " ".join(text.split())
    assert "CEO" in flat and "HELP, Inc." in flat
    recommendation = read(shared_run, "tradeoffs/recommendation.csv")
    summary = read(shared_run, "delivery/summary.csv")
    for r in recommendation.itertuples():
        assert f"base {r.base}" in flat.lower()
        assert f"{r.supporting_days:.0f}" in flat
        if not np.isnan(r.hours_to_target):
            assert f"{r.hours_to_target:.2f}" in flat
    for date in summary["stock_out_date"].dropna().unique():
        assert str(date) in flat
    assert (shared_run / "results" / "memo" / "memo.md").read_text().startswith("# Memo")


@pytest.mark.e2e
def test_the_tradeoffs_bench_prints_one_mix_and_the_sweep(shared_run, tmp_path):
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "dronego.bench",
            "tradeoffs",
            "--results",
            str(shared_run / "results"),
            "--out",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        check=True,
        timeout=600,
    ).stdout
    assert "one mix (base 1" in out
    assert "whole sweep:" in out and "core-hours" in out


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ({"tradeoff": {"min_supporting_days": -1}}, "config key tradeoff.min_supporting_days"),
        ({"tradeoff": {"step_drones": 0}}, "config key tradeoff.step_drones"),
        ({"tradeoff": {"k": [1, 4]}}, "config key tradeoff.k: [4] bases for 3 destination(s)"),
        (
            {"tradeoff": {"step_drones": 60}},
            "config key tradeoff.step_drones: 120 boxes of drone B",
        ),
        ({"tradeoff": {"target": 0.9}}, "config key tradeoff.target: 0.9 is not one of"),
    ],
    ids=["floor", "step", "k", "nothing_fits", "target"],
)
def test_bad_tradeoff_keys_stop_the_run_before_anything_runs(tmp_path, override, message):
    result = dry_run(tmp_path, write_yaml(tmp_path / "bad.yaml", override))
    assert result.returncode != 0
    assert message in result.stdout + result.stderr
    assert not (tmp_path / "results").exists()


@pytest.mark.e2e
def test_the_recommended_fill_is_shipped_and_followed(shared_run, tmp_path):
    """fleet.fill: recommended: the fleet gains each base's recommended reconnaissance drones,
    the container packs them, the campaign flies them and the memo says which fill is in
    force."""
    run = copy_run(shared_run, tmp_path / "run")
    override = write_yaml(tmp_path / "fill.yaml", {"fleet": {"fill": "recommended"}})
    targets = (
        "results/containers/containers.csv",
        "results/delivery/summary.csv",
        "results/campaign/planner/schedule.csv",
        "results/memo/memo.md",
    )
    # an option after the config files, so that the targets are not read as config files
    result = run_workflow(run, override, extra=("--cores", "2", *targets))
    assert result.returncode == 0, result.stderr[-3000:]
    recommendation = read(run, "tradeoffs/recommendation.csv")
    fleet = read(run, "fleet/fleet.csv")
    containers = read(run, "containers/containers.csv").set_index("base")
    schedule = read(run, "campaign/planner/schedule.csv")
    mixes = read(run, "tradeoffs/container_mix.csv")
    for r in recommendation.itertuples():
        extra = fleet[(fleet["base"] == r.base) & (fleet["role"] == "reconnaissance")]
        assert extra["flying"].sum() == r.extra_drones
        shipped = dict(item.split(":") for item in r.shipped_drones.split(";"))
        assert containers.loc[r.base, "drone_B"] == int(shipped["B"])
        assert containers.loc[r.base, "supporting_days"] == r.supporting_days
        mix = mixes[(mixes["base"] == r.base) & (mixes["mix"] == r.mix)].iloc[0]
        flown = schedule.loc[schedule["base"] == r.base, "drone"].max()
        assert flown <= mix["flying_reconnaissance"]
        if r.extra_drones:
            assert flown > r.paper_flying_reconnaissance  # the extra drones fly
    assert (recommendation["extra_drones"] > 0).any(), "the test wants a mix beyond the paper's"
    assert "fleet.fill: recommended" in (run / "results" / "memo" / "memo.md").read_text()
