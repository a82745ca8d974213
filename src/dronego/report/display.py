"""Display helpers shared by the report notebooks: a results table for display, a computed
sentence, and the span of a column of values."""

from __future__ import annotations

from collections.abc import Sequence

import pandas as pd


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
