"""The briefing PDF (matplotlib's PdfPages, landscape A4): page 1 a figure (the map), then the
tables, each under its heading, split over as many pages as they need; the first table (the
sorties) starts page 2. Fonts are embedded as TrueType so that a PDF reader extracts the
text."""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass

import matplotlib
import matplotlib.pyplot as plt
import pandas as pd
from matplotlib.backends.backend_pdf import PdfPages

from dronego.files import atomic_path

#: A4 landscape, inches.
A4_LANDSCAPE_IN = (11.69, 8.27)
#: Table rows (heading and column names included) that fit one page.
ROWS_PER_PAGE = 30


@dataclass(frozen=True)
class Section:
    """A table of the briefing: its heading, the table (strings), a note under it, and
    whether it starts a new page (``new_page``)."""

    heading: str
    table: pd.DataFrame
    note: str = ""
    new_page: bool = False


def layout(sections: Sequence[Section], rows_per_page: int = ROWS_PER_PAGE) -> list[list[tuple]]:
    """The table pages: each a list of (heading, rows of the table, note) blocks, filled top
    to bottom; a block takes its rows (an empty table: one, "none") plus 3 (heading, column
    names, gap) and 1 for its note.
    A section starts on the page of the one before when it fits there whole and is not
    marked ``new_page``; otherwise on a new page, and when it is longer than a page it starts
    where at least two of its rows fit and goes on over the next pages ("(continued)"). An
    empty table is a block too."""
    pages: list[list[tuple]] = [[]]
    used = 0
    for section in sections:
        rows = section.table
        start, first = 0, True
        if section.new_page and pages[-1]:
            pages.append([])
            used = 0
        while first or start < len(rows):
            room = rows_per_page - used - 3
            left = len(rows) - start
            if pages[-1] and room < left and (left <= rows_per_page - 3 or room < 2):
                pages.append([])
                used, room = 0, rows_per_page - 3
            chunk = rows.iloc[start : start + room]
            last = start + len(chunk) >= len(rows)
            note = section.note if last else ""
            heading = section.heading if first else f"{section.heading} (continued)"
            pages[-1].append((heading, chunk, note))
            used += max(len(chunk), 1) + 3 + (1 if note else 0)
            start, first = start + len(chunk), False
    return [p for p in pages if p]


def table_page(blocks: Sequence[tuple], page_in: tuple[float, float], footer: str = ""):
    """A page of table ``blocks`` (:func:`layout`) as a figure of ``page_in`` inches."""
    fig = plt.figure(figsize=page_in)
    top, bottom = 0.95, 0.06
    step = (top - bottom) / ROWS_PER_PAGE
    y = top
    for heading, chunk, note in blocks:
        fig.text(0.05, y, heading, fontsize=12, weight="bold", va="top")
        y -= step
        height = step * (max(len(chunk), 1) + 1)
        if len(chunk.columns):
            ax = fig.add_axes((0.05, y - height, 0.9, height))
            ax.axis("off")
            cells = chunk.to_numpy().tolist() or [["none"] + [""] * (len(chunk.columns) - 1)]
            table = ax.table(
                cellText=cells,
                colLabels=list(chunk.columns),
                bbox=(0, 0, 1, 1),
                cellLoc="left",
                colLoc="left",
            )
            table.auto_set_font_size(False)
            table.set_fontsize(9)
            table.auto_set_column_width(list(range(len(chunk.columns))))
            for (r, _), cell in table.get_celld().items():
                cell.set_linewidth(0.4)
                if r == 0:
                    cell.set_text_props(weight="bold")
                    cell.set_facecolor("#e5e7eb")
        y -= height + step
        if note:
            fig.text(0.05, y + 0.6 * step, note, fontsize=8, va="top", style="italic")
            y -= step
    if footer:
        fig.text(0.05, 0.02, footer, fontsize=8, color="#444444")
    return fig


def write_briefing_pdf(
    path: str | os.PathLike[str],
    first_page,
    sections: Sequence[Section],
    footer: str = "",
    page_in: tuple[float, float] = A4_LANDSCAPE_IN,
) -> int:
    """Write the briefing atomically: the figure ``first_page`` (made at ``page_in``), then
    the ``sections`` laid out by :func:`layout`, ``footer`` at the foot of every table page.
    Returns the number of pages."""
    pages = layout(sections)
    with (
        matplotlib.rc_context({"pdf.fonttype": 42, "font.family": "DejaVu Sans"}),
        atomic_path(path) as tmp,
        PdfPages(tmp) as pdf,
    ):
        pdf.savefig(first_page)
        plt.close(first_page)
        for i, blocks in enumerate(pages, 2):
            fig = table_page(blocks, page_in, f"{footer} — page {i}" if footer else f"page {i}")
            pdf.savefig(fig)
            plt.close(fig)
    return 1 + len(pages)
