"""The memo to HELP, Inc.'s CEO with explicit paths (:func:`run_memo`, rule write_memo): the
result tables read (:func:`read_tables`), the text composed
(:func:`dronego.memo.compose.compose_memo`) and written as markdown and as a PDF of at most two
pages (:func:`dronego.memo.pdf.write_memo_pdf`), both atomically."""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass

import pandas as pd

from dronego.data.no_fly import read_no_fly
from dronego.files import StrPath, atomic_path
from dronego.memo.compose import compose_memo
from dronego.memo.pdf import write_memo_pdf
from dronego.memo.tables import MemoParams, MemoTables, missing

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class MemoInputs:
    """What the memo reads: results/tradeoffs/container_mix.csv, recommendation.csv and
    bases_k.csv; results/bases/bases.csv and base_destinations.csv (``assignment``);
    results/containers/containers.csv; results/fleet/fleet.csv; results/delivery/summary.csv
    and schedule.csv; results/campaign/summary.csv; and the no-fly zones file in force
    (``no_fly``: none, or one GeoJSON/GPKG of polygons)."""

    container_mix: StrPath
    recommendation: StrPath
    bases_k: StrPath
    bases: StrPath
    assignment: StrPath
    containers: StrPath
    fleet: StrPath
    delivery_summary: StrPath
    delivery_schedule: StrPath
    campaign_summary: StrPath
    no_fly: Sequence[StrPath] = ()


def read_csv(path: StrPath) -> pd.DataFrame:
    """A results CSV; only empty cells are missing (a destination named ``NA`` stays one)."""
    return pd.read_csv(path, keep_default_na=False, na_values=[""])


def no_fly_labels(paths: Sequence[StrPath]) -> tuple[str, ...]:
    """The labels of the no-fly polygons in force, one per polygon
    (:func:`dronego.data.no_fly.read_no_fly`) of each of ``paths`` (none: empty)."""
    return tuple(str(z) for path in paths for z in read_no_fly(path)["zone"])


def read_tables(inputs: MemoInputs) -> MemoTables:
    """The memo's tables, read from ``inputs``."""
    return MemoTables(
        container_mix=read_csv(inputs.container_mix),
        recommendation=read_csv(inputs.recommendation),
        bases_k=read_csv(inputs.bases_k),
        bases=read_csv(inputs.bases),
        assignment=read_csv(inputs.assignment),
        containers=read_csv(inputs.containers),
        fleet=read_csv(inputs.fleet),
        delivery_summary=read_csv(inputs.delivery_summary),
        delivery_schedule=read_csv(inputs.delivery_schedule),
        campaign_summary=read_csv(inputs.campaign_summary),
        no_fly=no_fly_labels(inputs.no_fly),
    )


def check_fill(tables: MemoTables, params: MemoParams) -> list[str]:
    """The bases whose container (containers.csv) does not hold the supporting days of the fill
    in force (recommendation.csv: ``paper_supporting_days`` with ``fill: paper``,
    ``supporting_days`` with ``recommended``), each logged as a warning: the memo states the
    containers as packed, beside a recommendation made for another packing."""
    column = "supporting_days" if params.fill == "recommended" else "paper_supporting_days"
    rec = tables.recommendation.set_index("base")
    found = []
    for _, c in tables.containers.iterrows():
        base = int(c["base"])
        if base not in rec.index or missing(rec.at[base, column]):
            continue
        if float(rec.at[base, column]) != float(c["supporting_days"]):
            found.append(
                f"base {base}: the container holds {float(c['supporting_days']):g} days of stock, "
                f"the {params.fill} fill of recommendation.csv {float(rec.at[base, column]):g}"
            )
    for text in found:
        log.warning("memo: %s", text)
    return found


def run_memo(inputs: MemoInputs, params: MemoParams, md_path: StrPath, pdf_path: StrPath) -> int:
    """Write the memo to HELP, Inc.'s CEO from the results ``inputs`` and the run's
    ``params``: its markdown to ``md_path`` and its PDF (A4 portrait, at most two pages) to
    ``pdf_path``, each atomically. The PDF is laid out first: a memo that does not fit two
    pages raises :class:`dronego.memo.pdf.MemoDoesNotFitError` and writes neither file.
    Returns the PDF's number of pages."""
    tables = read_tables(inputs)
    check_fill(tables, params)
    text = compose_memo(tables, params)
    pages = write_memo_pdf(
        pdf_path, text, footer=f"DroneGo memo to the CEO, HELP, Inc. — run {params.name}"
    )
    with atomic_path(md_path) as tmp:
        tmp.write_text(text)
    log.info("memo: %d characters, %d page(s): %s and %s", len(text), pages, md_path, pdf_path)
    return pages
