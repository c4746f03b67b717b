"""Render figures to PNG (for embedding) and SVG (for papers), files written atomically."""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path

from gvfit._io import atomic_write_bytes

DPI = 110


@dataclass(frozen=True)
class RenderedFigure:
    """A figure rendered once: its ``name``, PNG bytes, and the files written (if any).

    Attributes
    ----------
    name : str
        The figure's file stem (e.g. ``"fit"``), also its anchor in the HTML report.
    png : bytes
        The PNG rendering, for embedding as a data URI.
    files : tuple of pathlib.Path
        The files written (one per format), empty when no directory was given.
    """

    name: str
    png: bytes
    files: tuple[Path, ...]


def render(
    fig, name: str, directory: Path | None, formats: tuple[str, ...] = ("png", "svg"), dpi: int = DPI
) -> RenderedFigure:
    """PNG bytes of ``fig``; also ``directory/name.<fmt>`` for each format when a directory.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure to render (not closed here).
    name : str
        File stem of the written files.
    directory : pathlib.Path or None
        Where to write ``name.<fmt>`` (atomically, parents created); None renders the PNG
        bytes only.
    formats : tuple of str
        File formats matplotlib can save (``"png"``, ``"svg"``, ``"pdf"``, ...); SVG files are
        written without a creation date.
    dpi : int
        Resolution of raster output, dots per inch.

    Returns
    -------
    RenderedFigure
        The PNG bytes and the paths written.
    """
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
