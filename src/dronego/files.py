"""Small file helpers: checksums and atomic writes (no half-written outputs)."""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

#: A file path as the library's entry points take it: a string or a path-like object.
StrPath = str | os.PathLike[str]


def sha256_file(path: str | os.PathLike[str], chunk_size: int = 1 << 20) -> str:
    """Return the hex sha256 digest of a file, read in chunks of ``chunk_size`` bytes."""
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        while block := handle.read(chunk_size):
            digest.update(block)
    return digest.hexdigest()


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it to ``path`` only on success.

    If the block raises, the temporary file is removed and ``path`` is left as it
    was, so a failed write never leaves a half-written output behind.
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part", dir=target.parent)
    os.close(fd)
    tmp = Path(tmp_name)
    # Some writers (GDAL drivers) refuse to overwrite an existing empty file.
    tmp.unlink()
    # Keep the extension so that format-guessing writers still work.
    tmp = tmp.with_name(tmp.name[: -len(".part")] + target.suffix)
    try:
        yield tmp
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        raise


def write_json(path: str | os.PathLike[str], data: Any) -> None:
    """Write ``data`` as indented JSON, atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(data, indent=2) + "\n")


def write_geojson(frame: Any, path: str | os.PathLike[str], layer: str | None = None) -> None:
    """Write a GeoDataFrame as GeoJSON atomically, its layer ``name`` being ``layer`` (default:
    the file name without suffix) rather than the temporary file's name."""
    with atomic_path(path) as tmp:
        frame.to_file(tmp, driver="GeoJSON", layer=layer or Path(path).stem)
