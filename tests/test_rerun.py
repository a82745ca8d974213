"""Rerun hygiene: after a run of config/test.yaml, editing one config key reruns only the jobs
that read it (and those downstream of them), under Snakemake's default rerun triggers (params
included). Every case reads one copy of the session's shared run (tests/conftest.py); each case
is a dry run with one override file."""

from __future__ import annotations

import re

import pandas as pd
import pytest

from helpers import copy_run, job_counts, run_workflow, write_yaml

pytestmark = pytest.mark.e2e


@pytest.fixture(scope="module")
def finished_run(tmp_path_factory, shared_run):
    """The working directory of a finished run of the test config: a copy of the session's
    shared run (the dry runs leave it as it was, but a copy keeps it safe from them)."""
    return copy_run(shared_run, tmp_path_factory.mktemp("rerun") / "run")


def planned(workdir, tmp_path, override: dict | None = None) -> tuple[dict[str, int], str]:
    """The jobs a dry run in ``workdir`` would run with ``override`` as an extra config file:
    ({rule: count}, the dry run's output)."""
    configs = [write_yaml(tmp_path / "override.yaml", override)] if override else []
    result = run_workflow(workdir, *configs, extra=("--dry-run",))
    assert result.returncode == 0, result.stderr[-4000:]
    output = result.stdout + result.stderr
    return job_counts(output), output


def test_nothing_reruns_without_a_change(finished_run, tmp_path):
    assert planned(finished_run, tmp_path)[0] == {}


@pytest.mark.parametrize(
    ("override", "expected"),
    [
        # The number of best routes exported: their export, the planner's maps that draw the
        # walk's best route beside its own, and the report; no walk, combination, learning or
        # planning job.
        (
            {"walks": {"best_routes": 3}},
            {
                "export_best_routes": 4,
                "export_planned_routes": 1,
                "render_report": 1,
                "all": 1,
            },
        ),
        # The flight height: the paths as flown to the destinations are flown at it (their 3-D
        # length decides the bases: docs/model.md section 13), so the bases are placed again
        # and everything after them is planned again (the checkpoint's jobs after it, the walk
        # shards and the briefings, are known once it has run); nothing before the bases.
        (
            {"missions": {"height_m": 80}},
            {
                "cluster_bases": 1,
                "select_fleet": 1,
                "pack_containers": 1,
                "plan_deliveries": 1,
                "collect_walks": 4,
                "export_best_routes": 4,
                "combine_routes": 4,
                "export_missions": 4,
                "fit_sensitivity": 1,
                "compare_learning": 1,
                "summarise_plans": 1,
                "export_planned_routes": 1,
                "export_planned_missions": 1,
                "plan_campaign": 2,
                "plot_timelines": 1,
                "summarise_campaigns": 1,
                "list_container_mixes": 1,
                "evaluate_bases": 3,
                "summarise_tradeoffs": 1,
                "plot_tradeoffs": 1,
                "write_memo": 1,
                "render_report": 1,
                "all": 1,
            },
        ),
        # The campaign planner's solver time: the planner's candidate sorties, the planner's
        # campaign, its briefings and the drones' timelines, the trade-offs that fly those
        # pools (the chosen k's row; the sweep's pools start from them), not the walk's
        # campaign, the deliveries nor the planner's own plans.
        (
            {"campaign": {"time_limit_s": 20}},
            {
                "plan_sorties": "bases",
                "plan_campaign": 1,
                "plot_timelines": 1,
                "summarise_campaigns": 1,
                "write_briefing": "bases",
                "plan_sweep_sorties": "bases",
                "evaluate_container_mix": 2,
                "evaluate_bases": 1,
                "summarise_tradeoffs": 1,
                "plot_tradeoffs": 1,
                "write_memo": 1,
                "render_report": 1,
                "all": 1,
            },
        ),
        # The planner's solver time: the plans and what reads them, no walk.
        (
            {"planner": {"time_limit_s": 30}},
            {
                "plan_routes": "bases",
                "summarise_plans": 1,
                "export_planned_routes": 1,
                "export_planned_missions": 1,
                "render_report": 1,
                "all": 1,
            },
        ),
        # The quantile of the lognormal fits: the sensitivity analysis and the report, not
        # combine_routes (which reads other keys of analysis).
        (
            {"analysis": {"coverage_quantile": 0.8}},
            {"fit_sensitivity": 1, "render_report": 1, "all": 1},
        ),
        # The training of experience learning: the learning jobs and what follows them.
        (
            {"learning": {"epochs": 3}},
            {"learn_experience": "bases", "compare_learning": 1, "render_report": 1, "all": 1},
        ),
        # Running fewer experiments: the analyses over all experiments, nothing walks again.
        (
            {"walks": {"run": ["modified", "k4", "k12"]}},
            {"fit_sensitivity": 1, "render_report": 1, "all": 1},
        ),
    ],
    ids=[
        "best_routes",
        "height_m",
        "campaign_time_limit_s",
        "time_limit_s",
        "coverage_quantile",
        "epochs",
        "run",
    ],
)
def test_an_edit_reruns_only_what_reads_it(finished_run, tmp_path, override, expected):
    bases = len(pd.read_csv(finished_run / "results/bases/bases.csv"))
    expected = {rule: bases if n == "bases" else n for rule, n in expected.items()}
    assert planned(finished_run, tmp_path, override)[0] == expected


def test_more_walkers_for_one_experiment_walk_only_its_new_shard(finished_run, tmp_path):
    """k4 with 700 walkers per base (shards of 250): its shards 0 and 1 hold the same walkers
    as before and stay; shard 2 (walkers 500..699) walks again at every base. No other
    experiment walks again."""
    bases = len(pd.read_csv(finished_run / "results/bases/bases.csv"))
    counts, output = planned(
        finished_run, tmp_path, {"walks": {"experiments": {"k4": {"walkers_per_base": 700}}}}
    )
    assert counts == {
        "simulate_walks": bases,
        "collect_walks": 1,
        "export_best_routes": 1,
        "combine_routes": 1,
        "export_missions": 1,
        "fit_sensitivity": 1,
        "render_report": 1,
        "all": 1,
    }
    walked = re.findall(r"Walking shard (\d+) of experiment (\S+) from base", output)
    assert sorted(walked) == [("2", "k4")] * bases
    assert set(re.findall(r"of experiment (\S+)", output)) == {"k4"}
