"""The paper's reference numbers (its tables and headline results) and the experiment that
repeats its headline run."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

#: The paper's feasible drone plans with their round-trip range D(l) (km), k = 1.3: its table
#: "Feasible drone plan with k arbitrarily set as 1.3" (paper section 4.3), the ten check values
#: of docs/model.md section 3.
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

#: The paper's CCR of its best pair of routes (paper section 5.4; docs/model.md section 8).
PAPER_BEST_CCR = 0.82

#: The paper's headline results, each (key, quantity, the paper's value, where it is stated).
#: Sources: the paper ("Drunk Man" Saves Our Lives: Route Planning by a Biased Random Walk
#: Model), sections as numbered there, and docs/model.md.
PAPER_HEADLINES: tuple[tuple[str, str, str, str], ...] = (
    ("grid", "Field grid (rows x columns of 100 m cells)", "700 x 1900", "paper 3.2"),
    (
        "mfd",
        "Max flight distance of drone B, D(0) (km)",
        "53",
        "paper 4.4; docs/model.md section 3",
    ),
    (
        "ranges",
        "D(l) of the paper's ten plans (km)",
        "36.00, 31.39, 28.44, 27.19, 40.13, 32.72, 23.21, 18.97, 47.06, 35.16",
        "paper 4.3, table 2; docs/model.md section 3",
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
        "paper 4.4; docs/model.md section 5",
    ),
    ("delivery", "Delivery drone per base", "B (HPA), C (HIMA, HPS, PRCH), B (CMC)", "paper 4.4"),
    (
        "days",
        "Supporting days per base",
        "375 (HPA), 375 (HIMA, HPS, PRCH), 1320 (CMC)",
        "paper 4.4, table 3",
    ),
    (
        "ccr",
        "CCR of the best pair of routes",
        f"{PAPER_BEST_CCR}",
        "paper 5.4; docs/model.md section 8",
    ),
    (
        "regression",
        "Coverage regressed on alpha and on beta",
        "no significant relationship",
        "paper 6.1",
    ),
    (
        "alpha_fit",
        "alpha of the best routes: lognormal fit R²",
        "0.89",
        "paper 6.1; docs/model.md section 8",
    ),
    (
        "alpha_variance",
        "alpha variance: prior -> best routes",
        "0.7 -> 0.61 (mean unchanged)",
        "paper 6.1; docs/model.md section 8",
    ),
    (
        "beta_fit",
        "beta of the best routes",
        "not lognormal; mean 0.43, variance 0.29",
        "paper 6.1; docs/model.md section 8",
    ),
    (
        "k_rule",
        "Neighbour rule K = 4, 8, 12 (mean distance and coverage of the feasible routes)",
        "8 best, 4 worst",
        "paper 6.2; docs/model.md section 8",
    ),
    (
        "learning",
        "Experience learning (a recurrent network learns from previous routes)",
        "results 'apparently better' (no figures given)",
        "paper abstract, 5.3.2; docs/model.md section 7",
    ),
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
