"""The rendered report: the paper's reference numbers, table and figure helpers for the
notebooks in ``notebooks/``, the offline interactive map, and the rendering of the executed
notebooks into one self-contained HTML file (papermill, then nbconvert)."""

from __future__ import annotations

import base64
import io
import json
import logging
import math
import os
import re
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from dronego.errors import ReportError
from dronego.files import atomic_path
from dronego.sensitivity import FEASIBLE

log = logging.getLogger("dronego.report")

# --------------------------------------------------------------------------- the paper

#: The paper's feasible drone plans with their round-trip range D(l) (km), k = 1.3: its table
#: "Feasible drone plan with k arbitrarily set as 1.3" (paper section 4.3), the ten check values
#: of MODEL.md section 3.
PAPER_RANGES = pd.DataFrame(
    [
        ("CMC", "B", 1, 1, 0, 1, 5.0, 36.00),
        ("CMC", "C", 2, 1, 0, 1, 5.0, 31.39),
        ("HIMA", "C", 2, 2, 0, 1, 7.0, 28.44),
        ("HIMA", "F", 2, 2, 0, 1, 7.0, 27.19),
        ("HPS", "B", 1, 1, 1, 0, 4.0, 40.13),
        ("HPS", "C", 2, 1, 1, 0, 4.0, 32.72),
        ("PRCH", "F", 2, 2, 1, 2, 12.0, 23.21),
        ("PRCH", "C", 2, 2, 1, 2, 12.0, 18.97),
        ("HPA", "B", 1, 1, 0, 0, 2.0, 47.06),
        ("HPA", "C", 2, 1, 0, 0, 2.0, 35.16),
    ],
    columns=["destination", "drone", "bay", "MED1", "MED2", "MED3", "load_lb", "paper_D_km"],
)

#: The paper's CCR of its best pair of routes (paper section 5.4; MODEL.md section 8).
PAPER_BEST_CCR = 0.82

#: The paper's headline results, each (key, quantity, the paper's value, where it is stated).
#: Sources: the paper (../shared/paper/drunk-man-route-planning.tex), sections as numbered there,
#: and ../shared/spec/MODEL.md.
PAPER_HEADLINES: tuple[tuple[str, str, str, str], ...] = (
    ("grid", "Field grid (rows x columns of 100 m cells)", "700 x 1900", "paper 3.2"),
    ("mfd", "Max flight distance of drone B, D(0) (km)", "53", "paper 4.4; MODEL.md 3"),
    (
        "ranges",
        "D(l) of the paper's ten plans (km)",
        "36.00, 31.39, 28.44, 27.19, 40.13, 32.72, 23.21, 18.97, 47.06, 35.16",
        "paper 4.3, table 2; MODEL.md 3",
    ),
    (
        "bases",
        "Number of bases (containers)",
        "3 (k = 1, 2 leave hospitals out of reach)",
        "paper 4.4",
    ),
    (
        "base_locations",
        "Base locations (lat, lon)",
        "(18.3147, -66.8219), (18.298, -66.2065), (18.2698, -65.7574)",
        "paper 4.4; MODEL.md 5",
    ),
    ("delivery", "Delivery drone per base", "B (HPA), C (HIMA, HPS, PRCH), B (CMC)", "paper 4.4"),
    (
        "days",
        "Supporting days per base",
        "375 (HPA), 375 (HIMA, HPS, PRCH), 1320 (CMC)",
        "paper 4.4, table 3",
    ),
    ("ccr", "CCR of the best pair of routes", f"{PAPER_BEST_CCR}", "paper 5.4; MODEL.md 8"),
    (
        "regression",
        "Coverage regressed on alpha and on beta",
        "no significant relationship",
        "paper 6.1",
    ),
    ("alpha_fit", "alpha of the best routes: lognormal fit R²", "0.89", "paper 6.1; MODEL.md 8"),
    (
        "alpha_variance",
        "alpha variance: prior -> best routes",
        "0.7 -> 0.61 (mean unchanged)",
        "paper 6.1; MODEL.md 8",
    ),
    (
        "beta_fit",
        "beta of the best routes",
        "not lognormal; mean 0.43, variance 0.29",
        "paper 6.1; MODEL.md 8",
    ),
    (
        "k_rule",
        "Neighbour rule K = 4, 8, 12 (mean distance and coverage of the feasible routes)",
        "8 best, 4 worst",
        "paper 6.2; MODEL.md 8",
    ),
    (
        "learning",
        "Experience learning (a recurrent network learns from previous routes)",
        "results 'apparently better' (no figures given)",
        "paper abstract, 5.3.2; MODEL.md 7",
    ),
)

#: What the data-sources table shows for a field a provenance record lacks.
NOT_RECORDED = "(not recorded)"

#: The attribution OpenStreetMap data requires wherever it is shown.
OSM_ATTRIBUTION = "© OpenStreetMap contributors, ODbL"

#: The section headings of the report, in order (one markdown heading each in the notebooks).
SECTIONS: tuple[str, ...] = (
    "The field",
    "Drone ranges under load",
    "Cargo-bay packings",
    "Bases",
    "Containers and fleet",
    "Best routes",
    "Best pairs of routes",
    "Fleet route sets and island coverage",
    "Interactive map",
    "Regressions, lognormal fits and neighbour rules",
    "Experience learning: with vs without",
    "The paper's headline numbers and ours",
    "Data sources and licences",
)


def paper_experiment(experiments: Mapping[str, Mapping[str, Any]]) -> str:
    """The experiment that repeats the paper's headline run: the first modified-model
    experiment with K = 8, else the first modified one, else the first."""
    names = list(experiments)
    if not names:
        raise ValueError("no experiments")
    modified = [e for e in names if experiments[e].get("model") == "modified"]
    for name in modified:
        if experiments[name].get("K") == 8:
            return name
    return modified[0] if modified else names[0]


# --------------------------------------------------------------------------- tables


def table(frame: pd.DataFrame, precision: int = 2, caption: str | None = None):
    """A pandas Styler of ``frame`` for display: no index, floats to ``precision`` decimals,
    text columns aligned left."""
    styler = frame.style.hide(axis="index").format(precision=precision, na_rep="")
    text = [c for c in frame.columns if not pd.api.types.is_numeric_dtype(frame[c])]
    if text:
        styler = styler.set_properties(subset=text, **{"text-align": "left"})
        columns = [frame.columns.get_loc(c) for c in text]
        styler = styler.set_table_styles(
            [{"selector": f"th.col{i}", "props": "text-align: left"} for i in columns],
            overwrite=False,
        )
    if caption:
        styler = styler.set_caption(caption)
    return styler


def say(text: str) -> None:
    """Display ``text`` (markdown) in the notebook: a computed sentence of the report."""
    from IPython.display import Markdown, display

    display(Markdown(text))


def value_span(values: Sequence[float] | pd.Series, digits: int = 2) -> str:
    """ "a" when all values round to the same, else "a to b" (min to max), to ``digits``."""
    values = pd.Series(values, dtype=float).dropna()
    if values.empty:
        return "-"
    low, high = f"{values.min():.{digits}f}", f"{values.max():.{digits}f}"
    return low if low == high else f"{low} to {high}"


def field_key_figures(summary: Mapping[str, Any]) -> pd.DataFrame:
    """Key figures of ``results/field/summary.json`` as a (quantity, value) table."""
    shape = summary["shape"]
    rows = [
        ("grid (rows x columns)", f"{shape['rows']} x {shape['columns']}"),
        ("cell size (m)", f"{summary['cell_size_m']:g}"),
        ("land cells", f"{summary['land_cells']:,}"),
        ("land area (km²)", f"{summary['land_area_km2']:,.1f}"),
        ("road cells", f"{summary['road_cells']:,}"),
    ]
    for r in summary.get("road_cells_per_weight", []):
        rows.append(
            (
                f"road cells of weight {r['weight']:.3g} ({', '.join(r['classes'])})",
                f"{r['cells']:,}",
            )
        )
    for r in summary.get("road_classes", []):
        if r["ways"] == 0:
            rows.append(
                (
                    f"road class {r['class']} (weight {r['weight']:.3g})",
                    "absent from the roads input: no cell carries this weight",
                )
            )
    elevation = summary["elevation_m"]
    rows.append(("elevation range (m)", f"{elevation['min']:g} to {elevation['max']:g}"))
    for source, share in summary.get("elevation_source_share", {}).items():
        rows.append((f"land elevation from {source.replace('_', ' ')}", f"{100 * share:.1f} %"))
    agreement = summary.get("contours_vs_dem")
    if agreement and agreement.get("cells"):
        rows.append(
            (
                "contours against the DEM (bias, RMSE, correlation)",
                f"{agreement['bias_m']:+.1f} m, {agreement['rmse_m']:.1f} m, "
                f"{agreement['correlation']:.3f} ({agreement['cells']:,} cells)",
            )
        )
    rows.append(("destinations", ", ".join(d["id"] for d in summary.get("destinations", []))))
    return pd.DataFrame(rows, columns=["quantity", "value"])


def range_comparison(ranges: pd.DataFrame, drones: pd.DataFrame, mdc_factor: float) -> pd.DataFrame:
    """The paper's D(l) table beside ours.

    D(l) depends only on the drone and the load, so our value is taken from ``ranges``
    (results/fleet/ranges.csv) where this run has a destination with that drone and load, and
    is otherwise computed with the same formula (:func:`dronego.fleet.round_trip_km`) from
    ``drones`` (the config's drone table, indexed or with a column ``drone``).
    """
    from dronego.fleet import round_trip_km

    table_ = drones.set_index("drone") if "drone" in drones.columns else drones
    ours = ranges.dropna(subset=["D_km"]).drop_duplicates(["drone", "load_lb"])
    ours = ours.set_index(["drone", "load_lb"])["D_km"]
    out = PAPER_RANGES.copy()
    values, sources = [], []
    for r in out.itertuples():
        key = (r.drone, float(r.load_lb))
        if key in ours.index:
            values.append(float(ours.loc[key]))
            sources.append("ranges.csv")
        else:
            d = table_.loc[r.drone]
            values.append(
                float(
                    round_trip_km(
                        r.load_lb, d["payload_lb"], d["speed_kmh"], d["flight_time_min"], mdc_factor
                    )
                )
            )
            sources.append("formula (load not in this run)")
    out["our_D_km"] = values
    out["difference_km"] = out["our_D_km"].round(2) - out["paper_D_km"]
    out["ours_from"] = sources
    return out


#: The outcomes of a cargo-bay plan (results/fleet/drone_plans.csv column ``outcome``).
PLAN_OUTCOMES = ("placed", "too heavy", "does not fit", "search limit")


def plan_summary(plans: pd.DataFrame) -> pd.DataFrame:
    """Per destination, the (drone, bay) plans of results/fleet/drone_plans.csv counted by
    outcome (placed, too heavy, does not fit the bay, search limit: undecided) with the
    longest-range feasible plan."""
    rows = []
    for destination, group in plans.groupby("destination", sort=False):
        feasible = group[group["feasible"].astype(bool)]
        best = feasible.sort_values("D_km", ascending=False).head(1)
        counts = group["outcome"].value_counts()
        rows.append(
            {
                "destination": destination,
                "plans": len(group),
                **{outcome: int(counts.get(outcome, 0)) for outcome in PLAN_OUTCOMES},
                "best drone": best["drone"].iloc[0] if len(best) else "",
                "best D_km": float(best["D_km"].iloc[0]) if len(best) else np.nan,
                "load_lb": float(group["weight_lb"].iloc[0]),
            }
        )
    return pd.DataFrame(rows)


def reach_sentence(assignment: pd.DataFrame, by_k: pd.DataFrame, range_model: str) -> str:
    """What the bases stage says about reach (markdown), judged with each base's delivery
    drone: the chosen k and what every k tried left out of reach (with the shortfall in km),
    then the destinations reached only with a tight margin."""
    chosen = by_k[by_k["chosen"]].iloc[0]
    tried = "; ".join(
        f"k = {r.k}: "
        + (
            f"{r.n_unreachable} out of reach ({r.shortfalls} km short)"
            if r.n_unreachable
            else "all reached"
        )
        for r in by_k.itertuples()
    )
    text = (
        f"**{int(chosen['k'])} base(s)** ({range_model} reach, each destination judged with "
        f"its base's delivery drone). Tried: {tried}."
    )
    short = assignment[~assignment["status"].astype(str).str.startswith("reachable")]
    if len(short):
        text += (
            " **Not served:** "
            + "; ".join(f"{r.destination} (base {r.base}): {r.status}" for r in short.itertuples())
            + "."
        )
    tight = assignment[assignment["tight"].astype(bool)]
    if len(tight):
        margin = f"margin_{range_model}_km"
        text += (
            " **Tight** (margin under the configured `fleet.tight_margin_km`): "
            + ", ".join(
                f"{r.destination} with drone {r.delivery_drone} ({getattr(r, margin):.2f} km)"
                for r in tight.itertuples()
            )
            + "."
        )
    return text


def items_summary(items: pd.DataFrame) -> pd.DataFrame:
    """Boxes per base and item (drone boxes and medical packages) of
    results/containers/items.csv, one row per base."""
    counts = items.groupby(["base", "kind", "name"]).size().rename("count").reset_index()
    counts["item"] = counts["kind"] + " " + counts["name"].astype(str)
    wide = counts.pivot(index="base", columns="item", values="count").fillna(0).astype(int)
    return wide.reset_index().rename_axis(columns=None)


def pair_comparison(pairs: pd.DataFrame) -> pd.DataFrame:
    """Per base, the max-CCR and the max-NC pair (results/combine/{experiment}/pairs.csv) with
    their NC, A, CCR, reach-normalised coverage and the paper's best CCR beside."""
    columns = ["base", "kind", "walker_a", "walker_b", "NC", "A", "CCR", "reach_normalised"]
    out = pairs[columns].copy()
    out["kind"] = out["kind"].map({"max_ccr": "max CCR", "max_nc": "max NC"}).fillna(out["kind"])
    out["paper_CCR"] = PAPER_BEST_CCR
    return out.sort_values(["base", "kind"]).reset_index(drop=True)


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


# --------------------------------------------------------------------------- data sources


def provenance_table(paths: Sequence[str | os.PathLike[str]]) -> pd.DataFrame:
    """One row per dataset of the retrieve rules' ``provenance.json`` files: role, mode,
    dataset, source, licence, number of files, size (MB) and when it was retrieved.

    Mirror records carry dataset, source and licence per file; download records only at the
    top (if at all): missing values are taken from the record, else shown as "(not recorded)".
    """
    rows = []
    for path in paths:
        record = json.loads(Path(path).read_text())
        files = pd.DataFrame(record.get("files", []) or [{}])
        for column in ("dataset", "source", "licence"):
            fallback = record.get(column) or NOT_RECORDED
            files[column] = files[column].fillna(fallback) if column in files else fallback
        for keys, group in files.groupby(
            ["dataset", "source", "licence"], dropna=False, sort=False
        ):
            dataset, source, licence = keys
            rows.append(
                {
                    "role": record.get("role", ""),
                    "mode": record.get("mode", ""),
                    "dataset": dataset,
                    "source": source,
                    "licence": licence,
                    "files": int(group["path"].notna().sum()) if "path" in group else 0,
                    "MB": group["bytes"].sum() / 1e6 if "bytes" in group else np.nan,
                    "retrieved_at": record.get("retrieved_at", ""),
                }
            )
    return pd.DataFrame(
        rows,
        columns=["role", "mode", "dataset", "source", "licence", "files", "MB", "retrieved_at"],
    )


def manifest_table(path: str | os.PathLike[str]) -> pd.DataFrame:
    """The mirror's MANIFEST.csv summarised: files per (dataset, source, licence)."""
    manifest = pd.read_csv(path)
    return (
        manifest.groupby(["dataset", "source", "licence"], sort=False)
        .agg(roles=("role", lambda r: ", ".join(sorted(set(r)))), files=("path", "count"))
        .reset_index()
    )


# --------------------------------------------------------------------------- images


def compact_image(
    path: str | os.PathLike[str], max_width: int = 1600, max_bytes: int = 600_000
) -> tuple[bytes, str]:
    """A figure made small enough to embed: scaled down to ``max_width`` pixels, as PNG, or as
    JPEG (on white) when the PNG is larger than ``max_bytes``. Returns (bytes, "png" or "jpeg")."""
    from PIL import Image

    with Image.open(path) as image:
        image.load()
        if image.width > max_width:
            height = round(image.height * max_width / image.width)
            image = image.resize((max_width, height), Image.Resampling.LANCZOS)
        buffer = io.BytesIO()
        image.save(buffer, format="PNG", optimize=True)
        if buffer.tell() <= max_bytes:
            return buffer.getvalue(), "png"
        rgba = image.convert("RGBA")
        flat = Image.new("RGB", rgba.size, "white")
        flat.paste(rgba, mask=rgba.getchannel("A"))
        buffer = io.BytesIO()
        flat.save(buffer, format="JPEG", quality=88, optimize=True)
        return buffer.getvalue(), "jpeg"


def show_image(
    path: str | os.PathLike[str],
    width: int | None = None,
    alt: str | None = None,
    max_width: int = 1600,
    max_bytes: int = 600_000,
):
    """An IPython image of :func:`compact_image`, embedded as base64 in the HTML report, shown
    ``width`` pixels wide (default: its own width, at most the page's); ``alt``: its alternative
    text (default: the file's path)."""
    from IPython.display import Image

    data, fmt = compact_image(path, max_width, max_bytes)
    return Image(data=data, format=fmt, width=width, alt=alt or str(path))


# --------------------------------------------------------------------------- interactive map

#: Line styles of the chosen routes' roles in the interactive map: (label, dash, width, shown).
ROUTE_ROLES = {
    "fleet": ("fleet routes", "solid", 2.5, True),
    "max_nc_pair": ("max-NC pair", "dot", 2.0, "legendonly"),
    "max_ccr_pair": ("max-CCR pair", "dash", 2.0, "legendonly"),
}
#: One colour per base (base 1 first), as in the matplotlib figures (tab10).
BASE_COLOURS = (
    "#1f77b4",
    "#ff7f0e",
    "#2ca02c",
    "#d62728",
    "#9467bd",
    "#8c564b",
    "#e377c2",
    "#7f7f7f",
    "#bcbd22",
    "#17becf",
)


def base_colour(base: int) -> str:
    """The colour of base ``base`` (1-based)."""
    return BASE_COLOURS[(int(base) - 1) % len(BASE_COLOURS)]


def field_background(field, max_width: int = 2000, quality: int = 85) -> tuple[bytes, tuple]:
    """The field (hillshade on land, roads coloured by importance, sea) warped to EPSG:4326,
    at most ``max_width`` pixels wide, as JPEG. Returns (jpeg bytes, (west, south, east, north)
    in degrees)."""
    from matplotlib.colors import to_rgb
    from PIL import Image
    from rasterio.crs import CRS
    from rasterio.warp import Resampling, calculate_default_transform, reproject

    from dronego.plots import ROAD_CMAP, SEA_COLOUR, shaded_relief

    grid = field.grid
    rgba = shaded_relief(field)
    roads = field.importance > 0
    colours = ROAD_CMAP((np.clip(field.importance, 0.9, 2.1) - 0.9) / 1.2)
    rgba[roads] = colours[roads]
    source = np.moveaxis((rgba[..., :3] * 255).round().astype(np.uint8), -1, 0)
    src_crs = CRS.from_user_input(grid.crs)
    transform, width, height = calculate_default_transform(
        src_crs, "EPSG:4326", grid.width, grid.height, *grid.bounds
    )
    if width > max_width:
        scale = width / max_width
        transform, width, height = calculate_default_transform(
            src_crs,
            "EPSG:4326",
            grid.width,
            grid.height,
            *grid.bounds,
            resolution=(transform.a * scale, -transform.e * scale),
        )
    warped = np.zeros((3, height, width), np.uint8)
    covered = np.zeros((height, width), np.uint8)
    for band in range(3):
        reproject(
            source[band],
            warped[band],
            src_transform=grid.transform,
            src_crs=src_crs,
            dst_transform=transform,
            dst_crs="EPSG:4326",
            resampling=Resampling.nearest,
        )
    reproject(
        np.ones(grid.shape, np.uint8),
        covered,
        src_transform=grid.transform,
        src_crs=src_crs,
        dst_transform=transform,
        dst_crs="EPSG:4326",
        resampling=Resampling.nearest,
    )
    sea = (np.array(to_rgb(SEA_COLOUR)) * 255).round().astype(np.uint8)
    warped[:, covered == 0] = sea[:, None]
    buffer = io.BytesIO()
    Image.fromarray(np.moveaxis(warped, 0, -1)).save(buffer, format="JPEG", quality=quality)
    west, north = transform.c, transform.f
    east, south = west + width * transform.a, north + height * transform.e
    return buffer.getvalue(), (west, south, east, north)


def _route_traces(routes, experiment: str) -> list[dict[str, Any]]:
    """Plotly scatter traces (as dicts) of one experiment's chosen routes: one trace per route,
    grouped in the legend by (base, role)."""
    traces = []
    seen: set[tuple[int, str]] = set()
    order = {role: i for i, role in enumerate(ROUTE_ROLES)}
    table_ = routes.assign(_order=routes["role"].map(order).fillna(len(order)))
    for r in table_.sort_values(["base", "_order"]).itertuples():
        label, dash, width, shown = ROUTE_ROLES.get(r.role, (str(r.role), "solid", 1.5, True))
        group = (int(r.base), str(r.role))
        coords = np.round(np.asarray(r.geometry.coords), 5)
        detail = f"route {int(r.order)} of the fleet set" if r.role == "fleet" else label
        traces.append(
            {
                "type": "scatter",
                "mode": "lines",
                "x": coords[:, 0].tolist(),
                "y": coords[:, 1].tolist(),
                "line": {"color": base_colour(r.base), "dash": dash, "width": width},
                "name": f"base {int(r.base)}: {label}",
                "legendgroup": f"{experiment}/{group[0]}/{group[1]}",
                "showlegend": group not in seen,
                "visible": shown,
                "hovertemplate": (
                    f"experiment {experiment}<br>base {int(r.base)}, {detail}<br>"
                    f"walker {int(r.walker)}, coverage {r.coverage:.1f}<extra></extra>"
                ),
            }
        )
        seen.add(group)
    return traces


def interactive_map(
    field,
    bases,
    destinations,
    routes: Mapping[str, Any],
    title: str = "Bases, destinations and chosen routes",
    height: int | None = None,
):
    """Plotly figure (lon/lat axes) of the bases, destinations and chosen routes over the field,
    self-contained (no map tiles): the field as a background image, each route a line with a
    hover label, a menu to pick the experiment and legend entries to toggle each base's routes.

    ``bases``/``destinations``: the layers of results/bases/bases.gpkg (EPSG:4326); ``routes``:
    experiment -> results/combine/{experiment}/chosen_routes.geojson as a GeoDataFrame;
    ``height``: pixels (default: from the field's aspect, 400 to 800).
    """
    import plotly.graph_objects as go

    image, (west, south, east, north) = field_background(field)
    fig = go.Figure()
    fig.add_layout_image(
        source="data:image/jpeg;base64," + base64.b64encode(image).decode("ascii"),
        xref="x",
        yref="y",
        x=west,
        y=north,
        sizex=east - west,
        sizey=north - south,
        sizing="stretch",
        layer="below",
    )
    experiments = list(routes)
    per_experiment = {e: _route_traces(routes[e].to_crs("EPSG:4326"), e) for e in experiments}
    shown = {e: [t["visible"] for t in per_experiment[e]] for e in experiments}
    for experiment in experiments:
        for trace in per_experiment[experiment]:
            if experiment != experiments[0]:
                trace["visible"] = False
            fig.add_trace(trace)
    fig.add_trace(
        go.Scatter(
            x=destinations.geometry.x,
            y=destinations.geometry.y,
            mode="markers+text",
            marker={
                "symbol": "star",
                "size": 16,
                "color": "#1d4ed8",
                "line": {"color": "white", "width": 1},
            },
            text=destinations["id"],
            textposition="top right",
            name="destinations",
            visible=True,
            hovertext=[
                f"<b>{d['id']}</b> {d['name']}<br>demand per day: MED1 {d['MED1']}, MED2 "
                f"{d['MED2']}, MED3 {d['MED3']}<br>base {d['base']}, {d['distance_km']:.1f} km"
                f"<br>{d['status']}"
                for _, d in destinations.iterrows()
            ],
            hoverinfo="text",
        )
    )
    fig.add_trace(
        go.Scatter(
            x=bases.geometry.x,
            y=bases.geometry.y,
            mode="markers+text",
            marker={
                "symbol": "square",
                "size": 14,
                "color": [base_colour(b) for b in bases["base"]],
                "line": {"color": "black", "width": 1.5},
            },
            text=[f"base {b}" for b in bases["base"]],
            textposition="bottom right",
            name="bases",
            visible=True,
            hovertext=[
                f"<b>base {b['base']}</b> ({b['lat']:.4f}, {b['lon']:.4f})<br>destinations: "
                f"{str(b['destinations']).replace(';', ', ')}<br>reach margins (round trip): "
                f"{str(b['margins_round_trip_km']).replace(';', ', ')} km"
                for _, b in bases.iterrows()
            ],
            hoverinfo="text",
        )
    )
    fixed = 2  # destinations and bases, always shown
    buttons = []
    for experiment in experiments:
        visible: list[Any] = []
        for other in experiments:
            visible += shown[other] if other == experiment else [False] * len(shown[other])
        buttons.append(
            {
                "label": experiment,
                "method": "update",
                "args": [{"visible": visible + [True] * fixed}],
            }
        )
    lat0 = math.radians((south + north) / 2)
    if height is None:
        aspect = (north - south) / ((east - west) * math.cos(lat0))
        height = int(min(800, max(400, 1000 * aspect + 120)))
    fig.update_layout(
        title={"text": title, "x": 0.01},
        height=height,
        margin={"l": 50, "r": 10, "t": 60, "b": 40},
        xaxis={"title": "longitude", "range": [west, east], "showgrid": False, "zeroline": False},
        yaxis={
            "title": "latitude",
            "range": [south, north],
            "scaleanchor": "x",
            "scaleratio": 1 / math.cos(lat0),
            "showgrid": False,
            "zeroline": False,
        },
        legend={"groupclick": "togglegroup", "bgcolor": "rgba(255,255,255,0.8)"},
        updatemenus=[
            {
                "buttons": buttons,
                "direction": "down",
                "x": 0.01,
                "xanchor": "left",
                "y": 1.0,
                "yanchor": "top",
                "showactive": True,
                "bgcolor": "white",
            }
        ]
        if len(buttons) > 1
        else [],
        plot_bgcolor="#cfe3f0",
        annotations=[
            {
                "text": f"Roads and coastline {OSM_ATTRIBUTION}; elevation NASA/USGS",
                "xref": "paper",
                "yref": "paper",
                "x": 1,
                "y": 0,
                "xanchor": "right",
                "yanchor": "bottom",
                "showarrow": False,
                "font": {"size": 10},
                "bgcolor": "rgba(255,255,255,0.7)",
            }
        ],
    )
    return fig


def figure_html(fig) -> str:
    """HTML of a plotly figure with plotly.js inlined (no CDN): it renders offline, in the
    notebook and in the nbconvert HTML (as a text/html output)."""
    return fig.to_html(
        include_plotlyjs=True,
        full_html=False,
        config={"displaylogo": False, "responsive": True, "scrollZoom": True},
    )


# --------------------------------------------------------------------------- rendering

#: nbconvert template: JupyterLab's, without the scripts it would fetch from CDNs (require.js,
#: MathJax, mermaid), so that the report is self-contained and opens offline.
TEMPLATE = """{%- extends 'index.html.j2' -%}
{%- block html_head_js_requirejs -%}{%- endblock html_head_js_requirejs -%}
{%- block html_head_js_mathjax -%}{%- endblock html_head_js_mathjax -%}
{%- block html_head_js_mermaidjs -%}{%- endblock html_head_js_mermaidjs -%}
{%- macro image(output, mime, kind) -%}
<div class="jp-RenderedImage jp-OutputArea-output">
<img src="data:{{ mime }};base64,{{ output.data[mime] | escape_html }}"
{%- set width = output | get_metadata('width', mime) -%}
{%- if width is not none %} width="{{ width | escape_html }}"{%- endif %}
 alt="{{ ((output | get_metadata('alt', mime)) or kind) | escape_html }}">
</div>
{%- endmacro -%}
{%- block data_png scoped -%}{{ image(output, 'image/png', 'figure') }}{%- endblock data_png -%}
{%- block data_jpg scoped -%}{{ image(output, 'image/jpeg', 'figure') }}{%- endblock data_jpg -%}
{%- block extra_css -%}
<style type="text/css">
body { max-width: 1500px; margin: 0 auto; }
.jp-RenderedHTMLCommon table { font-size: 12px; }
.jp-OutputArea-output { overflow-x: auto; }
.jp-OutputArea-output img { max-width: 100%; height: auto; }
</style>
{%- endblock extra_css -%}
"""

_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")


def _interpreter_kernel_manager():
    """A jupyter_client KernelManager class whose kernel is ipykernel on this interpreter
    (``sys.executable``), whatever kernel specs are installed (user, system, JUPYTER_PATH)."""
    import zmq
    from ipykernel.kernelspec import RESOURCES, get_kernel_dict
    from jupyter_client import KernelManager
    from jupyter_client.kernelspec import KernelSpec
    from traitlets import default

    class InterpreterKernelManager(KernelManager):
        """Runs ``sys.executable -m ipykernel_launcher`` for any kernel name, its local sockets
        encrypted with CurveZMQ where pyzmq supports it."""

        @default("transport_encryption")
        def _encryption(self) -> str:
            return "auto" if zmq.has("curve") else "disabled"

        @property
        def kernel_spec(self) -> KernelSpec:
            if self._kernel_spec is None:
                self._kernel_spec = KernelSpec(resource_dir=RESOURCES, **get_kernel_dict())
            return self._kernel_spec

    return InterpreterKernelManager


def execute_notebook(
    notebook: str | os.PathLike[str],
    output: str | os.PathLike[str],
    parameters: Mapping[str, Any],
    kernel_name: str = "python3",
    cwd: str | os.PathLike[str] | None = None,
    timeout_s: float | None = None,
):
    """Execute ``notebook`` with papermill into ``output`` (written atomically) and return it.

    Only the ``parameters`` its cell tagged ``parameters`` declares are passed. The kernel is
    ipykernel on this interpreter, recorded as ``kernel_name``; ``cwd`` is its working directory.
    A failing cell raises :class:`ReportError` naming the notebook, the cell and the error.
    """
    import papermill
    from papermill.exceptions import PapermillExecutionError

    name = Path(notebook).name
    declared = papermill.inspect_notebook(str(notebook))
    passed = {k: v for k, v in parameters.items() if k in declared}
    start = time.perf_counter()
    try:
        with atomic_path(output) as tmp:
            nb = papermill.execute_notebook(
                str(notebook),
                str(tmp),
                parameters=passed,
                kernel_name=kernel_name,
                cwd=None if cwd is None else str(cwd),
                progress_bar=False,
                execution_timeout=timeout_s,
                kernel_manager_class=_interpreter_kernel_manager(),
            )
    except PapermillExecutionError as error:
        trace = _ANSI.sub("", "\n".join(error.traceback))
        raise ReportError(
            f"notebook {name} failed at In [{error.exec_count}]: {error.ename}: "
            f"{_ANSI.sub('', str(error.evalue))}\n{trace}"
        ) from error
    log.info("executed %s in %.1f s", name, time.perf_counter() - start)
    return nb


def merge_notebooks(notebooks: Sequence[Any], title: str, intro: str = ""):
    """One notebook of ``notebooks`` (executed NotebookNodes) in order, after a title cell
    (``title``, ``intro`` and a table of contents of the level-1 and level-2 headings); code
    cells without outputs (parameters, imports) are left out."""
    import nbformat

    cells = []
    contents = []
    for i, nb in enumerate(notebooks):
        for j, cell in enumerate(nb.cells):
            if cell.cell_type == "code" and not cell.get("outputs"):
                continue
            cell = nbformat.from_dict(dict(cell))
            cell["id"] = f"nb{i + 1}-cell{j + 1}"
            cells.append(cell)
            if cell.cell_type == "markdown":
                for line in cell.source.splitlines():
                    match = re.match(r"^(#{1,2})\s+(.+?)\s*$", line)
                    if match:
                        contents.append((len(match.group(1)), match.group(2)))
    toc = "\n".join(
        f"{'  ' * (level - 1)}- [{text}](#{text.replace(' ', '-')})" for level, text in contents
    )
    head = nbformat.v4.new_markdown_cell(
        f"# {title}\n\n{intro}\n\n**Contents**\n\n{toc}\n", id="report-title"
    )
    merged = nbformat.v4.new_notebook(cells=[head, *cells])
    if notebooks:
        merged.metadata = nbformat.from_dict(dict(notebooks[0].metadata))
        merged.metadata.pop("papermill", None)
    merged.metadata["title"] = title
    return merged


def export_html(nb) -> str:
    """One self-contained HTML page of ``nb`` (nbconvert, lab template without CDN scripts):
    code cells' input and prompts left out, images embedded as base64."""
    from jinja2 import DictLoader
    from nbconvert import HTMLExporter

    exporter = HTMLExporter(
        template_name="lab",
        extra_loaders=[DictLoader({"dronego_report.html.j2": TEMPLATE})],
        template_file="dronego_report.html.j2",
        exclude_input=True,
        exclude_input_prompt=True,
        exclude_output_prompt=True,
        embed_images=True,
    )
    body, _ = exporter.from_notebook_node(nb)
    return body


def render_notebooks(
    notebooks: Sequence[str | os.PathLike[str]],
    parameters: Mapping[str, Any],
    html_path: str | os.PathLike[str],
    executed_dir: str | os.PathLike[str] | None = None,
    kernel_name: str = "python3",
    cwd: str | os.PathLike[str] | None = None,
    title: str = "DroneGo report",
    intro: str = "",
    timeout_s: float | None = None,
) -> Path:
    """Execute each notebook with papermill (:func:`execute_notebook`; the executed copies go
    to ``executed_dir``, default the folder of ``html_path``, under their own names), merge them
    and write one self-contained HTML report to ``html_path`` (atomically).

    A failing notebook raises :class:`ReportError` naming it; no report is left at
    ``html_path`` then (an older one is removed first).
    """
    html_path = Path(html_path)
    folder = Path(executed_dir) if executed_dir is not None else html_path.parent
    for nb in notebooks:
        if (folder / Path(nb).name).resolve() == Path(nb).resolve():
            raise ValueError(f"executing {nb} into {folder} would overwrite it")
    html_path.unlink(missing_ok=True)
    executed = [
        execute_notebook(nb, folder / Path(nb).name, parameters, kernel_name, cwd, timeout_s)
        for nb in notebooks
    ]
    html = export_html(merge_notebooks(executed, title, intro))
    with atomic_path(html_path) as tmp:
        tmp.write_text(html, encoding="utf-8")
    log.info("wrote %s (%.1f MB)", html_path, html_path.stat().st_size / 1e6)
    return html_path
