"""The memo's PDF (matplotlib's PdfPages, portrait A4): the memo's markdown-ish text laid out
line by line: ``# `` a title, ``## `` a heading (bold), ``- `` a bullet, ``| `` rows a table
(monospace, its header bold and ruled), a line ending in two spaces a hard line break, any other
lines a paragraph; ``**`` and backticks are dropped. Lines are wrapped at the text width as
measured in the font. The memo fits in at most :data:`MAX_PAGES` pages: when it does not at the
largest body size it is set again smaller, down to the smallest of :data:`BODY_SIZES_PT`, and
then :class:`MemoDoesNotFitError` is raised (no page past the last is written). Fonts are
embedded as TrueType so that a PDF reader extracts the text."""

from __future__ import annotations

import os
import re
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, replace
from functools import lru_cache

import matplotlib
import matplotlib.pyplot as plt
from matplotlib.backends.backend_pdf import PdfPages
from matplotlib.figure import Figure
from matplotlib.font_manager import FontProperties
from matplotlib.lines import Line2D
from matplotlib.textpath import TextToPath

from dronego.files import atomic_path

#: A4 portrait, inches.
A4_PORTRAIT_IN = (8.27, 11.69)
#: Page margin on every side, inches.
MARGIN_IN = 0.7
#: The most pages the memo may take.
MAX_PAGES = 2
#: Body font sizes tried, largest first (points).
BODY_SIZES_PT = (10.0, 9.5, 9.0, 8.5, 8.0, 7.5)
#: A table is set this much smaller than the body (points), down to :data:`MIN_TABLE_PT` when
#: it is too wide for the text width.
TABLE_STEP_PT = 1.0
MIN_TABLE_PT = 6.0
#: Line advance as a multiple of the font size.
LEADING = 1.3
SANS = "DejaVu Sans"
MONO = "DejaVu Sans Mono"


class MemoDoesNotFitError(ValueError):
    """The memo's text does not fit in :data:`MAX_PAGES` pages at the smallest body size (or a
    table of it is wider than the page at :data:`MIN_TABLE_PT`)."""


@dataclass(frozen=True)
class Line:
    """One line of the laid-out memo: its ``text`` in ``family`` (``SANS`` or ``MONO``), bold
    or not, at ``size`` points, ``indent`` points from the left margin; ``before`` points of
    space above it; ``rule``: a horizontal rule (``text`` empty) of ``width`` points;
    ``keep``: keep it on the page of the line after it (a heading)."""

    text: str
    size: float
    family: str = SANS
    bold: bool = False
    indent: float = 0.0
    before: float = 0.0
    rule: bool = False
    width: float = 0.0
    keep: bool = False

    @property
    def advance(self) -> float:
        """The vertical space the line takes (points): its space above and its leading."""
        return self.before + (0.4 * self.size if self.rule else LEADING * self.size)


@lru_cache(maxsize=65536)
def text_width_pt(text: str, family: str, size: float, bold: bool = False) -> float:
    """The width of ``text`` set in ``family`` at ``size`` points (bold or not), in points."""
    prop = FontProperties(family=family, size=size, weight="bold" if bold else "normal")
    width, _, _ = TextToPath().get_text_width_height_descent(text, prop, ismath=False)
    return float(width)


EMPHASIS = re.compile(r"\*(\S[^*]*?)\*")


def plain(text: str) -> str:
    """``text`` without the markdown's ``**``, ``*`` emphasis and backticks."""
    return EMPHASIS.sub(r"\1", text.replace("**", "").replace("`", ""))


UNIT = re.compile(r"^(%|h|km|x|days?)\W*$")


def words(text: str) -> list[str]:
    """``text`` split at spaces, a unit (``%``, ``h``, ``km``, ...) kept with the number before
    it (``80 %``, ``6.66 h``), so that no line starts with a unit."""
    out: list[str] = []
    for word in text.split():
        if out and out[-1][-1:].isdigit() and UNIT.match(word):
            out[-1] = f"{out[-1]} {word}"
        else:
            out.append(word)
    return out


def wrap(
    text: str, width_pt: float, size: float, family: str = SANS, bold: bool = False
) -> list[str]:
    """``text`` broken at spaces into lines no wider than ``width_pt`` points (a word longer
    than the width stands on its own line)."""
    lines: list[str] = []
    current = ""
    for word in words(text):
        candidate = f"{current} {word}" if current else word
        if current and text_width_pt(candidate, family, size, bold) > width_pt:
            lines.append(current)
            current = word
        else:
            current = candidate
    return [*lines, current] if current else lines


def line_kind(line: str) -> str:
    """What a source line starts: ``title``, ``heading``, ``table``, ``bullet``, ``blank`` or
    ``""`` (it goes on the block before it, or starts a paragraph)."""
    for prefix, kind in (("# ", "title"), ("## ", "heading"), ("|", "table"), ("- ", "bullet")):
        if line.startswith(prefix):
            return kind
    return "blank" if not line.strip() else ""


def blocks(text: str) -> Iterator[tuple[str, list[str]]]:
    """The memo's blocks, in order, as (kind, source lines): ``title`` and ``heading`` (their
    text), ``table`` (its rows), ``bullet`` and ``paragraph`` (their lines, each with its
    trailing spaces: two mark a hard break)."""
    kind, lines = "", []
    for line in [*text.splitlines(), ""]:
        starts = line_kind(line)
        if (starts == "" and kind in {"bullet", "paragraph"}) or (starts == kind == "table"):
            lines.append(line)
            continue
        if kind:
            yield kind, lines
        kind, lines = starts or "paragraph", [line]
        if kind in {"title", "heading"}:
            yield kind, [line.lstrip("#").strip()]
            kind = ""
        elif kind == "blank":
            kind = ""


def paragraph_texts(lines: Sequence[str]) -> list[str]:
    """Source ``lines`` joined into the texts between hard breaks (a line ending in two
    spaces)."""
    texts, current = [], []
    for line in lines:
        current.append(line.strip())
        if line.endswith("  "):
            texts.append(" ".join(current))
            current = []
    return [*texts, " ".join(current)] if current else texts


TABLE_RULE = re.compile(r"^\|?\s*:?-{3,}")


def table_cells(rows: Sequence[str]) -> list[list[str]]:
    """The cells of markdown table ``rows`` (header first), the ``|---|`` rule left out."""
    cells = []
    for row in rows:
        if TABLE_RULE.match(row):
            continue
        cells.append([plain(c.strip()) for c in row.strip().strip("|").split("|")])
    return cells


def numeric(cell: str) -> bool:
    """Whether ``cell`` reads as a number or is ``-`` (a right-aligned column)."""
    return cell.strip() == "-" or bool(re.fullmatch(r"[-+]?\d[\d.,]*( ?%)?", cell.strip()))


def table_rows_text(cells: Sequence[Sequence[str]]) -> list[str]:
    """Table ``cells`` (header first) as monospace lines: each column as wide as its widest
    cell, two spaces apart; a column whose body cells all read as numbers aligned right."""
    n = max(len(r) for r in cells)
    cells = [[*r, *[""] * (n - len(r))] for r in cells]
    widths = [max(len(r[j]) for r in cells) for j in range(n)]
    right = [all(numeric(r[j]) or not r[j] for r in cells[1:]) for j in range(n)]
    return [
        "  ".join(
            c.rjust(w) if (ri and flush) else c.ljust(w)
            for c, w, flush in zip(r, widths, right, strict=True)
        ).rstrip()
        for ri, r in enumerate(cells)
    ]


def table_lines(rows: Sequence[str], body_pt: float, width_pt: float) -> list[Line]:
    """A markdown table as lines: its header bold, a rule under it, set at the body size less
    :data:`TABLE_STEP_PT`, smaller where it is wider than ``width_pt`` (points), down to
    :data:`MIN_TABLE_PT`; wider than that: :class:`MemoDoesNotFitError`."""
    texts = table_rows_text(table_cells(rows))
    longest = max(texts, key=len)
    size = body_pt - TABLE_STEP_PT
    while text_width_pt(longest, MONO, size, True) > width_pt and size > MIN_TABLE_PT:
        size = max(MIN_TABLE_PT, size - 0.5)
    wide = text_width_pt(longest, MONO, size, True)
    if wide > width_pt:
        raise MemoDoesNotFitError(
            f"a table of the memo is {len(longest)} characters wide: it does not fit the page "
            f"at {MIN_TABLE_PT:g} pt (first row: {texts[0]!r})"
        )
    head = Line(texts[0], size, MONO, bold=True, before=0.3 * body_pt, keep=True)
    rule = Line("", size, MONO, rule=True, width=wide, keep=True)
    body = [Line(t, size, MONO, keep=k < len(texts) - 2) for k, t in enumerate(texts[1:])]
    return [head, rule, *body]


def block_lines(kind: str, lines: Sequence[str], body_pt: float, width_pt: float) -> list[Line]:
    """The laid-out lines of one block (:func:`blocks`) at body size ``body_pt`` in a text
    width of ``width_pt`` points."""
    if kind == "table":
        return table_lines(lines, body_pt, width_pt)
    if kind in {"title", "heading"}:
        size = body_pt * (1.45 if kind == "title" else 1.15)
        wrapped = wrap(plain(lines[0]), width_pt, size, SANS, True)
        gap = 0.0 if kind == "title" else 0.6 * body_pt
        return [
            Line(t, size, bold=True, before=gap if i == 0 else 0.0, keep=True)
            for i, t in enumerate(wrapped)
        ]
    mark = "• " if kind == "bullet" else ""
    indent = text_width_pt(mark, SANS, body_pt)
    source = [lines[0][2:], *lines[1:]] if mark else list(lines)
    out: list[Line] = []
    for text in paragraph_texts(source):
        for t in wrap(plain(text), width_pt - indent, body_pt):
            out.append(Line(t, body_pt, indent=indent))
    if out:
        out[0] = Line(mark + out[0].text, body_pt, before=0.35 * body_pt)
    return out


def chain_height(lines: Sequence[Line], i: int) -> float:
    """The height (points) of the lines from ``i`` that stay together: ``i``, the lines marked
    ``keep`` after it and the first line not marked ``keep``."""
    need = 0.0
    for line in lines[i:]:
        need += line.advance
        if not line.keep:
            break
    return need


def paginate(lines: Sequence[Line], height_pt: float) -> list[list[Line]]:
    """``lines`` filled into pages of ``height_pt`` points, top to bottom. A line marked
    ``keep`` (a heading, a table's rows but its last) stays on the page of the line after it:
    such a run starts a new page when it does not fit what is left of the page but fits a page;
    a run longer than a page breaks where the page is full. A page's first line loses its space
    above."""
    pages: list[list[Line]] = [[]]
    used = 0.0
    for i, line in enumerate(lines):
        starts_run = i == 0 or not lines[i - 1].keep
        need = chain_height(lines, i) if starts_run else line.advance
        full = used + line.advance > height_pt
        moves = starts_run and need <= height_pt and used + need > height_pt
        if pages[-1] and (full or moves):
            pages.append([])
            used = 0.0
            line = replace(line, before=0.0)
        pages[-1].append(line)
        used += line.advance
    return [p for p in pages if p]


def layout(text: str, body_pt: float, width_pt: float) -> list[Line]:
    """The memo ``text`` as lines at body size ``body_pt`` in a text width of ``width_pt``
    points."""
    return [
        line for kind, lines in blocks(text) for line in block_lines(kind, lines, body_pt, width_pt)
    ]


def fit(text: str, page_in: tuple[float, float] = A4_PORTRAIT_IN) -> tuple[float, list[list[Line]]]:
    """The largest body size of :data:`BODY_SIZES_PT` at which ``text`` fits in
    :data:`MAX_PAGES` pages of ``page_in`` inches, and its pages (:func:`paginate`);
    :class:`MemoDoesNotFitError` when it fits at none."""
    width_pt = 72 * (page_in[0] - 2 * MARGIN_IN)
    height_pt = 72 * (page_in[1] - 2 * MARGIN_IN) - 14
    pages: list[list[Line]] = []
    for size in BODY_SIZES_PT:
        pages = paginate(layout(text, size, width_pt), height_pt)
        if len(pages) <= MAX_PAGES:
            return size, pages
    raise MemoDoesNotFitError(
        f"the memo does not fit in {MAX_PAGES} pages: it takes {len(pages)} at "
        f"{BODY_SIZES_PT[-1]:g} pt, the smallest body size; shorten it"
    )


def draw_page(lines: Sequence[Line], page_in: tuple[float, float], footer: str) -> Figure:
    """A page of laid-out ``lines`` as a figure of ``page_in`` inches, ``footer`` at its foot."""
    fig = plt.figure(figsize=page_in)
    w, h = 72 * page_in[0], 72 * page_in[1]
    left, y = 72 * MARGIN_IN, h - 72 * MARGIN_IN
    for line in lines:
        y -= line.before
        if line.rule:
            y -= 0.2 * line.size
            x = (left + line.indent) / w
            fig.add_artist(
                Line2D([x, x + line.width / w], [y / h, y / h], linewidth=0.5, color="#444444")
            )
            y -= 0.2 * line.size
            continue
        fig.text(
            (left + line.indent) / w,
            y / h,
            line.text,
            fontsize=line.size,
            family=line.family,
            weight="bold" if line.bold else "normal",
            va="top",
            parse_math=False,
        )
        y -= LEADING * line.size
    fig.text(
        left / w, 0.5 * 72 * MARGIN_IN / h, footer, fontsize=7, color="#555555", parse_math=False
    )
    return fig


def write_memo_pdf(
    path: str | os.PathLike[str],
    text: str,
    footer: str = "",
    page_in: tuple[float, float] = A4_PORTRAIT_IN,
) -> int:
    """Write the memo ``text`` (markdown-ish, see the module) as a PDF of at most
    :data:`MAX_PAGES` pages of ``page_in`` inches (default A4 portrait), atomically,
    ``footer`` and the page number at the foot of each page. Returns the number of pages;
    raises :class:`MemoDoesNotFitError` (nothing written) when the text does not fit."""
    _, pages = fit(text, page_in)
    with (
        matplotlib.rc_context({"pdf.fonttype": 42, "font.family": SANS}),
        atomic_path(path) as tmp,
        PdfPages(tmp) as pdf,
    ):
        for i, lines in enumerate(pages, 1):
            label = f"page {i} of {len(pages)}"
            fig = draw_page(lines, page_in, f"{footer} — {label}" if footer else label)
            pdf.savefig(fig)
            plt.close(fig)
    return len(pages)
