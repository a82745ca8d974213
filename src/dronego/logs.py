"""Logging set-up for workflow scripts: to the rule's log file and to stderr."""

from __future__ import annotations

import logging
import os
import sys
from types import TracebackType


def setup_logging(path: str | os.PathLike[str] | None = None, level: int = logging.INFO) -> None:
    """Log to ``path`` (if given) and stderr; uncaught exceptions are logged before exiting."""
    handlers: list[logging.Handler] = [logging.StreamHandler(sys.stderr)]
    if path:
        os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
        handlers.append(logging.FileHandler(path, mode="w"))
    logging.basicConfig(
        level=level,
        format="%(asctime)s %(levelname)s %(name)s: %(message)s",
        handlers=handlers,
        force=True,
    )

    def log_uncaught(kind: type[BaseException], value: BaseException, tb: TracebackType | None):
        logging.getLogger("dronego").critical(
            "%s: %s", kind.__name__, value, exc_info=(kind, value, tb)
        )

    sys.excepthook = log_uncaught
