"""Reports of the studies: a Markdown table per study, JSON, and the error-versus-time plot.

The plot is drawn with matplotlib (PNG and SVG): one panel per study, time on a log axis, error
on a linear axis, one series per timing source (here and each modelled device), each source's
Pareto front as a line and the library's default ringed by a square.
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from .._io import brief
from ..errors import ConfigError
from ._core import StudyResult, _finite

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "defaults_summary",
    "plot_figure",
    "render_markdown",
    "render_plot",
    "render_plots",
    "to_json",
]


def _name(source: str | None) -> str:
    """A timing source's name: "here" (None) or the device's."""
    return "here" if source is None else source


def _fmt(x: float | None, digits: int = 3) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    ax = abs(x)
    if ax == 0:
        return "0"
    if ax >= 100:
        return f"{x:.0f}"
    if ax >= 1:
        return f"{x:.{max(0, digits - 1)}f}"
    return f"{x:.{digits}g}"


def devices_of(results: Sequence[StudyResult]) -> tuple[str, ...]:
    """Every device any study modelled, in first-seen order."""
    return tuple(dict.fromkeys(d for r in results for d in r.devices))


def _sources(results: Sequence[StudyResult]) -> list[str | None]:
    """The timing sources of ``results``: here (None), then every modelled device."""
    return [None, *devices_of(results)]


def defaults_summary(results: Sequence[StudyResult]) -> dict[str, dict[str, bool | None]]:
    """For every study, whether its default is Pareto-optimal here and on each device
    (None: the study is not modelled on devices, or it has no default)."""
    devices = devices_of(results)
    out = {}
    for r in results:
        row: dict[str, bool | None] = {"here": r.default_on_front(None)}
        for d in devices:
            row[d] = r.default_on_front(d) if d in r.devices else None
        out[r.name] = row
    return out


def _round(v: float | str | None) -> float | str | None:
    """A detail or time for JSON: text as it is, a number as :func:`._core._finite` gives it."""
    return v if isinstance(v, str) else _finite(v)


def to_json(results: Sequence[StudyResult], *, full: bool) -> dict[str, Any]:
    """The JSON document. ``full=False`` is the public form printed by ``--json``:
    ``{"studies": [{"name", "knob", "settings": [{"value", "error", "error_unit", "ms",
    "ms_model"}]}]}``; ``full=True`` adds per-setting ``default``, ``pareto``, ``ms_model_gpu``
    and ``details`` and the defaults summary (the file ``tradeoffs.json``).
    """
    studies = []
    sources = _sources(results)
    for r in results:
        js = r.to_json()
        if full:
            js["title"] = r.title
            js["reference"] = r.reference
            js["timed"] = r.timed
            js["notes"] = list(r.notes)
            fronts = {_name(src): r.pareto(src) for src in sources}
            for i, (s, sj) in enumerate(zip(r.settings, js["settings"], strict=True)):
                sj["default"] = {_name(src): s.is_default(src) for src in sources}
                gpu = getattr(s.ms_model, "gpu", None)
                sj["ms_model_gpu"] = (
                    None if gpu is None else {d: _round(gpu.get(d)) for d in r.devices}
                )
                sj["pareto"] = {k: v[i] for k, v in fronts.items()}
                sj["details"] = {k: _round(v) for k, v in s.details.items()}
        studies.append(js)
    doc: dict[str, Any] = {"studies": studies}
    if full:
        doc["defaults_on_pareto_front"] = defaults_summary(results)
    return doc


def _yes(v: bool | None) -> str:
    return "–" if v is None else ("yes" if v else "**no**")


def _summary_table(results: Sequence[StudyResult]) -> list[str]:
    """The "are the defaults on the Pareto front?" table."""
    sources = _sources(results)
    names = [_name(src) for src in sources]
    lines = [
        "| study | default | " + " | ".join(names) + " |",
        "|---|---|" + "---|" * len(names),
    ]
    summ = defaults_summary(results)
    for r in results:
        dflts = {
            src: next((s.value for s in r.settings if s.is_default(src)), "–") for src in sources
        }
        dflt = " / ".join(dict.fromkeys(dflts.values()))
        row = summ[r.name]
        cells = " | ".join(_yes(row.get(n)) for n in names)
        lines.append(f"| {r.name} | `{dflt}` | {cells} |")
    return lines


def _study_table(r: StudyResult, sources: Sequence[str | None]) -> list[str]:
    """One study's table: every setting with its error, times, details and fronts."""
    devices = r.devices
    modelled = bool(devices)
    head = ["setting", f"error ({r.error_unit})", "ms here"]
    gpu_split = modelled and any(hasattr(s.ms_model, "gpu") for s in r.settings)
    head += [f"{d} ms" for d in devices]
    if gpu_split:
        head.append("gpu ms " + " / ".join(devices))
    head += [*r.detail_columns, "P"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    fronts = {src: r.pareto(src) for src in sources}
    for i, s in enumerate(r.settings):
        star = "★ " if any(s.is_default(src) for src in sources) else ""
        where = f" ({', '.join(s.default_for)})" if s.default_for else ""
        cells = [f"{star}`{s.value}`{where if star else ''}", _fmt(s.error), _fmt(s.ms)]
        cells += [_fmt(None if s.ms_model is None else s.ms_model.get(d)) for d in devices]
        if gpu_split:
            g = getattr(s.ms_model, "gpu", {})
            cells.append(" / ".join(_fmt(g.get(d)) for d in devices))
        for c in r.detail_columns:
            v = s.details.get(c)
            cells.append(v if isinstance(v, str) else _fmt(None if v is None else float(v)))
        cells.append(", ".join(_name(src) for src in sources if fronts[src][i]))
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def render_markdown(results: Sequence[StudyResult], *, command: str, quick: bool) -> str:
    """The ``tradeoffs.md`` text: a summary of the defaults, then one table per study."""
    devices = devices_of(results)
    modelled = ", ".join(f"*{d}*" for d in devices) or "no device"
    lines = [
        "# What accuracy costs in time",
        "",
        f"Generated by `{command}`"
        + (" (quick run: fewer frames, sizes, repeats)." if quick else "."),
        "Times: *here* is the median wall time on the machine that ran the command (Mesa llvmpipe "
        f"for GL work, after warm-up); {modelled} are the frame milliseconds the "
        "device cost model (`andar_py.device.estimate`) predicts from the recorded GL trace of a "
        "steady-state frame rendered under that device's profile at its screen size, i.e. "
        "max(CPU, GPU) before the vsync cap; *gpu ms* is its GPU part "
        "(a CPU-bound device shows a GPU knob there only). "
        "★ marks the library's default; P lists where a setting is Pareto-optimal "
        "(no other setting is both faster and more accurate).",
        "",
        "## Are the defaults on the Pareto front?",
        "",
        *_summary_table(results),
    ]
    sources = _sources(results)
    for r in results:
        lines += ["", f"## {r.title}", "", f"- knob: `{r.knob}`", f"- error: {r.reference}"]
        lines.append(f"- time here: {r.timed}")
        lines += [f"- {n}" for n in r.notes]
        lines.append("")
        lines += _study_table(r, sources)
    lines.append("")
    return "\n".join(lines)


#: Series style per timing source: colour, marker (matplotlib names). Devices outside the
#: paper's three get the cycle below.
STYLES: dict[str | None, tuple[str, str]] = {
    None: ("#404040", "o"),
    "droid": ("#d62728", "s"),
    "harmony": ("#ff7f0e", "^"),
    "xoom": ("#2ca02c", "D"),
}
_EXTRA_STYLES = (("#1f77b4", "v"), ("#9467bd", "P"), ("#8c564b", "X"), ("#e377c2", "*"))
PANEL_IN = (4.6, 3.4)  # inches per study panel
COLUMNS = 3  # panels per row


def _style(source: str | None, index: int) -> tuple[str, str]:
    return STYLES.get(source) or _EXTRA_STYLES[index % len(_EXTRA_STYLES)]


def plot_figure(results: Sequence[StudyResult]) -> Figure:
    """The error-versus-time figure: one panel per study, one series per timing source.

    Time (ms per frame, or per tracked frame for the tracking study) on a log axis, error in
    the study's unit on a linear one; each source's Pareto front is drawn as a line through
    its optimal settings, and the library's default on that source is ringed by a square.
    Built on a bare :class:`matplotlib.figure.Figure` (no pyplot state, no display).
    """
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    n = max(1, len(results))
    cols = min(COLUMNS, n)
    rows = math.ceil((n + 1) / cols) if n >= cols else 1  # one spare cell for the legend
    fig = Figure(figsize=(PANEL_IN[0] * cols, PANEL_IN[1] * rows), layout="constrained")
    grid = fig.subplots(rows, cols, squeeze=False)
    sources = _sources(results)
    handles = [
        Line2D([], [], color=c, marker=m, linestyle="-", label=_name(src))
        for k, src in enumerate(sources)
        for c, m in [_style(src, k)]
    ]
    handles += [
        Line2D(
            [],
            [],
            color="k",
            marker="s",
            markersize=11,
            markerfacecolor="none",
            linestyle="none",
            label="library default",
        ),
        Line2D(
            [],
            [],
            color="0.4",
            marker="o",
            markersize=4,
            linestyle="none",
            label="setting (line: Pareto front)",
        ),
    ]
    for k, r in enumerate(results):
        _panel(grid[k // cols][k % cols], r, sources)
    cells = [ax for row in grid for ax in row][len(results) :]
    for ax in cells:
        ax.set_axis_off()
    legend_ax = cells[0] if cells else grid[0][0]
    legend_ax.legend(handles=handles, loc="center", title="time measured", frameon=False)
    fig.suptitle("What accuracy costs in time: error against time per knob")
    return fig


def _panel(ax: Any, r: StudyResult, sources: Sequence[str | None]) -> None:
    """One study: every source's settings, its Pareto front and its default."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    ax.set_title(f"{r.name}: {r.knob}", fontsize=10)
    ax.set_xscale("log")
    # Plain millisecond labels at 1-2-5 steps; unlabelled minor ticks between them.
    ax.xaxis.set_major_locator(LogLocator(base=10.0, subs=(1.0, 2.0, 5.0)))
    ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _pos: f"{v:g}"))
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("time (ms, log scale)")
    ax.set_ylabel(f"error ({r.error_unit})")
    ax.grid(True, which="both", color="0.92", linewidth=0.6)
    drawn = False
    for k, src in enumerate(sources):
        colour, marker = _style(src, k)
        times = r.times(src)
        pts = [
            (t, s.error, f, s.is_default(src))
            for t, s, f in zip(times, r.settings, r.pareto(src), strict=True)
            if t is not None and t > 0 and math.isfinite(t) and math.isfinite(s.error)
        ]
        if not pts:
            continue
        drawn = True
        ax.scatter(
            [p[0] for p in pts], [p[1] for p in pts], color=colour, marker=marker, s=22, zorder=3
        )
        front = sorted((p[0], p[1]) for p in pts if p[2])
        if len(front) > 1:
            ax.plot(*zip(*front, strict=True), color=colour, linewidth=1.0, zorder=2)
        for t, e, _f, dflt in pts:
            if dflt:
                ax.scatter(
                    [t],
                    [e],
                    marker="s",
                    s=110,
                    facecolors="none",
                    edgecolors="k",
                    linewidths=1.0,
                    zorder=4,
                )
    if not drawn:
        ax.text(0.5, 0.5, "no timed settings", ha="center", va="center", transform=ax.transAxes)
    ax.margins(x=0.08, y=0.1)  # keep markers at the extremes inside the frame
    ax.set_ylim(bottom=0.0)


def render_plots(
    results: Sequence[StudyResult], formats: Sequence[str] = ("png", "svg")
) -> dict[str, bytes]:
    """The plot files (``tradeoffs.png``, ``tradeoffs.svg``): one :func:`plot_figure` saved in
    each of ``formats``.

    Metadata that would differ between runs (dates, random ids) is left out, so the same
    results give the same bytes. SVG text stays text (searchable, small), in the figure's font.
    """
    import matplotlib

    for fmt in formats:
        if fmt not in PLOT_FORMATS:
            raise ConfigError(f"plot format must be one of {list(PLOT_FORMATS)}, got {brief(fmt)}")
    out = {}
    with matplotlib.rc_context({"svg.hashsalt": "andar-tradeoffs", "svg.fonttype": "none"}):
        fig = plot_figure(results)
        for fmt in formats:
            buf = io.BytesIO()
            fig.savefig(buf, format=fmt, dpi=PLOT_DPI, metadata=PLOT_FORMATS[fmt])
            out[fmt] = buf.getvalue()
    return out


def render_plot(results: Sequence[StudyResult], fmt: str = "png") -> bytes:
    """One plot file: :func:`render_plots` in the single format ``fmt``."""
    return render_plots(results, (fmt,))[fmt]


#: Plot formats and the metadata each is saved with (None drops a key matplotlib would add).
PLOT_FORMATS: dict[str, dict[str, Any]] = {
    "png": {"Software": None},
    "svg": {"Date": None, "Creator": None},
}
PLOT_DPI = 110  # dots per inch of the PNG (the README shows it at its own size)
