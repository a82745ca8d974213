"""Benchmarks that print figures: ``python -m dronego.bench packing``, ``... walks``,
``... planner``, ``... planner-scale``, ``... campaign``, ``... missions`` and ``... data``.

``walks``: the walk engine on the Puerto Rico field from base 1 (K = 8, modified model):
walks and accepted moves per second on 1 thread and on all cores, compile time apart, and
the plain-Python reference (:mod:`dronego.walk.reference`) on a small sample, with their ratio.
Targets: 10 000 walks in at most 1 s on 2 cores, at least 10 million accepted moves per
second per core, at least 500 times the reference per core.

``planner``: the planner (docs/model.md section 9) on every base of a ``make run``'s results
by the workflow's entry point :func:`dronego.planner.run.run_planner`, with the run's config
(or ``--time-limit``, the solver seconds of a base, shared by its problems as in the workflow;
``--iteration-limit``), ``--runs`` times: per base and problem the coverage against the
best-known value (:data:`dronego.bench.figures.BEST_KNOWN`, issue 22's measurements at the
Puerto Rico bases), the nested bound, the gap of the plan and of the best known, the solver's
iterations and seconds, the distances' seconds, the base's wall time and its overhead share
(wall time of ``run_planner``, measured from outside, less the solver's seconds, over the
solver's seconds; issue 22's target: at most 0.25 on an idle machine), each as median
[min, max] over the runs, with the machine's load average and cores; and the walk's best
feasible single route and greedy fleet set (experiment ``planner.compare_experiment``) and the
ratios to them when the results hold them (targets: at least 5x the walk's best single route
at every base, at least 7x its fleet set on average).

``planner-scale``: the planner on larger problems (:mod:`dronego.bench.scale`): per base
today's problem, twice the MFD (the route budget doubled: four times the area in reach) and
the default MFD on a field of ``--cell-size`` (50) m cells built from the mirror around the
base (kept in ``--out``, default ``<root>/resources/bench``). Per case the clients and the
estimated peak memory of the dense client matrices (32 bytes per client pair,
:data:`dronego.bench.figures.STAGE_BYTES`); the cases of ``--run-bases`` (default base 2) whose
estimate fits ``--memory-cap`` (6 GiB) less 1 GiB are planned in a child process capped at
that address space: seconds of the distances, the rest of planning (starts, flying, the
neighbourhood), the solver and the bound, peak resident memory, and each problem's coverage
(start, bound, gap).

``campaign``: the two ways to plan the planner's candidate sorties of a base for the campaign
(docs/model.md section 10), ``joint`` and ``sequential``, on every base of a ``make run``'s
results by the entry point :func:`dronego.campaign.run.run_sorties`, with the run's config (or
``--time-limit``, the solver seconds of a base): per base and method the wall time, the
candidates and the importance of their union (and that per second), and the campaign of the
base's drones flying that pool alone (:func:`dronego.campaign.run.fly_campaign`): the share of
the base's reach filmed in ``campaign.hours`` and the hours to each target share.

``missions``: the flight tracks of walk routes (docs/model.md, "Missions") on the field of
``--results`` (else built from the mirror) from base 1, K = 8 and K = 12, with the default
``missions`` settings: per K the route cells (one waypoint each before simplification) and the
track's waypoints and mission items (median, 90th percentile, largest; also for the routes
of at least 100 cells), the plans over
``missions.max_items`` before and after, the lowest clearance, and the time per
:func:`dronego.export.flight.flight_track` call.

Both read the run from ``--results`` (default ``<root>/results``) and its config from
``--config`` (default ``<results>/report/config.yaml``, else ``<root>/config/config.yaml``),
and write their plans to ``--out`` (default a temporary folder, removed afterwards).

``delivery``: the delivery stage (:mod:`dronego.bench.delivery`) on the run in ``--results``:
the time of the paths as flown from every road cell to each destination (the bases stage's
part, per destination), each base's path to each of its destinations, and the whole stage
(:func:`dronego.delivery.run.run_deliveries`; target: at most 30 s added to the default run).

``tradeoffs``: the trade-offs (:mod:`dronego.bench.tradeoffs`) on the run in ``--results``:
the time of one container mix flown by its entry point (:func:`dronego.tradeoff.run.run_mix`,
``--repeat`` times) and the whole sweep's jobs from the run's benchmarks/ files (wall and CPU
seconds per rule, and in all).

``data``: data.source files (:mod:`dronego.bench.data`): a generated OpenStreetMap extract
of at least 50 MB read by GDAL's OSM driver (the workflow's reader) and by pyosmium, time and
peak memory each, and the time from the roads file to the field of the San Juan test region.

``packing``: every cargo-bay decision of the default config (targets: all under 10 s in
total) and one container per base (target: each under 60 s). The containers are those of
``--results`` (``results/``) when ``make run`` has produced them, else the paper's three
configurations.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from dronego.bench.data import bench_data
from dronego.bench.delivery import bench_delivery
from dronego.bench.fleet import bench_packing
from dronego.bench.scale import CASES, bench_planner_scale
from dronego.bench.solvers import bench_campaign, bench_planner
from dronego.bench.tradeoffs import bench_tradeoffs
from dronego.bench.walks import bench_missions, bench_walks

ROOT = Path(__file__).resolve().parents[3]


def _run_options(parser: argparse.ArgumentParser) -> None:
    """The options naming a run's files: its results, its config and where to write."""
    parser.add_argument(
        "--results", type=Path, default=None, help="the run's results folder (<root>/results)"
    )
    parser.add_argument(
        "--config",
        type=Path,
        default=None,
        help="the run's config (<results>/report/config.yaml, else <root>/config/config.yaml)",
    )
    parser.add_argument(
        "--out", type=Path, default=None, help="where to write the plans (a temporary folder)"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m dronego.bench",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sub = parser.add_subparsers(dest="command", required=True)
    packing = sub.add_parser("packing", help="cargo-bay decisions and container packings")
    packing.add_argument("--root", type=Path, default=ROOT, help="project root")
    packing.add_argument(
        "--results", type=Path, default=None, help="a run's results folder (<root>/results)"
    )
    packing.add_argument("--repeat", type=int, default=3, help="repetitions of the bay timing")
    walks = sub.add_parser("walks", help="walk engine on 1 and all cores vs the reference")
    walks.add_argument("--root", type=Path, default=ROOT, help="project root")
    walks.add_argument(
        "--results", type=Path, default=None, help="a run's results folder (<root>/results)"
    )
    walks.add_argument("--walkers", type=int, default=10_000, help="walkers per timing")
    walks.add_argument(
        "--reference-walkers", type=int, default=200, help="walkers for the plain-Python reference"
    )
    walks.add_argument("--repeat", type=int, default=3, help="repetitions of each engine timing")
    planner = sub.add_parser(
        "planner", help="planned routes of every base vs the best known, bound, overhead"
    )
    planner.add_argument("--root", type=Path, default=ROOT, help="project root")
    _run_options(planner)
    planner.add_argument(
        "--time-limit", type=float, default=None, help="solver seconds per base (config)"
    )
    planner.add_argument(
        "--iteration-limit", type=int, default=None, help="solver iterations per problem"
    )
    planner.add_argument(
        "--runs", type=int, default=1, help="repetitions; figures as median [min, max]"
    )
    scale = sub.add_parser(
        "planner-scale", help="the planner at twice the MFD and on 50 m cells: size, memory"
    )
    scale.add_argument("--root", type=Path, default=ROOT, help="project root")
    scale.add_argument(
        "--results", type=Path, default=None, help="the run's results folder (<root>/results)"
    )
    scale.add_argument(
        "--config",
        type=Path,
        default=None,
        help="the run's config (<results>/report/config.yaml, else <root>/config/config.yaml)",
    )
    scale.add_argument(
        "--out",
        type=Path,
        default=None,
        help="where the fine fields are built and kept (<root>/resources/bench)",
    )
    scale.add_argument(
        "--bases", type=int, nargs="+", default=None, help="bases to count (all of the run's)"
    )
    scale.add_argument(
        "--run-bases",
        type=int,
        nargs="*",
        default=[2],
        help="bases whose cases are built and planned when they fit the cap (2)",
    )
    scale.add_argument("--cell-size", type=float, default=50.0, help="the fine field's cell (m)")
    scale.add_argument(
        "--time-limit", type=float, default=None, help="solver seconds per base (config)"
    )
    scale.add_argument(
        "--iteration-limit", type=int, default=None, help="solver iterations per problem"
    )
    scale.add_argument(
        "--cases",
        nargs="+",
        choices=CASES,
        default=list(CASES),
        help="today's problem, twice the MFD, the fine field",
    )
    scale.add_argument(
        "--memory-cap", type=float, default=6.0, help="address-space cap of a case (GiB)"
    )
    campaign = sub.add_parser(
        "campaign", help="the campaign's candidate sorties: joint vs sequential"
    )
    campaign.add_argument("--root", type=Path, default=ROOT, help="project root")
    _run_options(campaign)
    campaign.add_argument(
        "--time-limit", type=float, default=None, help="solver seconds per base (config)"
    )
    campaign.add_argument(
        "--methods", nargs="+", default=["joint", "sequential"], help="methods to compare"
    )
    missions = sub.add_parser("missions", help="flight tracks of walk routes: items, time")
    missions.add_argument("--root", type=Path, default=ROOT, help="project root")
    missions.add_argument(
        "--results", type=Path, default=None, help="a run's results folder (<root>/results)"
    )
    missions.add_argument("--walkers", type=int, default=2000, help="walks per K")
    delivery = sub.add_parser("delivery", help="paths as flown and the delivery stage: time")
    delivery.add_argument("--root", type=Path, default=ROOT, help="project root")
    _run_options(delivery)
    tradeoffs = sub.add_parser("tradeoffs", help="one container mix flown; the sweep's jobs")
    tradeoffs.add_argument("--root", type=Path, default=ROOT, help="project root")
    tradeoffs.add_argument("--repeat", type=int, default=1, help="times the mix is flown")
    _run_options(tradeoffs)
    data = sub.add_parser("data", help="reading a large .osm.pbf; roads file to field")
    data.add_argument("--root", type=Path, default=ROOT, help="project root")
    data.add_argument("--ways", type=int, default=900_000, help="ways of the extract")
    data.add_argument("--nodes-per-way", type=int, default=10, help="nodes of each way")
    data.add_argument(
        "--keep", type=Path, default=None, help="folder to keep the extract in (a temporary one)"
    )
    args = parser.parse_args(argv)
    if args.command == "data":
        bench_data(args.root, args.ways, args.nodes_per_way, args.keep)
        return 0
    results = args.results or args.root / "results"
    if args.command == "packing":
        bench_packing(args.root, results, args.repeat)
    elif args.command == "walks":
        bench_walks(
            args.root,
            results,
            args.walkers,
            args.reference_walkers,
            args.repeat,
        )
    elif args.command == "planner":
        bench_planner(
            args.root,
            results,
            args.config,
            args.out,
            args.time_limit,
            args.iteration_limit,
            args.runs,
        )
    elif args.command == "planner-scale":
        bench_planner_scale(
            args.root,
            results,
            args.config,
            args.out or args.root / "resources" / "bench",
            args.bases,
            args.run_bases,
            args.cell_size,
            args.time_limit,
            args.iteration_limit,
            args.memory_cap,
            tuple(args.cases),
        )
    elif args.command == "delivery":
        bench_delivery(args.root, results, args.config, args.out)
    elif args.command == "tradeoffs":
        bench_tradeoffs(args.root, results, args.config, args.out, args.repeat)
    elif args.command == "missions":
        bench_missions(args.root, results, args.walkers)
    elif args.command == "campaign":
        bench_campaign(
            args.root,
            results,
            args.config,
            args.out,
            args.time_limit,
            args.methods,
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
