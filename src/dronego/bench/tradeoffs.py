"""Benchmark of the trade-offs (``python -m dronego.bench tradeoffs``, docs/model.md section
14) on a finished run: the time of one container mix flown here by its entry point
(:func:`dronego.tradeoff.run.run_mix`: its deliveries and the campaign on the sweep's pools),
and the whole sweep's jobs as the run measured them (its benchmarks/ files: seconds of wall
time and of CPU per rule, the pools, the mixes and the k comparison)."""

from __future__ import annotations

import os
import time
from pathlib import Path
from types import SimpleNamespace

import pandas as pd

from dronego.bench.runs import needed_files, out_folder, run_config
from dronego.fleet.tables import read_fleet_folder
from dronego.tradeoff.run import SystemInputs, run_mix, system_settings
from dronego.tradeoff.settings import system_params

#: The trade-off rules whose benchmark files make up the sweep.
SWEEP_RULES = (
    "list_container_mixes",
    "plan_sweep_sorties",
    "evaluate_container_mix",
    "evaluate_bases",
    "summarise_tradeoffs",
)


def sweep_times(benchmarks: Path) -> pd.DataFrame:
    """Per trade-off rule of :data:`SWEEP_RULES`: its jobs, their wall seconds (sum, largest)
    and CPU seconds (sum), from the run's ``benchmarks/`` folder (Snakemake's benchmark
    files: column ``s`` wall, ``cpu_time``)."""
    rows = []
    for rule in SWEEP_RULES:
        files = [benchmarks / f"{rule}.tsv", *sorted((benchmarks / rule).rglob("*.tsv"))]
        tables = [pd.read_csv(f, sep="\t").iloc[[-1]] for f in files if f.is_file()]
        if not tables:
            continue
        table = pd.concat(tables, ignore_index=True)
        rows.append(
            {
                "rule": rule,
                "jobs": len(table),
                "wall_s": float(table["s"].sum()),
                "largest_s": float(table["s"].max()),
                "cpu_s": float(table["cpu_time"].sum()),
            }
        )
    return pd.DataFrame(rows, columns=["rule", "jobs", "wall_s", "largest_s", "cpu_s"])


def bench_tradeoffs(
    root: Path, results: Path, config_path: Path | None, out: Path | None, repeat: int = 1
) -> None:
    """Time one container mix (the largest of base 1) flown here, ``repeat`` times, and print
    the sweep's jobs as the run in ``results`` measured them."""
    config = run_config(results, config_path, root)
    tradeoffs = results / "tradeoffs"
    files = {
        "mixes": tradeoffs / "mixes.csv",
        "paper_fleet": tradeoffs / "paper_fleet.csv",
        "bases": results / "bases" / "bases.csv",
        "assignment": results / "bases" / "base_destinations.csv",
        "field": results / "field" / "field.tif",
        "splits": results / "fleet" / "load_splits.csv",
    }
    needed_files(files, "bench tradeoffs")
    pools = sorted((tradeoffs / "pools").glob("*.parquet"))
    if not pools:
        raise SystemExit(f"bench tradeoffs: no sweep pools in {tradeoffs / 'pools'}")
    fleet = read_fleet_folder(root / "config" / "fleet")
    delivery, campaign = system_settings(SimpleNamespace(**system_params(config)), fleet)
    mixes = pd.read_csv(files["mixes"])
    base = int(mixes["base"].min())
    mix = int(mixes.loc[mixes["base"] == base, "mix"].max())
    print(
        f"tradeoffs bench on {results}: {os.cpu_count()} cores, load average "
        f"{os.getloadavg()[0]:.2f}; {len(mixes)} mixes over {mixes['base'].nunique()} bases"
    )
    inputs = SystemInputs(files["field"], root / config["destinations"], files["splits"])
    with out_folder(out) as folder:
        for i in range(repeat):
            start = time.perf_counter()
            row = run_mix(
                base,
                mix,
                files["mixes"],
                files["paper_fleet"],
                files["bases"],
                files["assignment"],
                pools,
                inputs,
                fleet,
                delivery,
                campaign,
                Path(folder) / f"mix_{i}.csv",
            )
            hours = {c: round(float(v), 2) for c, v in row.iloc[0].items() if "hours_to_" in c}
            print(
                f"  one mix (base {base} mix {mix}, {int(row['flying_reconnaissance'].iloc[0])} "
                f"flying drones, {int(row['sorties'].iloc[0])} sorties): "
                f"{time.perf_counter() - start:.2f} s; {hours}"
            )
    times = sweep_times(results.parent / "benchmarks")
    if times.empty:
        print("  the run has no benchmark files of the sweep (benchmarks/ beside results/)")
        return
    print("  the sweep as the run measured it (benchmarks/: wall s summed over jobs, CPU s):")
    for r in times.itertuples():
        print(
            f"    {r.rule}: {r.jobs} job(s), {r.wall_s:.1f} s (largest {r.largest_s:.1f} s), "
            f"CPU {r.cpu_s:.1f} s"
        )
    print(
        f"  whole sweep: {times['jobs'].sum()} jobs, {times['wall_s'].sum():.1f} job-seconds "
        f"({times['wall_s'].sum() / 3600:.3f} core-hours), CPU {times['cpu_s'].sum():.1f} s"
    )
