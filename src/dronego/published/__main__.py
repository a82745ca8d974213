"""``python -m dronego.published``: the published figures of a run, written where the docs
read them (``make reproduce`` runs it after config/reproduce.yaml).

From ``--results`` (a run's results folder) it writes ``--figures`` (docs/results.json), then
renders ``--doc`` (docs/results.md) and the headline block of ``--readme`` (README.md) from
that file alone. With ``--check`` it writes nothing and exits 1 when a document differs from
what the committed figures make (what tests/test_published.py checks).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from dronego.files import atomic_path
from dronego.published.collect import collect_figures
from dronego.published.render import headline, quoted_block, replace_block, results_markdown


def _write(path: Path, content: str) -> None:
    with atomic_path(path) as tmp:
        Path(tmp).write_text(content)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m dronego.published", description=__doc__)
    parser.add_argument("--results", type=Path, help="the run's results folder")
    parser.add_argument("--run", default="make reproduce", help="the run, as the captions say")
    parser.add_argument("--figures", type=Path, default=Path("docs/results.json"))
    parser.add_argument("--doc", type=Path, default=Path("docs/results.md"))
    parser.add_argument("--readme", type=Path, default=Path("README.md"))
    parser.add_argument("--check", action="store_true", help="compare only, write nothing")
    args = parser.parse_args(argv)
    if args.results is not None and not args.check:
        figures = collect_figures(args.results, args.run)
        _write(args.figures, json.dumps(figures, indent=1) + "\n")
        print(f"{args.figures}: the figures of {args.results}")
    figures = json.loads(args.figures.read_text())
    doc = results_markdown(figures)
    readme = replace_block(args.readme.read_text(), headline(figures))
    if args.check:
        stale = [
            str(path)
            for path, expected, actual in (
                (args.doc, doc, args.doc.read_text() if args.doc.is_file() else ""),
                (args.readme, quoted_block(readme), quoted_block(args.readme.read_text())),
            )
            if expected != actual
        ]
        for path in stale:
            print(f"{path}: differs from what {args.figures} makes (run make reproduce)")
        return 1 if stale else 0
    _write(args.doc, doc)
    _write(args.readme, readme)
    print(f"{args.doc} and the headline of {args.readme}: rendered from {args.figures}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
