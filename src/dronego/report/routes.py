"""Tables of the report's notebook 02_routes: the best route pairs per base beside the
paper's best CCR."""

from __future__ import annotations

import pandas as pd

from dronego.report.paper import PAPER_BEST_CCR


def pair_comparison(pairs: pd.DataFrame) -> pd.DataFrame:
    """Per base, the max-CCR and the max-NC pair (results/combine/{experiment}/pairs.csv) with
    their NC, A, CCR, reach-normalised coverage and the paper's best CCR beside."""
    columns = ["base", "kind", "walker_a", "walker_b", "NC", "A", "CCR", "reach_normalised"]
    out = pairs[columns].copy()
    out["kind"] = out["kind"].map({"max_ccr": "max CCR", "max_nc": "max NC"}).fillna(out["kind"])
    out["paper_CCR"] = PAPER_BEST_CCR
    return out.sort_values(["base", "kind"]).reset_index(drop=True)
