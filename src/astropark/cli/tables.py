"""Tables that fit the terminal: numbers are never split, wide tables are split by columns.

Every table of the command line goes through :func:`print_table`. A cell that holds a number
never wraps; text columns wrap at spaces. When the columns do not fit the console's width
(80 or 120 columns, or piped), the table is printed as several tables, each repeating the
key columns (the case, the controller) and holding as many other columns as fit.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from rich.console import Console
from rich.table import Table

#: Rich's frame per column (a border and a space each side) and per table.
_FRAME_PER_COLUMN = 3
_FRAME = 1


@dataclass(frozen=True)
class Column:
    """One column: its header, whether it holds text (may wrap at spaces) or numbers (never
    wraps), and its justification."""

    header: str
    text: bool = False

    @property
    def justify(self) -> str:
        return "left" if self.text else "right"


def _width(cell: str, *, wrap: bool) -> int:
    """The least width a cell can take: its longest line, or its longest word if it may wrap."""
    lines = cell.splitlines() or [""]
    if wrap:
        return max((len(w) for line in lines for w in line.split()), default=0)
    return max(len(line) for line in lines)


def column_widths(columns: Sequence[Column], rows: Sequence[Sequence[str]]) -> list[int]:
    """Each column's least width: text (its header included) wraps at spaces, numbers and the
    headers of number columns never."""
    return [
        max([_width(c.header, wrap=c.text)] + [_width(str(r[i]), wrap=c.text) for r in rows])
        for i, c in enumerate(columns)
    ]


def split_columns(widths: Sequence[int], width: int, *, key: int) -> list[list[int]]:
    """Groups of column indices, each with the first ``key`` columns, that fit ``width``."""
    keys = list(range(key))
    base = _FRAME + sum(widths[i] + _FRAME_PER_COLUMN for i in keys)
    groups: list[list[int]] = []
    current: list[int] = []
    used = base
    for i in range(key, len(widths)):
        need = widths[i] + _FRAME_PER_COLUMN
        if current and used + need > width:
            groups.append(keys + current)
            current, used = [], base
        current.append(i)
        used += need
    groups.append(keys + current)
    return groups


def build_tables(
    title: str,
    columns: Sequence[Column],
    rows: Sequence[Sequence[str]],
    *,
    width: int,
    key: int = 1,
) -> list[Table]:
    """The table, split into as many tables as needed to fit ``width`` columns."""
    widths = column_widths(columns, rows)
    groups = split_columns(widths, width, key=key)
    tables = []
    for n, group in enumerate(groups):
        suffix = f" ({n + 1}/{len(groups)})" if len(groups) > 1 else ""
        table = Table(title=title + suffix)
        for i in group:
            c = columns[i]
            table.add_column(
                c.header,
                justify=c.justify,  # type: ignore[arg-type]
                no_wrap=not c.text,
                min_width=widths[i],
                overflow="fold" if c.text else "ellipsis",
            )
        for r in rows:
            table.add_row(*(str(r[i]) for i in group))
        tables.append(table)
    return tables


def print_table(
    console: Console,
    title: str,
    columns: Sequence[Column],
    rows: Sequence[Sequence[str]],
    *,
    key: int = 1,
) -> None:
    """Print the table on ``console``, split to fit its width (see the module docstring)."""
    for table in build_tables(title, columns, rows, width=console.width, key=key):
        console.print(table)
