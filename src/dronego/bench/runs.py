"""A finished run's files for the benchmarks: its config, the files a benchmark needs, where
it writes."""

from __future__ import annotations

from pathlib import Path


def run_config(results: Path, config: Path | None, root: Path) -> dict:
    """The config of the run in ``results``: ``config`` when given, else the run's snapshot
    (``<results>/report/config.yaml``) when present, else ``<root>/config/config.yaml``."""
    import yaml

    if config is None:
        snapshot = results / "report" / "config.yaml"
        config = snapshot if snapshot.is_file() else root / "config" / "config.yaml"
    return yaml.safe_load(config.read_text())


def needed_files(paths: dict[str, Path], what: str) -> None:
    """Exit naming the files of ``paths`` that are missing."""
    missing = [f"{name} ({path})" for name, path in paths.items() if not path.is_file()]
    if missing:
        raise SystemExit(f"{what}: run `make run` first; missing " + ", ".join(missing))


def out_folder(out: Path | None):
    """``out`` (created) or a temporary folder removed afterwards, as a context manager."""
    import contextlib
    import tempfile

    if out is None:
        return tempfile.TemporaryDirectory(prefix="dronego-bench-")
    out.mkdir(parents=True, exist_ok=True)
    return contextlib.nullcontext(str(out))
