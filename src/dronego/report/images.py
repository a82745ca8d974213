"""Figures embedded in the report: compacted PNG or JPEG."""

from __future__ import annotations

import io
import os


def compact_image(
    path: str | os.PathLike[str], max_width: int = 1600, max_bytes: int = 600_000
) -> tuple[bytes, str]:
    """A figure made small enough to embed: scaled down to ``max_width`` pixels, as PNG, or as
    JPEG (on white) when the PNG is larger than ``max_bytes``. Returns (bytes, "png" or "jpeg")."""
    from PIL import Image

    with Image.open(path) as image:
        image.load()
        if image.width > max_width:
            height = round(image.height * max_width / image.width)
            image = image.resize((max_width, height), Image.Resampling.LANCZOS)
        buffer = io.BytesIO()
        image.save(buffer, format="PNG", optimize=True)
        if buffer.tell() <= max_bytes:
            return buffer.getvalue(), "png"
        rgba = image.convert("RGBA")
        flat = Image.new("RGB", rgba.size, "white")
        flat.paste(rgba, mask=rgba.getchannel("A"))
        buffer = io.BytesIO()
        flat.save(buffer, format="JPEG", quality=88, optimize=True)
        return buffer.getvalue(), "jpeg"


def show_image(
    path: str | os.PathLike[str],
    width: int | None = None,
    alt: str | None = None,
    max_width: int = 1600,
    max_bytes: int = 600_000,
):
    """An IPython image of :func:`compact_image`, embedded as base64 in the HTML report, shown
    ``width`` pixels wide (default: its own width, at most the page's); ``alt``: its alternative
    text (default: the file's path)."""
    from IPython.display import Image

    data, fmt = compact_image(path, max_width, max_bytes)
    return Image(data=data, format=fmt, width=width, alt=alt or str(path))
