"""Tables and computed sentences of the report's notebook 03_analyses: the learning
comparison, the neighbour rules, the fits' texts and the paper's headline figures beside
ours."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

from dronego.analysis.sensitivity import FEASIBLE
from dronego.report.display import value_span
from dronego.report.paper import PAPER_HEADLINES


def _with_interval(values, lo, hi, digits: int = 2, sign: bool = False) -> list[str]:
    """ "v [lo, hi]" strings (``sign``: with a leading + or -); empty where v is NaN."""
    spec = f"+.{digits}f" if sign else f".{digits}f"
    return [
        "" if pd.isna(v) else f"{v:{spec}} [{a:{spec}}, {b:{spec}}]"
        for v, a, b in zip(values, lo, hi, strict=True)
    ]


def learning_table(comparison: pd.DataFrame) -> pd.DataFrame:
    """Per base and condition (without, with, control) of results/learning/comparison.csv,
    every column with its population and 95 % interval: the feasible share of all walkers;
    of the feasible routes the mean, best and top-10 coverage (best and top-10 with bootstrap
    intervals); the paired coverage difference to ``without`` of the walkers feasible in both
    conditions and of all walkers."""
    c = comparison
    others = c["learning"] != "without"

    def paired(column: str) -> list[str]:
        text = _with_interval(c[column], c[f"{column}_lo"], c[f"{column}_hi"], sign=True)
        return [t if o else "" for t, o in zip(text, others, strict=True)]

    return pd.DataFrame(
        {
            "base": c["base"],
            "learning": c["learning"],
            "feasible share (all walkers)": _with_interval(
                c["feasible_share"], c["feasible_share_lo"], c["feasible_share_hi"], 3
            ),
            "feasible routes": c["feasible_routes"],
            "mean coverage (feasible routes)": _with_interval(
                c["mean_coverage_feasible"],
                c["mean_coverage_feasible_lo"],
                c["mean_coverage_feasible_hi"],
            ),
            "best (feasible routes, bootstrap)": _with_interval(
                c["best_coverage_feasible"],
                c["best_coverage_feasible_lo"],
                c["best_coverage_feasible_hi"],
                1,
            ),
            "top-10 (feasible routes, bootstrap)": _with_interval(
                c["top10_coverage_feasible"],
                c["top10_coverage_feasible_lo"],
                c["top10_coverage_feasible_hi"],
                1,
            ),
            "paired difference (walkers feasible in both)": paired(
                "paired_coverage_difference_feasible"
            ),
            "walkers feasible in both": [
                int(n) if o else ""
                for n, o in zip(c["paired_feasible_walkers"], others, strict=True)
            ],
            "paired difference (all walkers)": paired("paired_coverage_difference_all"),
        }
    )


def learning_gains(comparison: pd.DataFrame, condition: str = "with") -> dict[str, str]:
    """Ranges over the bases of ``condition`` against ``without``, each on one population:
    the feasible share gain of all walkers (points); the relative gain (%) of the mean, the
    best and the top-10 coverage of the feasible routes; whether the paired coverage
    difference of the walkers feasible in both conditions has its 95 % interval above 0 at
    every base; and whether the top-10 difference's bootstrap interval is above 0 at every
    base."""
    by = comparison.set_index(["learning", "base"])
    mine, ref = by.loc[condition], by.loc["without"]
    share = 100 * (mine["feasible_share"] - ref["feasible_share"])
    mean = 100 * (mine["mean_coverage_feasible"] / ref["mean_coverage_feasible"] - 1)
    best = 100 * (mine["best_coverage_feasible"] / ref["best_coverage_feasible"] - 1)
    top = 100 * (mine["top10_coverage_feasible"] / ref["top10_coverage_feasible"] - 1)
    above = bool((mine["paired_coverage_difference_feasible_lo"] > 0).all())
    top_above = bool((mine["top10_coverage_feasible_difference_lo"] > 0).all())
    return {
        "feasible_points": value_span(share, 1),
        "mean_percent": value_span(mean, 0),
        "best_percent": value_span(best, 0),
        "top10_percent": value_span(top, 0),
        "significant_everywhere": "yes" if above else "no",
        "top10_significant_everywhere": "yes" if top_above else "no",
    }


def learning_sentence(comparison: pd.DataFrame, learning: Mapping[str, Any]) -> str:
    """What the learning comparison says (markdown), from like-with-like figures: learning
    helps when, at every base, the walkers whose routes are feasible with and without it
    film more with it (paired difference, 95 % interval above 0); the gains are those of the
    feasible routes (mean, best, top-10) and of the feasible share of all walkers; and
    whether the network trained on the best routes beat the control network's mean feasible
    coverage at every base."""
    gains = learning_gains(comparison)
    control = learning_gains(comparison, "control")
    by = comparison.set_index(["learning", "base"])["mean_coverage_feasible"]
    beyond = bool((by.loc["with"] > by.loc["control"]).all())
    verdict = "helps" if gains["significant_everywhere"] == "yes" else "does not help at every base"
    top = (
        "its bootstrap interval is above 0 at every base"
        if gains["top10_significant_everywhere"] == "yes"
        else "its bootstrap interval reaches 0 at some base"
    )
    source = (
        "so the gain beyond it comes from what the network learnt from the best routes"
        if beyond
        else "which matches or beats the learned network at some base: the gain there is not "
        "specific to the best routes"
    )
    return (
        f"Trained on the {learning['train_routes']} best routes of experiment "
        f"*{learning['experiment']}* per base, mixed into the proposal with weight "
        f"{learning['mix']}, on {learning['walkers_per_base']:,} new walkers per base: learning "
        f"**{verdict}** (judged on the walkers whose routes are feasible in both conditions, "
        f"walker by walker). The feasible share of all walkers changes by "
        f"{gains['feasible_points']} points; of the feasible routes, the mean coverage "
        f"changes by {gains['mean_percent']} %, the best route's by {gains['best_percent']} % "
        f"and the top-10 mean by {gains['top10_percent']} % ({top}); the control network "
        f"changes the mean feasible coverage by {control['mean_percent']} %, {source}."
    )


def k_ranking(rules: pd.DataFrame, column: str, model: str | None = "modified") -> str:
    """Neighbour rules ranked by ``column`` of results/sensitivity/neighbour_rules.csv, as
    "8 best, 4 worst" (higher is better). Only experiments of ``model`` count (the K
    experiments share the modified model), the first experiment of each K."""
    rows = rules if model is None else rules[rules["model"] == model]
    rows = rows.drop_duplicates("K").sort_values(column, ascending=False)
    if len(rows) < 2:
        return "(fewer than two rules)"
    return f"{int(rows['K'].iloc[0])} best, {int(rows['K'].iloc[-1])} worst"


def delivery_drones(fleet: pd.DataFrame, bases: pd.DataFrame) -> str:
    """Delivery drone of each base with its destinations, e.g. "B (HPA), F (HIMA, HPS, PRCH)"."""
    where = bases.set_index("base")["destinations"]
    parts = []
    for base, rows in fleet[fleet["role"].str.contains("delivery")].groupby("base", sort=True):
        drones = "/".join(sorted(rows["drone"].astype(str).unique()))
        parts.append(f"{drones} ({str(where.get(base, '')).replace(';', ', ')})")
    return ", ".join(parts)


def linear(fit: Mapping[str, float], parameter: str) -> str:
    """An OLS fit (``intercept``, ``slope``) as "a + b parameter" or "a - b parameter"."""
    sign = "-" if fit["slope"] < 0 else "+"
    return f"{fit['intercept']:.2f} {sign} {abs(fit['slope']):.2f} {parameter}"


def lilliefors_p(p: float) -> str:
    """A Lilliefors p-value: its table is bounded to [0.001, 0.99], so the bounds are shown
    as "<= 0.001" and ">= 0.99"."""
    if p <= 0.001:
        return "<= 0.001"
    if p >= 0.99:
        return ">= 0.99"
    return f"{p:.2g}"


def p_value(p: float) -> str:
    """A p-value to 2 significant digits; those the results tables round to 0 as "< 1e-06"."""
    return "< 1e-06" if p < 1e-6 else f"{p:.2g}"


def our_headlines(
    summary: Mapping[str, Any],
    ranges: pd.DataFrame,
    comparison: pd.DataFrame,
    bases: pd.DataFrame,
    fleet: pd.DataFrame,
    containers: pd.DataFrame,
    pairs: pd.DataFrame,
    regression: pd.DataFrame,
    fits: pd.DataFrame,
    rules: pd.DataFrame,
    experiment: str,
    learning: pd.DataFrame | None = None,
) -> dict[str, str]:
    """Our value of each of :data:`PAPER_HEADLINES` (keyed like it), from the results tables;
    ``comparison`` is :func:`range_comparison`, ``experiment`` the paper's run (pairs,
    regressions and fits are taken from it), ``learning`` results/learning/comparison.csv."""
    shape = summary["shape"]
    ours: dict[str, str] = {"grid": f"{shape['rows']} x {shape['columns']}"}
    mfd = ranges.loc[ranges["drone"] == "B", "MFD_km"]
    ours["mfd"] = f"{mfd.iloc[0]:.2f}" if len(mfd) else "(no drone B)"
    equal = int((comparison["difference_km"].abs() < 0.005).sum())
    ours["ranges"] = (
        ", ".join(f"{v:.2f}" for v in comparison["our_D_km"])
        + f" ({equal} of {len(comparison)} equal to 2 decimals)"
    )
    ours["bases"] = f"{len(bases)}"
    ours["base_locations"] = ", ".join(f"({b.lat:.4f}, {b.lon:.4f})" for b in bases.itertuples())
    ours["delivery"] = delivery_drones(fleet, bases)
    ours["days"] = ", ".join(
        f"{c.supporting_days:.0f} ({str(c.destinations).replace(';', ', ')})"
        for c in containers.itertuples()
    )
    best = pairs.groupby("kind")["CCR"]
    by_kind = {kind: ", ".join(f"{v:.2f}" for v in values) for kind, values in best}
    ours["ccr"] = (
        f"max-CCR pair per base: {by_kind.get('max_ccr', '-')}; "
        f"max-NC pair per base: {by_kind.get('max_nc', '-')}"
    )
    reg = regression[
        (regression["experiment"] == experiment) & (regression["population"] == FEASIBLE)
    ].set_index("parameter")
    ours["regression"] = "feasible routes: " + "; ".join(
        f"{p}: slope {reg.loc[p, 'slope']:.2f} (p {p_value(reg.loc[p, 'slope_p'])}), "
        f"R² {reg.loc[p, 'r2']:.3f}"
        for p in ("alpha", "beta")
        if p in reg.index
    )
    fit = fits[(fits["experiment"] == experiment) & (fits["population"] == FEASIBLE)]
    fit = fit.set_index("parameter")
    if "alpha" in fit.index:
        a = fit.loc["alpha"]
        ours["alpha_fit"] = (
            f"{a['r2_density']:.2f} (Lilliefors p {lilliefors_p(a['lilliefors_p'])}; "
            f"{int(a['n'])} best feasible routes)"
        )
        ours["alpha_variance"] = (
            f"{a['prior_variance']:g} -> {a['fitted_variance']:.2f} fitted, {a['variance']:.2f} "
            f"sample (mean {a['prior_mean']:g} -> {a['fitted_mean']:.2f})"
        )
    if "beta" in fit.index:
        b = fit.loc["beta"]
        ours["beta_fit"] = (
            f"lognormal R² {b['r2_density']:.2f} (Lilliefors p "
            f"{lilliefors_p(b['lilliefors_p'])}); mean {b['mean']:.2f}, "
            f"variance {b['variance']:.2f}"
        )
    ours["k_rule"] = (
        f"feasible routes, by mean distance: {k_ranking(rules, 'mean_distance_feasible_m')}; "
        f"by mean coverage: {k_ranking(rules, 'mean_coverage_feasible')}; "
        f"by feasible share (of all walkers): {k_ranking(rules, 'feasible_share')}"
    )
    if learning is not None and len(learning):
        gains = learning_gains(learning)
        control = learning_gains(learning, "control")
        ours["learning"] = (
            f"with vs without on the same walkers: feasible share (all walkers) "
            f"{gains['feasible_points']} points; feasible routes: mean coverage "
            f"{gains['mean_percent']} %, best route {gains['best_percent']} %, top-10 "
            f"{gains['top10_percent']} %; control network (random routes): mean feasible "
            f"coverage {control['mean_percent']} %"
        )
    return ours


def headline_table(ours: Mapping[str, str]) -> pd.DataFrame:
    """:data:`PAPER_HEADLINES` with our values beside (missing ones shown as "-")."""
    return pd.DataFrame(
        [
            {"quantity": q, "paper": paper, "ours": ours.get(key, "-"), "paper source": where}
            for key, q, paper, where in PAPER_HEADLINES
        ]
    )
