"""The paper's printed result numbers (Tables II-IX) as data: tools/paper/paper_numbers.json.

Usage: python -m tools.paper.numbers                       (print every number, one per line)
       python -m tools.paper.numbers --check-tex PAPER.tex (compare each number with the paper's LaTeX source)

The JSON file documents its own schema (its "schema" entry). `load()` reads and checks it;
`PaperNumbers.row()` gives one printed row as {metric: value}. `check_tex()` re-reads every row
from the paper's LaTeX source at its recorded line, inside the tabular of the table's label, and
lists each value that differs: the typed-in numbers are checked against the paper, not restated.
"""
from __future__ import annotations

import argparse
import json
import re
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

DATA = Path(__file__).resolve().with_name("paper_numbers.json")
METRICS = ("sr", "dr", "tr", "cr", "reward")


class PaperNumbersError(ValueError):
    """The paper-number file is malformed."""


@dataclass(frozen=True)
class PaperRow:
    table: str                          # Roman numeral, "II"
    row: str                            # the tools' row key, "(0, 0)"
    group: str | None                   # printed row group (V: p18/p16; VI: attack/defence; IX: policy)
    printed: str
    line: int                           # line in the paper's LaTeX source
    values: Mapping[str, float]         # metric -> printed value (metrics the paper does not print are absent)
    repeats: str | None = None


@dataclass(frozen=True)
class PaperTable:
    table: str
    label: str
    caption: str
    columns: tuple[str, ...]
    note: str
    rows: tuple[PaperRow, ...]


@dataclass(frozen=True)
class PaperNumbers:
    paper: str
    tables: Mapping[str, PaperTable]

    def row(self, table: str, row: str, group: str | None = None) -> Mapping[str, float] | None:
        """The printed values of one row ({metric: value}), or None where the paper prints no such row."""
        for r in self.tables[table].rows:
            if r.row == row and r.group == group:
                return r.values
        return None

    def value(self, table: str, row: str, column: str, group: str | None = None) -> float:
        got = self.row(table, row, group)
        if got is None or column not in got:
            raise KeyError(f"paper Table {table} prints no {column} for row {row!r} (group {group!r})")
        return got[column]


def _table(key: str, doc: Mapping[str, Any]) -> PaperTable:
    try:
        cols = tuple(str(c) for c in doc["columns"])
        if any(c not in METRICS for c in cols):
            raise PaperNumbersError(f"Table {key}: columns {cols} not all in {METRICS}")
        rows = []
        for r in doc["rows"]:
            vals = r["values"]
            if len(vals) != len(cols):
                raise PaperNumbersError(f"Table {key} row {r['row']!r}: {len(vals)} values for {len(cols)} columns")
            if any(v is not None and (isinstance(v, bool) or not isinstance(v, (int, float))) for v in vals):
                raise PaperNumbersError(f"Table {key} row {r['row']!r}: values must be numbers or null")
            rows.append(PaperRow(key, str(r["row"]), r["group"], str(r["printed"]), int(r["line"]),
                                 {c: float(v) for c, v in zip(cols, vals) if v is not None}, r.get("repeats")))
        seen = {(r.row, r.group) for r in rows}
        if len(seen) != len(rows):
            raise PaperNumbersError(f"Table {key}: a (row, group) appears twice")
        return PaperTable(key, str(doc["label"]), str(doc["caption"]), cols, str(doc.get("note", "")), tuple(rows))
    except KeyError as e:
        raise PaperNumbersError(f"Table {key}: missing field {e}") from e


def from_dict(doc: Mapping[str, Any]) -> PaperNumbers:
    if "tables" not in doc or "paper" not in doc:
        raise PaperNumbersError("need 'paper' and 'tables'")
    return PaperNumbers(str(doc["paper"]), {k: _table(k, t) for k, t in doc["tables"].items()})


def load(path: Path = DATA) -> PaperNumbers:
    """Read and check the paper-number file (default tools/paper/paper_numbers.json)."""
    return from_dict(json.loads(Path(path).read_text()))


# ---------------------------------------------------------------- check against the paper's source
_NUM = re.compile(r"^-?\d+(?:\.\d+)?$")


def tex_cells(line: str) -> list[float]:
    """The plain numeric cells of one LaTeX tabular row, in order (\\textbf{} unwrapped, headings skipped)."""
    body = re.sub(r"\\begin\{tabular\}.*?\\end\{tabular\}", "", line)   # a heading set as a nested tabular
    body = re.sub(r"\\\\.*$", "", body)                     # the row ends at \\ (then \hline, \cline ...)
    out = []
    for cell in body.split("&"):
        c = re.sub(r"\\textbf\{([^{}]*)\}", r"\1", cell).strip()
        if _NUM.match(c):
            out.append(float(c))
    return out


def _tabular_span(lines: Sequence[str], label: str) -> tuple[int, int]:
    """1-based first and last line of the tabular that follows \\label{label}."""
    start = next((i for i, s in enumerate(lines) if f"\\label{{{label}}}" in s), None)
    if start is None:
        raise PaperNumbersError(f"no \\label{{{label}}} in the LaTeX source")
    end = next((i for i in range(start, len(lines)) if "\\end{tabular}" in lines[i] and
                "\\begin{tabular}[c]" not in lines[i]), len(lines) - 1)
    return start + 1, end + 1


def check_tex(numbers: PaperNumbers, tex: str) -> list[str]:
    """Every mismatch between the typed-in numbers and the paper's LaTeX source (empty: all agree)."""
    lines = tex.splitlines()
    bad = []
    for t in numbers.tables.values():
        lo, hi = _tabular_span(lines, t.label)
        for r in t.rows:
            if not lo <= r.line <= hi:
                bad.append(f"Table {t.table} {r.group or ''} {r.row}: line {r.line} is outside the tabular of "
                           f"{t.label} (lines {lo}-{hi})")
                continue
            got = tex_cells(lines[r.line - 1])
            want = [r.values.get(c) for c in t.columns]
            if [w for w in want if w is not None] != got:
                bad.append(f"Table {t.table} {r.group or ''} {r.row}: typed {want}, line {r.line} prints {got}")
    return bad


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", default=str(DATA))
    ap.add_argument("--check-tex", metavar="PAPER_TEX", help="the paper's LaTeX source: compare every number")
    a = ap.parse_args(argv)
    nums = load(Path(a.data))
    if a.check_tex:
        bad = check_tex(nums, Path(a.check_tex).read_text())
        n = sum(len(r.values) for t in nums.tables.values() for r in t.rows)
        for b in bad:
            print(b, file=sys.stderr)
        print(f"{len(bad)} rows differ from {a.check_tex}" if bad else f"all {n} values agree with {a.check_tex}")
        return 1 if bad else 0
    for t in nums.tables.values():
        for r in t.rows:
            for c, v in r.values.items():
                print(f"{t.table}\t{r.group or '-'}\t{r.row}\t{c}\t{v:g}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
