"""Reading the CSV tables users give (motion records, RAO tables, rig measurements).

One reader for all of them: ``#`` comment and blank lines skipped, a header row, and every
problem reported as one line that names the file and the file line.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

from cditm.errors import ConfigError


@dataclass(frozen=True)
class CsvTable:
    """A CSV file's header and data rows, with their line numbers in the file.

    Attributes
    ----------
    path : Path
        The file.
    columns : list of str
        Header names (stripped).
    header_line : int
        File line of the header.
    rows : list of (int, list of str)
        File line and stripped cells of each data row (cell count checked).
    """

    path: Path
    columns: list[str]
    header_line: int
    rows: list[tuple[int, list[str]]]

    def index(self, column: str) -> int:
        """Position of ``column`` in the header."""
        return self.columns.index(column)

    def number(self, line: int, cells: list[str], column: str) -> float:
        """The finite number in ``column`` of a row; one-line error naming the line if not."""
        text = cells[self.index(column)]
        try:
            value = float(text)
        except ValueError:
            raise ConfigError(f"{self.path}: line {line}, column {column}: {text!r} is not a "
                              f"number") from None
        if not math.isfinite(value):
            raise ConfigError(f"{self.path}: line {line}, column {column}: {text!r} is not "
                              f"finite")
        return value

    def __iter__(self) -> Iterator[tuple[int, list[str]]]:
        return iter(self.rows)


def read_csv_table(path: str | Path, what: str, required: Sequence[str],
                   optional: Sequence[str] = ()) -> CsvTable:
    """Read ``path`` (a ``what`` file, e.g. "motion") needing the ``required`` columns.

    Raises
    ------
    ConfigError
        Unreadable or non-UTF-8 file, no header, a missing column, or a row whose cell count
        differs from the header's; the message names the file and line.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(f"cannot read {what} file {path}: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise ConfigError(f"{what} file {path} is not UTF-8 text") from None
    lines = [(i + 1, ln) for i, ln in enumerate(text.splitlines())
             if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise ConfigError(f"{path}: no header row")
    header_line, header = lines[0]
    columns = [c.strip() for c in next(csv.reader([header]))]
    missing = [c for c in required if c not in columns]
    if missing:
        extra = f" (optional {', '.join(optional)})" if optional else ""
        raise ConfigError(f"{path}: line {header_line} (header): missing column(s) "
                          f"{', '.join(missing)}; need {', '.join(required)}{extra}")
    rows = []
    for lineno, ln in lines[1:]:
        cells = [c.strip() for c in next(csv.reader([ln]))]
        if len(cells) != len(columns):
            raise ConfigError(f"{path}: line {lineno}: {len(cells)} cells, expected "
                              f"{len(columns)}")
        rows.append((lineno, cells))
    return CsvTable(path, columns, header_line, rows)
