"""The workflow on a real SLURM cluster through profiles/slurm (`make test-cluster`).

Runs config/test.yaml through the profile on the one-node cluster of tools/slurm/start.sh and
compares it with the local run of the same config on 2 cores (the session's shared run; under
`.ci/run`, the one that `make test` made, see DRONEGO_TEST_RUN in tests/conftest.py). Checks
that every job that is not a local rule ran inside a SLURM job, with the CPUs of its rule's
threads, and that the results are identical. Needs that cluster: the tests run only when
DRONEGO_TEST_CLUSTER=1 (set by tools/slurm/test-cluster.sh), and then fail, rather than skip,
when SLURM does not answer.

DRONEGO_CLUSTER_PROFILE picks another profile (default profiles/slurm), e.g. one without the
job groups, to measure what grouping saves.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from cluster import (
    SqueuePoller,
    benchmark_seconds,
    distinct_jobs,
    finished_jobs,
    local_rules,
    overhead_table,
    read_jobcomp,
    rule_runs,
    rule_threads,
    submissions,
)
from helpers import ROOT

pytestmark = [
    pytest.mark.e2e,
    pytest.mark.cluster,
    pytest.mark.skipif(
        os.environ.get("DRONEGO_TEST_CLUSTER") != "1",
        reason="needs the local SLURM cluster: make test-cluster",
    ),
]

STATE_DIR = Path(os.environ.get("DRONEGO_SLURM_STATE", "/var/tmp/dronego-slurm"))
PROFILE = Path(os.environ.get("DRONEGO_CLUSTER_PROFILE", ROOT / "profiles" / "slurm"))
# Hard limits (s) of the two runs; `timeout -k` kills Snakemake, which after SIGTERM would
# keep waiting for its SLURM jobs.
LOCAL_LIMIT_S = 1200
CLUSTER_LIMIT_S = 1800
# Rules that run on the submitting host (the localrules) or run nothing (all).
LOCAL_RULES = local_rules() | {"all"}
# Outputs that record how long the solver took (wall_s, prepare_s): compared without those
# columns. The planner's progress is sampled at wall-clock times, so it is not compared.
TIMED_TABLES = (
    "plans/*.parquet",
    "plans/summary.csv",
    "campaign/planner/pool/*.parquet",
    "tradeoffs/pools/*.parquet",
)
#: Columns of seconds measured on the clock: every timed table has the first two; the
#: planner's plans also the time of each phase (docs/outputs.md).
TIMING_COLUMNS = ["wall_s", "prepare_s"]
PHASE_COLUMNS = ["read_s", "distances_s", "start_s", "solve_s", "measure_s", "bound_s"]
#: The distances of a base (rule compute_distances) record the seconds they took.
TIMED_ARRAYS = ("plans/distances/*.npz",)
NOT_COMPARED = ("plans/*_progress.csv", "field/summary.json")
COMPARED = ("**/*.parquet", "**/*.csv", "**/*.geojson", "**/*.plan", "**/*.npz", "**/*.json")


@pytest.fixture(scope="module")
def cpus() -> int:
    """The CPUs of the cluster's one node, which must be up and idle."""
    result = subprocess.run(
        ["sinfo", "--noheader", "--format=%T %c"],
        capture_output=True,
        text=True,
        timeout=30,
        check=False,
    )
    assert result.returncode == 0, f"sinfo failed (is the cluster up?): {result.stderr}"
    state, count = result.stdout.split()
    assert state == "idle", f"the cluster's node is {state}, expected idle"
    return int(count)


@pytest.fixture(scope="module")
def local_run(shared_run_record):
    """(working directory, wall seconds, Snakemake's output) of the test config run locally on
    2 cores: the session's shared run (tests/conftest.py), or, under `.ci/run`, the one that
    `make test` made just before (DRONEGO_TEST_RUN)."""
    run = shared_run_record
    return run.workdir, run.wall_s, run.output


@pytest.fixture(scope="module")
def cluster_run(tmp_path_factory, mirror, cpus, local_run):
    """The test config run through the cluster profile: a dict with the working directory,
    Snakemake's output, wall seconds, the SLURM submissions, the job-completion records and
    what squeue showed of each job."""
    workdir = tmp_path_factory.mktemp("cluster")
    command = [
        "timeout",
        "-k",
        "30",
        str(CLUSTER_LIMIT_S),
        str(Path(sys.executable).parent / "snakemake"),
        "--snakefile",
        str(ROOT / "Snakefile"),
        "--directory",
        str(workdir),
        "--configfile",
        str(ROOT / "config" / "test.yaml"),
        "--profile",
        str(PROFILE),
        # A group job runs side by side no more jobs than the node's CPUs hold.
        "--cores",
        str(cpus),
        # The test's jobs take seconds: check their status soon after submission.
        "--slurm-init-seconds-before-status-checks",
        "2",
        # Keep every job's SLURM log: the jobs' own record of their cores and rules.
        "--slurm-keep-successful-logs",
    ]
    start = time.monotonic()
    with SqueuePoller() as squeue:
        result = subprocess.run(command, capture_output=True, text=True, check=False)
    wall = time.monotonic() - start
    output = result.stdout + result.stderr
    assert result.returncode not in (124, 137), (
        f"the cluster run was killed after {CLUSTER_LIMIT_S} s:\n{output[-4000:]}"
    )
    assert result.returncode == 0, output[-6000:]
    subs = submissions(output)
    jobcomp = read_jobcomp(STATE_DIR / "jobcomp.log")
    run = {
        "workdir": workdir,
        "output": output,
        "wall": wall,
        "submissions": subs,
        "jobcomp": jobcomp,
        "squeue": squeue.jobs,
    }
    local_wall = local_run[1]
    groups = sum(1 for s in subs if s.label.startswith("group_"))
    jobs = len(distinct_jobs(output))
    print(
        f"\nCluster run ({PROFILE.relative_to(ROOT) if PROFILE.is_relative_to(ROOT) else PROFILE}"
        f", --cores {cpus}): {wall:.0f} s, {len(subs)} SLURM jobs ({groups} group jobs), "
        f"{jobs} Snakemake jobs; local run on 2 cores: {local_wall:.0f} s; "
        f"(cluster - local) / Snakemake jobs = {(wall - local_wall) / max(jobs, 1):.1f} s"
    )
    for line in overhead_table(subs, jobcomp, finished_jobs(output), benchmark_seconds(workdir)):
        print(line)
    print(f"{'SLURM id':>8} {'CPUs':>4} {'ProcCnt':>7} {'memory':>7}  job (squeue comment)")
    for sub in subs:
        seen = squeue.jobs.get(sub.slurm_id, {})
        record = jobcomp.get(sub.slurm_id, {})
        print(
            f"{sub.slurm_id:>8} {seen.get('cpus', '?'):>4} {record.get('ProcCnt', '?'):>7} "
            f"{seen.get('memory', '?'):>7}  {seen.get('comment', sub.label)}"
        )
    return run


def test_every_job_ran_in_a_slurm_job(cluster_run, local_run):
    """Each job of the run, but the local rules, finished inside a SLURM job (its Snakemake
    in the job's log says so), as often as Snakemake counted it and as the local run ran it;
    every SLURM job completed with exit code 0."""
    output = cluster_run["output"]
    subs = cluster_run["submissions"]
    assert subs, f"no job was submitted to SLURM:\n{output[-3000:]}"
    counted = Counter(rule for _, rule in distinct_jobs(output) if rule not in LOCAL_RULES)
    local = Counter(rule for _, rule in distinct_jobs(local_run[2]) if rule not in LOCAL_RULES)
    in_slurm: Counter[str] = Counter()
    for sub in subs:
        assert sub.log.is_file(), f"SLURM job {sub.slurm_id}: no log {sub.log}"
        runs = rule_runs(sub.log.read_text())
        assert runs, f"SLURM job {sub.slurm_id} ({sub.label}): its log shows no rule run"
        in_slurm.update(run.rule for run in runs)
    assert in_slurm == counted, (in_slurm, counted)
    assert counted == local, (counted, local)
    assert not LOCAL_RULES & set(in_slurm)
    for sub in subs:
        record = cluster_run["jobcomp"].get(sub.slurm_id)
        assert record is not None, f"SLURM job {sub.slurm_id} is not in the job-completion log"
        assert (record["JobState"], record["ExitCode"]) == ("COMPLETED", "0:0"), record


def test_jobs_get_the_cpus_of_their_rules_threads(cluster_run, cpus):
    """Every rule ran with as many cores as its `threads:` (the Snakemake running it inside
    the job's allocation was given that many), and a single-rule job was allocated exactly
    that many CPUs by SLURM (job-completion log and squeue); a group job at least the most
    that one of its rules needs, and no more than the node has."""
    threads = rule_threads()
    assert threads["simulate_walks"] == 2 and threads["learn_experience"] == 2
    squeue = cluster_run["squeue"]
    for sub in cluster_run["submissions"]:
        runs = rule_runs(sub.log.read_text())
        for run in runs:
            assert run.cores == min(threads[run.rule], cpus), (sub.slurm_id, run)
        allocated = int(cluster_run["jobcomp"][sub.slurm_id]["ProcCnt"])
        seen = squeue.get(sub.slurm_id)
        assert seen is not None, f"squeue never showed SLURM job {sub.slurm_id}"
        assert int(seen["cpus"]) == allocated, (sub.slurm_id, seen, allocated)
        needed = max(threads[run.rule] for run in runs)
        if sub.label.startswith("rule_"):
            assert allocated == threads[sub.label.removeprefix("rule_")], (sub, allocated)
        else:
            assert needed <= allocated <= cpus, (sub, allocated)


def relative_files(root: Path, patterns: tuple[str, ...]) -> set[str]:
    return {str(p.relative_to(root)) for pattern in patterns for p in root.glob(pattern)}


def test_results_are_identical_to_the_local_run(cluster_run, local_run):
    """Walks, pairs, fits, learning, plans, campaign and every other table, route and flight
    plan are byte-identical to the local run's; the planner's tables, which record solver
    time, are identical but for those columns."""
    local = local_run[0] / "results"
    cluster = cluster_run["workdir"] / "results"
    files = relative_files(local, COMPARED) - relative_files(local, NOT_COMPARED)
    assert relative_files(cluster, COMPARED) - relative_files(cluster, NOT_COMPARED) == files
    timed = relative_files(local, TIMED_TABLES)
    timed_arrays = relative_files(local, TIMED_ARRAYS)
    assert timed_arrays, "no distances file in the local run"
    for required in (
        "walks/modified/walks.parquet",
        "combine/modified/pairs.csv",
        "sensitivity/lognormal_fits.csv",
        "plans/1.parquet",
        "tradeoffs/container_mix.csv",
        "tradeoffs/recommendation.csv",
        "tradeoffs/bases_k.csv",
    ):
        assert required in files
    assert any(name.startswith("walks/modified/1/shard_") for name in files)
    different = []
    for name in sorted(files - timed - timed_arrays):
        if (local / name).read_bytes() != (cluster / name).read_bytes():
            different.append(name)
    assert not different, f"differ between the local and the cluster run: {different}"
    for name in sorted(timed):
        read = pd.read_parquet if name.endswith(".parquet") else pd.read_csv
        a, b = read(local / name), read(cluster / name)
        assert set(TIMING_COLUMNS) <= set(a.columns), name
        drop = {"columns": [c for c in TIMING_COLUMNS + PHASE_COLUMNS if c in a.columns]}
        pd.testing.assert_frame_equal(a.drop(**drop), b.drop(**drop))
    for name in sorted(timed_arrays):
        with np.load(local / name) as a, np.load(cluster / name) as b:
            assert set(a.files) == set(b.files) and "compute_s" in a.files, name
            for key in sorted(set(a.files) - {"compute_s"}):
                np.testing.assert_array_equal(a[key], b[key], err_msg=f"{name}: {key}")
