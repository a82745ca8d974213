"""The cluster profile (profiles/slurm) against the rules it runs: without a cluster.

The run on a real SLURM is tests/test_cluster.py (`make test-cluster`)."""

from __future__ import annotations

import re

import yaml

from cluster import local_rules, rule_bodies, rule_threads
from helpers import ROOT

PROFILE = yaml.safe_load((ROOT / "profiles" / "slurm" / "config.yaml").read_text())


def declared(name: str, key: str, bodies) -> bool:
    """Whether rule `name` (or the rule it is made from) declares resource `key`."""
    parent, body = bodies[name]
    if re.search(rf"^        {key}=", body, re.M):
        return True
    return declared(parent, key, bodies) if parent else False


def test_the_retrieve_rules_are_local_rules():
    assert local_rules() == {"retrieve_elevation", "retrieve_roads", "retrieve_layer"}


def test_every_submitted_rule_declares_its_memory_and_runtime():
    bodies = rule_bodies()
    submitted = set(bodies) - local_rules()
    assert len(submitted) >= 20
    missing = sorted(
        (name, key)
        for name in submitted
        for key in ("mem_mb", "runtime")
        if not declared(name, key, bodies)
    )
    assert not missing, f"rules without resources of their own (they get the defaults): {missing}"


def test_cpus_come_from_the_rules_threads():
    # A cpus_per_task default overrides every rule's threads in the plugin: the walk shards
    # and the learning (threads 2) would get one CPU.
    for key in ("default-resources", "set-resources"):
        assert "cpus_per_task" not in str(PROFILE.get(key, "")), key
    assert "set-threads" not in PROFILE
    # `cores` caps every job's threads: it must not scale a rule down.
    assert PROFILE["cores"] >= max(rule_threads().values()) == 2


def test_groups_name_small_rules_of_the_workflow():
    bodies = rule_bodies()
    groups = PROFILE["groups"]
    assert set(groups) <= set(bodies), set(groups) - set(bodies)
    assert not set(groups) & local_rules()
    # The shards and the heavy rules stay jobs of their own.
    heavy = {
        "simulate_walks",
        "compute_distances",
        "plan_routes",
        "plan_sorties",
        "learn_experience",
    }
    assert not heavy & set(groups)


def test_status_from_squeue_within_min_job_age():
    # Without accounting sacct fails and the plugin would wait forever; squeue sees a finished
    # job for MinJobAge seconds, which the plugin wants at least 3 x the first-check delay.
    assert PROFILE["slurm-status-command"] == "squeue"
    start = (ROOT / "tools" / "slurm" / "start.sh").read_text()
    min_job_age = int(re.search(r"^MinJobAge=(\d+)$", start, re.M).group(1))
    assert min_job_age >= 3 * PROFILE["slurm-init-seconds-before-status-checks"]
    assert 3 * PROFILE["slurm-init-seconds-before-status-checks"] <= 300  # SLURM's default
    assert re.search(r"^AccountingStorageType=accounting_storage/none$", start, re.M)
