"""Render figures to PNG (for embedding) and SVG (for papers), files written atomically."""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path

from gvfit.report.atomic import atomic_write_bytes

DPI = 110


@dataclass(frozen=True)
class RenderedFigure:
    """A figure rendered once: its ``name``, PNG bytes, and the files written (if any)."""

    name: str
    png: bytes
    files: tuple[Path, ...]


def render(
    fig, name: str, directory: Path | None, formats: tuple[str, ...] = ("png", "svg"), dpi: int = DPI
) -> RenderedFigure:
    """PNG bytes of ``fig``; also ``directory/name.<fmt>`` for each format when a directory."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    png = buf.getvalue()
    files = []
    if directory is not None:
        for fmt in formats:
            if fmt == "png":
                data = png
            else:
                b = io.BytesIO()
                fig.savefig(b, format=fmt, dpi=dpi, metadata={"Date": None} if fmt == "svg" else None)
                data = b.getvalue()
            files.append(atomic_write_bytes(Path(directory) / f"{name}.{fmt}", data))
    return RenderedFigure(name, png, tuple(files))
