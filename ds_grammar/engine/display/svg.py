"""A DS tree as an SVG picture, drawn as DS papers draw trees.

Each node is a box headed by its address; the pointer ``◊`` is drawn in the pointed
node's header and that box is outlined. The labels follow in DS papers' order
(:func:`~ds_grammar.engine.display.decorations.decorations`): requirements (in red) and
the type on the first lines, the formula as a TTR record-type matrix
(:func:`ttr.pretty.to_pretty`, its brackets drawn as lines), then the other labels.
Argument daughters hang on the left, functor daughters on the right, by solid lines; an
unfixed node (``*``) hangs by a dashed line and a locally unfixed one (``U``) by a dotted
line; a LINKed tree is reached by a curved arrow labelled ``L``.

Pure Python: text is set in a monospace font (each character 0.6 em wide, which every
text element is also told with ``textLength``), so no font metrics are needed.

>>> from ds_grammar.engine.tree import Node, Tree
>>> from ds_grammar.engine import labels as L
>>> t = Tree.of([Node("0", frozenset({L.Req(L.Ty("t"))})), Node("00", frozenset({L.Ty("e")})),
...              Node("0L", frozenset({L.Req(L.Ty("t"))}))], pointer="00")
>>> picture = tree_svg(t, caption="after 'john'")
>>> picture.startswith("<svg") and picture.count("<rect") == 4 and "stroke-dasharray" not in picture
True
>>> ">L</text>" in picture and "◊" in picture
True
"""

from __future__ import annotations

import unicodedata
from collections.abc import Iterable
from typing import NamedTuple

import attrs

from ds_grammar.engine.display.decorations import Decoration, decorations, hierarchy, relation
from ds_grammar.engine.display.layout import Box, layout, width_and_height
from ds_grammar.engine.display.text import POINTER
from ds_grammar.engine.tree import Tree
from ttr.pretty import to_pretty

__all__ = ["escape", "tree_svg"]

FONT_SIZE = 13.0
CHAR = 0.6 * FONT_SIZE  # the advance of a monospace character
LINE = 1.35 * FONT_SIZE  # the height of a text line (bracket strokes meet across lines)
HEADER = 1.2 * FONT_SIZE  # the address line of a box
PAD = 6.0
WRAP = 48  # columns of a line of short labels before it wraps
MARGIN = 12.0
CAPTION = 1.8 * FONT_SIZE

_COLOUR = {"requirement": "#b3261e", "type": "#111111", "formula": "#0b4f8a",
           "label": "#5a5a5a", "address": "#8a8a8a", "pointer": "#1f6feb"}
_DASH = {"unfixed": "6 4", "local-unfixed": "2 3"}
_FONT = "DejaVu Sans Mono, Menlo, Consolas, Liberation Mono, monospace"
_LEFT, _RIGHT = "⎡⎢⎣", "⎤⎥⎦"


class _Run(NamedTuple):
    """Text at a column of a row of a box, in the colour of its kind."""

    row: int
    column: int
    text: str
    kind: str


class _Stroke(NamedTuple):
    """A bracket drawn at a column of a row (``⎡``: a vertical line with a tick on top)."""

    row: int
    column: int
    glyph: str


class _Content(NamedTuple):
    runs: tuple[_Run, ...]
    strokes: tuple[_Stroke, ...]
    columns: int
    rows: int


def _columns(text: str) -> int:
    """Monospace columns of ``text``: 2 for a wide character, 0 for a combining one."""
    return sum(0 if unicodedata.combining(ch) else
               2 if unicodedata.east_asian_width(ch) in ("W", "F") else 1 for ch in text)


def _wrapped(items: Iterable[Decoration], width: int) -> list[list[Decoration]]:
    """Short labels on lines of at most ``width`` columns, joined by ``, ``."""
    lines: list[list[Decoration]] = []
    used = 0
    for d in items:
        need = _columns(d.text) + 2
        if lines and used + need <= width + 2:
            lines[-1].append(d)
            used += need
        else:
            lines.append([d])
            used = need
    return lines


def _formula_rows(d: Decoration) -> list[str]:
    if d.formula is None:
        return [d.text]
    try:
        return to_pretty(d.formula).split("\n")
    except (TypeError, ValueError, RecursionError):  # a formula the box printer cannot draw
        return [d.text]


def _content(decorated: tuple[Decoration, ...]) -> _Content:
    """The rows of a node's box: requirements and type, formula matrices, other labels."""
    runs: list[_Run] = []
    strokes: list[_Stroke] = []
    row = 0
    formulas = [d for d in decorated if d.kind == "formula"]
    matrices = [_formula_rows(d) for d in formulas]
    width = max([WRAP, *(_columns(r) for m in matrices for r in m)])
    first = [d for d in decorated if d.kind in ("requirement", "type")]
    rest = [d for d in decorated if d.kind == "label"]
    columns = 0

    def short(line: list[Decoration]) -> None:
        nonlocal row, columns
        col = 0
        for i, d in enumerate(line):
            text = d.text + ("," if i < len(line) - 1 else "")
            runs.append(_Run(row, col, text, d.kind))
            col += _columns(text) + 1
        columns = max(columns, col - 1)
        row += 1

    for line in _wrapped(first, width):
        short(line)
    for matrix in matrices:
        for text in matrix:
            plain = "".join(" " if ch in _LEFT + _RIGHT else ch for ch in text)
            strokes.extend(_Stroke(row, i, ch) for i, ch in enumerate(text) if ch in _LEFT + _RIGHT)
            if plain.strip():
                runs.append(_Run(row, 0, plain.rstrip(), "formula"))
            columns = max(columns, _columns(text))
            row += 1
    for line in _wrapped(rest, width):
        short(line)
    return _Content(tuple(runs), tuple(strokes), columns, row)


def _xml_char(ch: str) -> str:
    o = ord(ch)
    ok = o in (9, 10, 13) or 0x20 <= o <= 0xD7FF or 0xE000 <= o <= 0xFFFD or o >= 0x10000
    return ch if ok else "\ufffd"


def escape(text: str) -> str:
    """``text`` as XML character data or attribute value: ``& < > "`` escaped, and the
    characters XML cannot hold (most control characters, lone surrogates) as ``\ufffd``.

    >>> escape('a<b & "c"\\x00')
    'a&lt;b &amp; &quot;c&quot;\ufffd'
    """
    if not text.isprintable():
        text = "".join(_xml_char(ch) for ch in text)
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace('"', "&quot;")


def _text(x: float, y: float, text: str, colour: str, size: float = FONT_SIZE,
          weight: str | None = None) -> str:
    length = _columns(text) * size * 0.6
    bold = f' font-weight="{weight}"' if weight else ""
    return (f'<text x="{x:.1f}" y="{y:.1f}" fill="{colour}" font-size="{size:g}"{bold} '
            f'textLength="{length:.1f}" lengthAdjust="spacingAndGlyphs" xml:space="preserve">'
            f'{escape(text)}</text>')


def _stroke(s: _Stroke, left: float, top: float) -> str:
    x = left + (s.column + 0.5) * CHAR
    y0, y1 = top + s.row * LINE, top + (s.row + 1) * LINE
    tick = CHAR * 0.45 * (1 if s.glyph in _LEFT else -1)
    path = f"M{x:.1f},{y0:.1f} V{y1:.1f}"
    if s.glyph in "⎡⎤":
        path = f"M{x + tick:.1f},{y0 + 2:.1f} H{x:.1f} V{y1:.1f}"
    elif s.glyph in "⎣⎦":
        path = f"M{x:.1f},{y0:.1f} V{y1 - 2:.1f} H{x + tick:.1f}"
    return f'<path d="{path}" stroke="{_COLOUR["formula"]}" stroke-width="1.2" fill="none"/>'


def _node(address: str, box: Box, content: _Content, pointed: bool) -> list[str]:
    out = [f'<g data-address="{escape(address)}">',
           f'<rect x="{box.x:.1f}" y="{box.y:.1f}" width="{box.width:.1f}" '
           f'height="{box.height:.1f}" rx="4" fill="#ffffff" '
           + (f'stroke="{_COLOUR["pointer"]}" stroke-width="2.2"/>' if pointed
              else 'stroke="#c4c4c4" stroke-width="1"/>')]
    out.append(_text(box.x + PAD, box.y + PAD + HEADER * 0.7, address, _COLOUR["address"],
                     FONT_SIZE * 0.8))
    if pointed:
        out.append(_text(box.x + box.width - PAD - CHAR * 1.3, box.y + PAD + HEADER * 0.75,
                         POINTER, _COLOUR["pointer"], FONT_SIZE * 1.3, "bold"))
    top = box.y + PAD + HEADER
    for run in content.runs:
        out.append(_text(box.x + PAD + run.column * CHAR, top + run.row * LINE + FONT_SIZE,
                         run.text, _COLOUR[run.kind]))
    out.extend(_stroke(s, box.x + PAD, top + 0.2 * FONT_SIZE) for s in content.strokes)
    out.append("</g>")
    return out


def _edge(address: str, mother: Box, box: Box) -> str:
    kind = relation(address)
    if kind == "link":
        x0, y0 = mother.x + mother.width * 0.75, mother.bottom
        x1, y1 = box.centre, box.y
        cx, cy = (x0 + x1) / 2 + 30, (y0 + y1) / 2 - 10
        return (f'<path d="M{x0:.1f},{y0:.1f} Q{cx:.1f},{cy:.1f} {x1:.1f},{y1 - 2:.1f}" '
                f'stroke="#6a3d9a" stroke-width="1.4" fill="none" marker-end="url(#ds-link-arrow)"/>'
                + _text((x0 + x1) / 2 + 14, (y0 + y1) / 2 - 9, "L", "#6a3d9a", FONT_SIZE, "bold"))
    dash = f' stroke-dasharray="{_DASH[kind]}"' if kind in _DASH else ""
    return (f'<line x1="{mother.centre:.1f}" y1="{mother.bottom:.1f}" x2="{box.centre:.1f}" '
            f'y2="{box.y:.1f}" stroke="#444444" stroke-width="1.2"{dash}/>')


def tree_svg(tree: Tree, caption: str | None = None) -> str:
    """``tree`` as an SVG document (see the module docstring), with ``caption`` above it."""
    below = hierarchy(tree)
    contents = {}
    for a in tree.addresses:
        node = tree.get(a)
        contents[a] = _content(decorations(node) if node is not None else ())
    size = {a: (max(c.columns * CHAR, (len(a) + 3) * CHAR * 0.8 + CHAR * 2) + 2 * PAD,
                c.rows * LINE + HEADER + 2 * PAD + 0.3 * FONT_SIZE)
            for a, c in contents.items()}
    kids = {a: k for a, k in below.items() if a is not None}
    boxes = layout(below.get(None, []), kids, size, gap=CHAR * 3, level_gap=LINE * 2)
    dx, dy = MARGIN, MARGIN + (CAPTION if caption else 0.0)
    boxes = {a: attrs.evolve(b, x=b.x + dx, y=b.y + dy) for a, b in boxes.items()}
    w, h = width_and_height(boxes)
    if caption:
        w = max(w, MARGIN + _columns(caption) * CHAR)
    w, h = w + MARGIN, h + MARGIN
    out = [(f'<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0f}" height="{h:.0f}" '
            f'viewBox="0 0 {w:.0f} {h:.0f}" font-family="{_FONT}" font-size="{FONT_SIZE:g}">'),
           ('<defs><marker id="ds-link-arrow" viewBox="0 0 10 10" refX="9" refY="5" '
            'markerWidth="7" markerHeight="7" orient="auto-start-reverse">'
            '<path d="M0,0 L10,5 L0,10 z" fill="#6a3d9a"/></marker></defs>'),
           f'<rect width="{w:.0f}" height="{h:.0f}" fill="#fbfbf8"/>']
    if caption:
        out.append(_text(MARGIN, MARGIN + FONT_SIZE, caption, "#222222"))
    for mother, daughters in below.items():
        if mother is not None:
            out.extend(_edge(k, boxes[mother], boxes[k]) for k in daughters)
    for a in tree.addresses:
        out.extend(_node(a, boxes[a], contents[a], a == tree.pointer))
    out.append("</svg>")
    return "\n".join(out)
