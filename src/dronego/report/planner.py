"""Tables and computed sentences of the report's "Planner vs walk" section (docs/model.md
section 9): results/plans/summary.csv and the coverage of each solve against solver time."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

from dronego.report.display import value_span

#: summary.csv's columns shown in the report, with their headings.
PLANNER_COLUMNS = {
    "base": "base",
    "problem": "problem",
    "routes": "routes",
    "coverage": "planner set coverage",
    "bound": "upper bound",
    "gap": "gap to the bound",
    "walk_coverage": "walk",
    "ratio": "ratio planner / walk",
    "reach_normalised": "planner, share of reach",
    "walk_reach_normalised": "walk, share of reach",
    "wall_s": "wall time (s)",
    "time_limit_s": "time limit (s)",
}
#: What the walk's figure is, per problem.
WALK_POPULATION = {
    "single": "the walk's best feasible single route",
    "fleet": "the union coverage of the walk's greedy fleet set",
}
#: A ratio within this of 1 counts as equal in the sentences (the coverages are float32 sums).
RATIO_TOLERANCE = 0.005


def planner_table(summary: pd.DataFrame) -> pd.DataFrame:
    """results/plans/summary.csv for display: one row per base and problem (single before
    fleet), the walk's column named by its experiment and population."""
    order = {problem: i for i, problem in enumerate(WALK_POPULATION)}
    rows = summary.assign(_order=summary["problem"].map(order)).sort_values(["base", "_order"])
    out = rows[[c for c in PLANNER_COLUMNS if c in rows.columns]].rename(columns=PLANNER_COLUMNS)
    experiment = ", ".join(str(e) for e in summary["walk_experiment"].unique())
    out = out.rename(columns={"walk": f"walk ({experiment}): best route / greedy set"})
    return out.reset_index(drop=True)


def reconnaissance_text(fleet: pd.DataFrame) -> str:
    """The reconnaissance drone type of each base in results/fleet/fleet.csv, e.g.
    "B (bases 1, 2, 3)"."""
    rows = fleet[fleet["role"].astype(str).str.contains("reconnaissance")]
    parts = []
    for drone, group in rows.groupby("drone", sort=True):
        bases = sorted(int(b) for b in group["base"].unique())
        label = "base" if len(bases) == 1 else "bases"
        parts.append(f"{drone} ({label} {', '.join(map(str, bases))})")
    return "; ".join(parts) if parts else "(none)"


def planner_sentence(
    summary: pd.DataFrame, fleet: pd.DataFrame, walk_settings: Mapping[str, Any] | None = None
) -> str:
    """What the planner's table compares (the walk experiment, the drone, the walk's
    population per problem) and the ratio planner / walk per problem, from summary.csv."""
    experiment = ", ".join(str(e) for e in summary["walk_experiment"].unique())
    walkers = ""
    if walk_settings and "walkers_per_base" in walk_settings:
        walkers = f" ({int(walk_settings['walkers_per_base']):,} walkers per base)"
    parts = []
    for problem, population in WALK_POPULATION.items():
        rows = summary[summary["problem"] == problem]
        if rows.empty:
            continue
        what = (
            "one route per base"
            if problem == "single"
            else f"each base's fleet ({value_span(rows['routes'], 0)} routes)"
        )
        higher = int((rows["ratio"] > 1 + RATIO_TOLERANCE).sum())
        lower = int((rows["ratio"] < 1 - RATIO_TOLERANCE).sum())
        parts.append(
            f"with {what}, the planner's set coverage is **{value_span(rows['ratio'])} times** "
            f"{population} (higher at {higher}, equal at {len(rows) - higher - lower}, lower at "
            f"{lower} of {len(rows)} bases; gap to the planner's upper bound "
            f"{value_span(100 * rows['gap'], 0)} %)"
        )
    return (
        f"The planner against walk experiment **{experiment}**{walkers}, every route flown by "
        f"the reconnaissance drone {reconnaissance_text(fleet)}: "
        + "; ".join(parts)
        + ". Coverage is the road importance of the distinct cells the routes fly over, a cell "
        "shared by two routes counted once; the share of reach divides it by the road "
        "importance within reach of the base (road cells whose over-land round trip is at most "
        "the MFD)."
    )


def progress_sentence(progress: pd.DataFrame) -> str:
    """The set coverage of each problem's solves at their checkpoints as a share of their final
    one (the span over the bases), from results/plans/{base}_progress.csv (one solve per base
    and problem)."""
    parts = []
    for problem in WALK_POPULATION:
        rows = progress[progress["problem"] == problem]
        if rows.empty:
            continue
        shares: dict[float, list[float]] = {}
        finals = []
        for _, solve in rows.groupby("base", sort=True):
            solve = solve.sort_values("time_s", kind="stable")
            final = solve.iloc[-1]
            finals.append(float(final["time_s"]))
            checkpoints = solve.drop_duplicates("time_s", keep="last").iloc[:-1]
            for r in checkpoints.itertuples():
                share = r.set_coverage / final["set_coverage"] if final["set_coverage"] else 1
                shares.setdefault(float(r.time_s), []).append(100 * share)
        at = [f"{value_span(v, 0)} % at {t:g} s" for t, v in sorted(shares.items())]
        if at:
            at[0] = at[0].replace(" % at", " % of the final set coverage at", 1)
        label = "single-route problem" if problem == "single" else "fleet problem"
        at.append(f"the final at {value_span(finals, 0)} s")
        parts.append(f"{label}: {', '.join(at)}")
    checkpoints = progress.groupby(["base", "problem"])["time_s"].transform("max")
    times = sorted(progress.loc[progress["time_s"] < checkpoints, "time_s"].unique())
    listed = ", ".join(f"{t:g}" for t in times)
    return (
        f"Each line is **one solve**, observed at {listed} s of solver time (0 s: the starting "
        "solution) and when it stopped. The solver's search does not depend on when it is "
        "stopped, so each point is also what a run with that time limit returns. Over the "
        "bases, " + "; ".join(parts) + "."
    )
