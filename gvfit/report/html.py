"""Building blocks of a self-contained HTML page: every text escaped, images inline.

No external URL, font, script or stylesheet: the page opens offline and can be filed or
mailed as one file. Images are embedded as ``data:image/png;base64`` URIs.
"""

from __future__ import annotations

import base64
import html
from collections.abc import Iterable, Sequence

CSS = """
body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,Helvetica,Arial,sans-serif;
 margin:0 auto;max-width:1100px;padding:0 18px 40px;color:#1b1b1b;line-height:1.45}
h1{font-size:1.5em;margin:.6em 0 .2em}h2{font-size:1.2em;margin-top:1.6em;
 border-bottom:1px solid #ccc;padding-bottom:.15em}h3{font-size:1.02em;margin-bottom:.3em}
table{border-collapse:collapse;margin:.4em 0 1em;font-size:.9em}
th,td{border:1px solid #d0d0d0;padding:3px 8px;text-align:left;vertical-align:top}
th{background:#f2f2f2}td.num{font-variant-numeric:tabular-nums;text-align:right}
.banner{background:#b00020;color:#fff;padding:12px 16px;margin:12px 0;font-weight:700;
 font-size:1.15em;border-radius:4px}.banner ul{font-weight:400;font-size:.85em;margin:.4em 0 0}
.warn{background:#fff4e5;border-left:5px solid #e67e00;padding:8px 12px;margin:8px 0}
.limit{background:#fdecea;border-left:5px solid #b00020;padding:8px 12px;margin:8px 0}
.info{background:#eef4fb;border-left:5px solid #2b6cb0;padding:8px 12px;margin:8px 0}
.key{display:flex;flex-wrap:wrap;gap:12px;margin:10px 0}
.key div{border:1px solid #ccc;border-radius:6px;padding:8px 14px;min-width:220px}
.key b{display:block;font-size:1.25em}.ok{color:#1b7a1b;font-weight:700}
.bad{color:#b00020;font-weight:700}figure{margin:10px 0}figure img{max-width:100%;height:auto;
 border:1px solid #eee}figcaption{font-size:.85em;color:#444}code,pre{font-size:.85em;
 background:#f6f6f6;padding:1px 4px;border-radius:3px}pre{padding:8px;white-space:pre-wrap;
 word-break:break-all}.small{font-size:.85em;color:#444}
"""


class Link(str):
    """A table cell shown as a relative link (text and target escaped).

    Parameters
    ----------
    value : str
        The relative link target, shown as the link text as well.
    """


def esc(x: object) -> str:
    """HTML-escape any value's text (quotes included).

    Parameters
    ----------
    x : object
        Any value; None gives the empty string, anything else its ``str``.

    Returns
    -------
    str
        The text with ``&``, ``<``, ``>`` and both quote characters escaped.
    """
    return html.escape("" if x is None else str(x), quote=True)


def img(png: bytes, alt: str, caption: str | None = None, ident: str | None = None) -> str:
    """A figure with the PNG embedded as a data URI.

    Parameters
    ----------
    png : bytes
        The PNG image.
    alt : str
        The image's alternative text (escaped).
    caption : str or None
        A ``<figcaption>`` text (escaped); None gives no caption.
    ident : str or None
        The ``<figure>`` element's ``id``; None gives none.

    Returns
    -------
    str
        The HTML ``<figure>`` fragment.
    """
    b64 = base64.b64encode(png).decode("ascii")
    idattr = f' id="{esc(ident)}"' if ident else ""
    cap = f"<figcaption>{esc(caption)}</figcaption>" if caption else ""
    return f'<figure{idattr}><img alt="{esc(alt)}" src="data:image/png;base64,{b64}">{cap}</figure>'


def table(
    header: Sequence[str], rows: Iterable[Sequence[object]], num_cols: Sequence[int] = (), cls: str | None = None
) -> str:
    """A table; cells are escaped, ``num_cols`` right-aligned.

    Parameters
    ----------
    header : sequence of str
        The column headings (escaped).
    rows : iterable of sequence of object
        The rows; each cell is shown as its escaped text, a :class:`Link` as a link.
    num_cols : sequence of int
        Zero-based indices of the columns to right-align (numbers).
    cls : str or None
        CSS class of the ``<table>``; None gives none.

    Returns
    -------
    str
        The HTML ``<table>`` fragment.
    """
    c = f' class="{esc(cls)}"' if cls else ""
    out = [f"<table{c}><thead><tr>" + "".join(f"<th>{esc(h)}</th>" for h in header) + "</tr></thead><tbody>"]
    for row in rows:
        cells = []
        for j, v in enumerate(row):
            k = ' class="num"' if j in num_cols else ""
            text = f'<a href="{esc(v)}">{esc(v)}</a>' if isinstance(v, Link) else esc(v)
            cells.append(f"<td{k}>{text}</td>")
        out.append("<tr>" + "".join(cells) + "</tr>")
    out.append("</tbody></table>")
    return "".join(out)


def banner(title: str, items: Iterable[str] = (), ident: str = "status-banner") -> str:
    """An alert banner (``role="alert"``) with a title and an optional bullet list.

    Parameters
    ----------
    title : str
        The banner's text (escaped).
    items : iterable of str
        Bullet points under the title (escaped); none gives no list.
    ident : str
        The element's ``id``.

    Returns
    -------
    str
        The HTML ``<div class="banner">`` fragment.
    """
    lis = "".join(f"<li>{esc(i)}</li>" for i in items)
    return (
        f'<div class="banner" id="{esc(ident)}" role="alert">{esc(title)}'
        + (f"<ul>{lis}</ul>" if lis else "")
        + "</div>"
    )


def note(text: str, kind: str = "info") -> str:
    """A ``<div>`` of escaped ``text`` whose CSS class is ``kind`` (e.g. ``"info"``).

    Parameters
    ----------
    text : str
        The note's text (escaped).
    kind : str
        The CSS class: ``"info"``, ``"warn"`` or ``"limit"`` have styles in the page.

    Returns
    -------
    str
        The HTML ``<div>`` fragment.
    """
    return f'<div class="{esc(kind)}">{esc(text)}</div>'


def para(text: str, cls: str | None = None) -> str:
    """A ``<p>`` of escaped ``text``, with CSS class ``cls`` when given.

    Parameters
    ----------
    text : str
        The paragraph's text (escaped).
    cls : str or None
        CSS class of the paragraph (e.g. ``"small"``); None gives none.

    Returns
    -------
    str
        The HTML ``<p>`` fragment.
    """
    c = f' class="{esc(cls)}"' if cls else ""
    return f"<p{c}>{esc(text)}</p>"


def section(title: str, body: str, ident: str | None = None) -> str:
    """A ``<section>`` headed by an escaped ``<h2>`` title.

    Parameters
    ----------
    title : str
        The heading text (escaped).
    body : str
        HTML inserted as is after the heading.
    ident : str or None
        The section's ``id``, when given.

    Returns
    -------
    str
        The HTML fragment.
    """
    idattr = f' id="{esc(ident)}"' if ident else ""
    return f"<section{idattr}><h2>{esc(title)}</h2>{body}</section>"


def page(title: str, body: str) -> str:
    """The whole document (UTF-8, no external resources).

    Parameters
    ----------
    title : str
        The document's ``<title>`` (escaped).
    body : str
        HTML placed as is inside ``<body>``.

    Returns
    -------
    str
        The complete HTML document, with the inline stylesheet.
    """
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        f"<title>{esc(title)}</title><style>{CSS}</style></head><body>{body}</body></html>\n"
    )
