"""Helpers of the cluster test (tests/test_cluster.py): what SLURM and the jobs themselves
recorded of a run through profiles/slurm, read independently of the executor plugin.

- Snakemake's own log of the run: which job was submitted as which SLURM job, and when it saw
  each job finish.
- The SLURM log of every job (kept with --slurm-keep-successful-logs): the Snakemake that runs
  each rule inside the job's CPU allocation says how many cores it was given ("Provided
  cores: N", from the CPUs the job may run on) and which rule it finished.
- SLURM's job-completion log (jobcomp/filetxt, written by tools/slurm/start.sh's cluster):
  state, exit code, CPUs, submit, start and end of every job.
- squeue, polled while the run goes on: each job's CPUs and comment as the scheduler had them.
- The rule files: each rule's `threads:` (1 when a rule has none).
"""

from __future__ import annotations

import itertools
import re
import statistics
import subprocess
import threading
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path

from helpers import ROOT

SUBMITTED = re.compile(r"Job (\S+) has been submitted with SLURM jobid (\d+) \(log: (\S+)\)")
FINISHED = re.compile(
    r"^\[(\w{3} \w{3} +\d+ [\d:]+ \d{4})\]\nFinished jobid: (\d+) \(Rule: (\w+)\)", re.M
)
HEADER = re.compile(r"^SNAKEMAKE\n=+\n", re.M)
PROVIDED = re.compile(r"^Provided cores: (\d+)", re.M)
ALLOWED = re.compile(r"--allowed-rules (\w+)")
RULE_FINISHED = re.compile(r"^Finished jobid: \d+ \(Rule: (\w+)\)", re.M)
RULE_BLOCK = re.compile(r"^(?:rule|checkpoint) (\w+):\n((?:(?: .*)?\n)*)", re.M)
USE_RULE = re.compile(r"^use rule (\w+) as (\w+) with:\n((?:(?: .*)?\n)*)", re.M)
LOCALRULES = re.compile(r"^localrules:\n((?:    \w+,?\n)+)", re.M)
THREADS = re.compile(r"^    threads: (\d+)\s*$", re.M)


def rule_bodies(rules_dir: Path = ROOT / "workflow" / "rules") -> dict[str, tuple[str | None, str]]:
    """{rule: (parent, body)} of every rule in the .smk files: the indented lines under
    `rule X:` or `checkpoint X:` (parent None), or under `use rule A as X with:` (parent A)."""
    bodies: dict[str, tuple[str | None, str]] = {}
    for path in sorted(rules_dir.glob("*.smk")):
        text = path.read_text()
        for name, body in RULE_BLOCK.findall(text):
            bodies[name] = (None, body)
        for parent, name, body in USE_RULE.findall(text):
            bodies[name] = (parent, body)
    return bodies


def rule_threads(rules_dir: Path = ROOT / "workflow" / "rules") -> dict[str, int]:
    """{rule: threads} from the `threads:` of every rule in the .smk files (1 without); a rule
    made by `use rule A as B with:` has A's threads unless it gives its own."""
    bodies = rule_bodies(rules_dir)

    def threads(name: str) -> int:
        parent, body = bodies[name]
        match = THREADS.search(body)
        if match:
            return int(match.group(1))
        return threads(parent) if parent else 1

    return {name: threads(name) for name in bodies}


def local_rules(rules_dir: Path = ROOT / "workflow" / "rules") -> set[str]:
    """The rules named in the `localrules:` of the .smk files (run on the submitting host)."""
    names = set()
    for path in sorted(rules_dir.glob("*.smk")):
        for block in LOCALRULES.findall(path.read_text()):
            names |= {name.strip(" ,") for name in block.split()}
    return names


@dataclass
class Submission:
    """One SLURM job of a run: Snakemake's job id (a group's uuid for a group job), SLURM's
    job id and the job's SLURM log."""

    snakemake_id: str
    slurm_id: str
    log: Path

    @property
    def label(self) -> str:
        """The log's folder under slurm_logs: rule_<rule> or group_<group>_<rules>."""
        parts = self.log.parts
        return parts[parts.index("slurm_logs") + 1]


def submissions(output: str) -> list[Submission]:
    """Every SLURM submission in Snakemake's output, in order (each job once)."""
    seen: dict[str, Submission] = {}
    for snakemake_id, slurm_id, log in SUBMITTED.findall(output):
        seen.setdefault(slurm_id, Submission(snakemake_id, slurm_id, Path(log.rstrip("."))))
    return list(seen.values())


def finished_jobs(output: str) -> list[tuple[datetime, str, str]]:
    """(time, Snakemake job id, rule) of every job Snakemake reported finished."""
    return [
        (datetime.strptime(" ".join(when.split()), "%a %b %d %H:%M:%S %Y"), jobid, rule)
        for when, jobid, rule in FINISHED.findall(output)
    ]


def distinct_jobs(output: str) -> set[tuple[str, str]]:
    """(Snakemake job id, rule) of every job Snakemake reported finished, each once: when a
    SLURM group job (profiles/slurm: group report) ends, Snakemake 9 may print "Finished
    jobid" several times for one job of the group (seen: 3 times for compare_learning, with
    "53 of 51 steps (104%) done"), while the group's log shows each rule run once."""
    return {(jobid, rule) for _, jobid, rule in finished_jobs(output)}


@dataclass
class RuleRun:
    """One rule run inside a SLURM job: the rule and the cores its Snakemake was given."""

    rule: str
    cores: int


def rule_runs(log_text: str) -> list[RuleRun]:
    """The rules a SLURM job's log shows run by an inner Snakemake: the one that runs one rule's
    job under `srun` inside the job's allocation (the outer one, `--executor slurm-jobstep`,
    only dispatches), each with the cores that Snakemake was provided. A rule counts when its
    inner Snakemake reports it finished."""
    runs = []
    starts = [m.start() for m in HEADER.finditer(log_text)] + [len(log_text)]
    for start, end in itertools.pairwise(starts):
        block = log_text[start:end]
        command = next((ln for ln in block.splitlines() if ln.strip().startswith("Command:")), "")
        allowed = ALLOWED.search(command)
        if "--executor slurm-jobstep" in command or allowed is None:
            continue
        provided = PROVIDED.search(block)
        finished = RULE_FINISHED.search(block)
        if finished is not None and finished.group(1) == allowed.group(1):
            runs.append(RuleRun(allowed.group(1), int(provided.group(1)) if provided else 0))
    return runs


def read_jobcomp(path: Path) -> dict[str, dict[str, str]]:
    """{JobId: {field: value}} of SLURM's job-completion log (jobcomp/filetxt)."""
    jobs = {}
    if not path.is_file():
        return jobs
    for line in path.read_text().splitlines():
        fields = dict(token.split("=", 1) for token in line.split() if "=" in token)
        if "JobId" in fields:
            jobs[fields["JobId"]] = fields
    return jobs


def slurm_time(value: str) -> datetime:
    return datetime.strptime(value, "%Y-%m-%dT%H:%M:%S")


@dataclass
class SqueuePoller:
    """Polls `squeue --states=all` every `interval_s` in a thread and keeps, per job id, the
    last row seen: {id: {"cpus", "memory", "state", "name", "comment"}}."""

    interval_s: float = 2.0
    jobs: dict[str, dict[str, str]] = field(default_factory=dict)
    _stop: threading.Event = field(default_factory=threading.Event)
    _thread: threading.Thread | None = None

    def _poll(self) -> None:
        result = subprocess.run(
            ["squeue", "--states=all", "--noheader", "--format=%i|%C|%m|%T|%j|%k"],
            capture_output=True,
            text=True,
            timeout=30,
            check=False,
        )
        for line in result.stdout.splitlines():
            parts = line.split("|", 5)
            if len(parts) == 6:
                jobid, cpus, memory, state, name, comment = parts
                self.jobs[jobid] = {
                    "cpus": cpus,
                    "memory": memory,
                    "state": state,
                    "name": name,
                    "comment": comment,
                }

    def _run(self) -> None:
        while not self._stop.is_set():
            self._poll()
            self._stop.wait(self.interval_s)

    def __enter__(self) -> SqueuePoller:
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=60)
        self._poll()


def benchmark_seconds(workdir: Path) -> dict[str, list[float]]:
    """{rule: [wall seconds of each job]} from the run's benchmarks/ (one folder or file per
    rule, named after it)."""
    seconds: dict[str, list[float]] = {}
    for path in sorted((workdir / "benchmarks").rglob("*.tsv")):
        rule = path.relative_to(workdir / "benchmarks").parts[0].removesuffix(".tsv")
        lines = path.read_text().splitlines()
        if len(lines) >= 2:
            seconds.setdefault(rule, []).append(float(lines[1].split("\t")[0]))
    return seconds


def overhead_table(
    subs: list[Submission],
    jobcomp: dict[str, dict[str, str]],
    finished: list[tuple[datetime, str, str]],
    benchmarks: dict[str, list[float]],
) -> list[str]:
    """Lines that say what a SLURM job costs beyond its work, per rule of the single-rule
    jobs: mean time in SLURM (end - start), mean work (the rule's benchmark), their
    difference (the start-up inside the job: two Snakemake starts and srun); the same per job
    run inside group jobs (which the plugin runs one after another); and the mean delay from
    a job's end to Snakemake seeing it finished (the status checks)."""
    noticed = {jobid: when for when, jobid, _ in finished}
    per_rule: dict[str, list[float]] = {}
    lags = []
    for sub in subs:
        record = jobcomp.get(sub.slurm_id)
        if record is None or not sub.label.startswith("rule_"):
            continue
        rule = sub.label.removeprefix("rule_")
        start, end = slurm_time(record["StartTime"]), slurm_time(record["EndTime"])
        per_rule.setdefault(rule, []).append((end - start).total_seconds())
        if sub.snakemake_id in noticed:
            lags.append((noticed[sub.snakemake_id] - end).total_seconds())
    lines = [f"{'rule':<24} {'jobs':>4} {'in SLURM s':>10} {'work s':>7} {'start-up s':>10}"]
    startups = []
    for rule, spans in sorted(per_rule.items()):
        work = statistics.mean(benchmarks.get(rule, [0.0]))
        startup = statistics.mean(spans) - work
        startups += [span - work for span in spans]
        mean = statistics.mean(spans)
        lines.append(f"{rule:<24} {len(spans):>4} {mean:>10.1f} {work:>7.1f} {startup:>10.1f}")
    if startups:
        lines.append(f"mean start-up inside a single-rule job: {statistics.mean(startups):.1f} s")
    members, extra, groups = 0, 0.0, 0
    for sub in subs:
        record = jobcomp.get(sub.slurm_id)
        if record is None or not sub.label.startswith("group_") or not sub.log.is_file():
            continue
        runs = rule_runs(sub.log.read_text())
        span = (slurm_time(record["EndTime"]) - slurm_time(record["StartTime"])).total_seconds()
        work = sum(statistics.mean(benchmarks.get(run.rule, [0.0])) for run in runs)
        members += len(runs)
        extra += span - work
        groups += 1
    if members:
        lines.append(
            f"{members} jobs in {groups} group jobs: {extra / members:.1f} s per job beyond its "
            "work (its rule's mean benchmark)"
        )
    if lags:
        lines.append(
            f"mean delay from a job's end to Snakemake seeing it: {statistics.mean(lags):.1f} s "
            f"(max {max(lags):.0f} s)"
        )
    return lines
