"""GLSL ES 1.00 Appendix A §7 packing of uniforms and varyings into 4-component rows.

A GLES 2.0 implementation must accept every set of uniforms (per stage) or varyings
that the spec's reference algorithm packs into ``GL_MAX_*_UNIFORM_VECTORS`` /
``GL_MAX_VARYING_VECTORS`` rows of four columns; glslang does not check this. The
algorithm here is the one ANGLE implements (``compiler/translator/VariablePacker.cpp``),
which is the spec's:

1. expand structs into their fields; an array takes ``size × rows(type)`` rows;
2. sort by type — mat4 (and 4-row matrices), mat2, vec4, mat3, vec3, vec2, scalars —
   then by array size, largest first;
3. 4-column types (vec4, mat4 and mat2, whose two columns share a row) take whole rows
   from the top;
4. 3-column types (vec3, mat3) take columns 0-2 of the next rows;
5. 2-column types (vec2) fill columns 0-1 downwards from there, then columns 2-3 from the
   bottom up;
6. scalars go into the column whose smallest free run of rows fits them best (ties to the
   lowest column), at the top of that run.

Naive counts are wrong both ways: summing vectors says 8 ``vec3`` plus 8 ``float`` need 16
rows, yet they fit 8 (the floats go in column 3); summing components says ``vec3[6]`` plus
``vec2[3]`` (24 components) fit 6 rows, yet they need 9 (a vec2 never shares a row with a
vec3).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from .ast import GlslType

__all__ = [
    "PackItem",
    "PackResult",
    "expand",
    "pack",
    "type_columns",
    "type_rows",
]

COLUMNS = 4  # components per row (a vec4 register)


def type_rows(t: GlslType) -> int:
    """Rows one element of ``t`` takes: 4 for mat4 (and 4-row matrices), 3 for mat3, 2 for mat2."""
    if t.is_matrix:
        return max(t.cols, t.rows) if {t.cols, t.rows} != {2} else 2
    return 1


def type_columns(t: GlslType) -> int:
    """Columns per row: 4 for vec4 / mat4 / mat2, 3 for vec3 / mat3, 2 for vec2, 1 for scalars."""
    if t.is_matrix:
        if t.cols == t.rows == 2:
            return 4  # a mat2 packs its two columns side by side in one row each (ANGLE)
        return 4 if 4 in (t.cols, t.rows) else 3
    if t.is_sampler:
        return 1
    return t.rows


def _sort_order(t: GlslType) -> int:
    # gl::VariableSortOrder: mat4, mat2, vec4, mat3, vec3, vec2, scalars.
    cols = type_columns(t)
    if t.is_matrix:
        if t.cols == t.rows == 2:
            return 1
        return 0 if cols == 4 else 3
    return {4: 2, 3: 4, 2: 5}.get(cols, 6)


@dataclass(frozen=True)
class PackItem:
    """One leaf variable to pack: a name, its (non-struct) type and array length (>= 1)."""

    name: str
    type: GlslType
    count: int = 1

    @property
    def rows(self) -> int:
        return type_rows(self.type) * self.count

    @property
    def columns(self) -> int:
        return type_columns(self.type)


@dataclass(frozen=True)
class PackResult:
    """Outcome of packing into ``max_rows`` rows.

    Attributes
    ----------
    fits : bool
    rows_used : int
        The fewest rows the algorithm packs the set into (more than ``max_rows`` when it
        does not fit).
    max_rows : int
    naive_vectors : int
        The sum of rows every variable would take alone (what a naive count reports).
    failed : str or None
        Name of the first variable that did not fit.
    """

    fits: bool
    rows_used: int
    max_rows: int
    naive_vectors: int
    failed: str | None = None


def expand(name: str, t: GlslType) -> list[PackItem]:
    """Expand a variable into :class:`PackItem` leaves (struct fields, struct array elements)."""
    if t.base == "struct":
        out: list[PackItem] = []
        prefixes = [f"{name}[{i}]" for i in range(t.array)] if t.array else [name]
        for prefix in prefixes:
            for fname, ftype in t.fields:
                out.extend(expand(f"{prefix}.{fname}", ftype))
        return out
    return [PackItem(name, t, max(t.array, 1))]


class _Grid:
    def __init__(self, rows: int) -> None:
        self.max_rows = rows
        self.rows = [0] * rows  # bit c set = column c taken
        self.top = 0
        self.bottom = rows - 1
        self.last = -1  # highest row with anything in it: every row below is free

    def fill(self, top: int, count: int, column: int, width: int) -> None:
        mask = ((1 << width) - 1) << column
        for r in range(top, top + count):
            self.rows[r] |= mask
        if count > 0:
            self.last = max(self.last, top + count - 1)

    def search_column(self, column: int, count: int) -> tuple[int, int] | None:
        """Best-fitting free run of ``count`` rows in ``column``: (top row, run size)."""
        full = (1 << COLUMNS) - 1
        while self.top < self.max_rows and self.rows[self.top] == full:
            self.top += 1
        while self.bottom >= 0 and self.rows[self.bottom] == full:
            self.bottom -= 1
        if self.bottom - self.top + 1 < count:
            return None
        bit = 1 << column
        best: tuple[int, int] | None = None
        run_top = -1
        stop = min(self.bottom, self.last)  # rows after `stop` (up to bottom) are all free
        for r in range(self.top, stop + 1):
            free = not self.rows[r] & bit
            if free and run_top < 0:
                run_top = r
            elif not free and run_top >= 0:
                size = r - run_top
                if size >= count and (best is None or size < best[1]):
                    best = (run_top, size)
                run_top = -1
        if stop < self.bottom and run_top < 0:
            run_top = max(stop + 1, self.top)
        if run_top >= 0:
            size = self.bottom + 1 - run_top
            if size >= count and (best is None or size < best[1]):
                best = (run_top, size)
        return best

    def used(self) -> int:
        return sum(1 for r in self.rows if r)


def _pack_into(items: list[PackItem], max_rows: int) -> tuple[bool, _Grid, str | None]:
    grid = _Grid(max_rows)
    if max_rows <= 0:
        return (not items), grid, (items[0].name if items else None)
    for item in items:
        if item.count > max_rows // type_rows(item.type):
            return False, grid, item.name
    ordered = sorted(items, key=lambda it: (_sort_order(it.type), -it.count))
    i = 0
    top = 0
    while i < len(ordered) and ordered[i].columns == 4:
        if top + ordered[i].rows > max_rows:
            return False, grid, ordered[i].name
        grid.fill(top, ordered[i].rows, 0, 4)
        top += ordered[i].rows
        i += 1
    grid.top = top
    rows3 = 0
    while i < len(ordered) and ordered[i].columns == 3:
        if top + rows3 + ordered[i].rows > max_rows:
            return False, grid, ordered[i].name
        rows3 += ordered[i].rows
        i += 1
    grid.fill(top, rows3, 0, 3)
    top2 = top + rows3
    avail = max_rows - top2
    free01 = free23 = avail
    while i < len(ordered) and ordered[i].columns == 2:
        n = ordered[i].rows
        if n <= free01:
            free01 -= n
        elif n <= free23:
            free23 -= n
        else:
            return False, grid, ordered[i].name
        i += 1
    used01, used23 = avail - free01, avail - free23
    grid.fill(top2, used01, 0, 2)
    grid.fill(max_rows - used23, used23, 2, 2)
    while i < len(ordered):
        item = ordered[i]
        best: tuple[int, int, int] | None = None  # (size, column, row)
        for column in range(COLUMNS):
            found = grid.search_column(column, item.rows)
            if found is not None and (best is None or found[1] < best[0]):
                best = (found[1], column, found[0])
        if best is None:
            return False, grid, item.name
        grid.fill(best[2], item.rows, best[1], 1)
        i += 1
    return True, grid, None


def _fewest_rows(items: list[PackItem], start: int, stop: int) -> int | None:
    """Smallest row count in [start, stop] the algorithm packs ``items`` into, or None."""
    for rows in range(max(start, 0), stop + 1):
        if _pack_into(items, rows)[0]:
            return rows
    return None


def pack(variables: Iterable[PackItem | tuple[str, GlslType]], max_rows: int) -> PackResult:
    """Pack ``variables`` into ``max_rows`` 4-column rows with the Appendix A §7 algorithm.

    Parameters
    ----------
    variables : iterable of PackItem or (name, GlslType)
        Structs are expanded; arrays take ``size × rows`` rows.
    max_rows : int
        ``GL_MAX_VERTEX_UNIFORM_VECTORS``, ``GL_MAX_FRAGMENT_UNIFORM_VECTORS`` or
        ``GL_MAX_VARYING_VECTORS``.

    Returns
    -------
    PackResult
        ``fits`` is the algorithm's verdict for ``max_rows``. ``rows_used`` is the smallest
        number of rows the algorithm packs the set into (so it does not depend on the
        limit: with a tall grid the best-fit scalar rule would otherwise open new rows).
    """
    items: list[PackItem] = []
    for v in variables:
        items.extend([v] if isinstance(v, PackItem) else expand(v[0], v[1]))
    naive = sum(it.rows for it in items)
    lower = -(-sum(it.type.components * it.count for it in items) // COLUMNS) if items else 0
    lower = max(lower, max((it.rows for it in items), default=0))
    ok, _, failed = _pack_into(items, max_rows)
    if ok:
        # the vector sum always packs, so the scan is short even for a tall grid
        fewest = _fewest_rows(items, lower, min(max_rows, max(naive, lower)))
        return PackResult(True, fewest if fewest is not None else max_rows, max_rows, naive)
    needed = _fewest_rows(items, max(lower, max_rows + 1), max(naive, max_rows + 1))
    return PackResult(False, needed if needed is not None else naive, max_rows, naive, failed)
