"""Pareto fronts, timing, the JSON form of a setting, and the report renderers."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from andar_py.errors import ConfigError
from andar_py.studies import Setting, StudyResult, median_ms, pareto_front, run_studies
from andar_py.studies._report import plot_figure, render_markdown, render_plot, to_json


def test_pareto_front_drops_dominated_and_untimed_points() -> None:
    times = [1.0, 2.0, 2.0, 3.0, None, 0.5]
    errors = [5.0, 3.0, 4.0, 3.0, 0.0, 9.0]
    assert pareto_front(times, errors) == [True, True, False, False, False, True]


def test_equal_points_are_both_on_the_front() -> None:
    assert pareto_front([1.0, 1.0], [2.0, 2.0]) == [True, True]


def test_median_ms_runs_warmup_then_repeats() -> None:
    calls = []
    ms = median_ms(lambda: calls.append(1), repeats=5, warmup=2)
    assert len(calls) == 7 and ms >= 0.0


def _result() -> StudyResult:
    mk = lambda v, e, t, d=False, **kw: Setting(v, e, "deg", t, **kw)  # noqa: E731
    return StudyResult(
        name="demo",
        knob="k",
        title="Demo",
        error_unit="deg",
        reference="ref",
        timed="t",
        settings=(
            mk("a", 1.0, 1.0, ms_model={"droid": 10.0, "harmony": 5.0, "xoom": 1.0}),
            mk("b", 0.5, 2.0, default=True, ms_model={"droid": 9.0, "harmony": None, "xoom": 2.0}),
            mk("c", float("nan"), 3.0, ms_model=None),
        ),
    )


def test_default_on_front_is_judged_per_device() -> None:
    r = _result()
    assert r.default_on_front(None) is True
    assert r.default_on_front("droid") is True  # faster and better than "a" there
    assert r.default_on_front("harmony") is False  # not available there


def test_public_json_has_exactly_the_documented_keys() -> None:
    doc = to_json([_result()], full=False)
    assert list(doc) == ["studies"]
    study = doc["studies"][0]
    assert set(study) == {"name", "knob", "settings"}
    for s in study["settings"]:
        assert set(s) == {"value", "error", "error_unit", "ms", "ms_model"}
        assert s["ms_model"] is None or set(s["ms_model"]) == {"droid", "harmony", "xoom"}
    assert study["settings"][2]["error"] is None  # NaN is not valid JSON


def test_report_renders_tables_and_a_plot() -> None:
    md = render_markdown([_result()], command="andar bench tradeoffs", quick=True)
    assert "| demo | `b` | yes | yes | **no** |" in md
    img = cv2.imdecode(np.frombuffer(render_plot([_result()]), np.uint8), cv2.IMREAD_COLOR)
    assert img.dtype == np.uint8 and img.ndim == 3 and img.shape[2] == 3
    assert (img < 250).any()


def test_plot_has_the_axes_labels_and_legend_a_reader_expects() -> None:
    fig = plot_figure([_result(), _result()])
    panels = [ax for ax in fig.axes if ax.get_visible() and ax.axison]
    assert len(panels) == 2
    for ax in panels:
        assert ax.get_xscale() == "log"
        assert ax.get_xlabel() == "time (ms, log scale)"
        assert ax.get_ylabel() == "error (deg)"
        assert ax.get_title() == "demo: k"
        assert ax.get_ylim()[0] == 0.0
    legends = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
    assert len(legends) == 1
    labels = [t.get_text() for t in legends[0].get_texts()]
    assert labels[:4] == ["here", "droid", "harmony", "xoom"]
    assert "library default" in labels
    # the spare cell holds the legend, not an empty frame of axes
    assert not legends[0].axes.axison


def test_plot_files_are_png_and_svg_and_repeatable() -> None:
    png = render_plot([_result()], "png")
    svg = render_plot([_result()], "svg")
    assert png.startswith(b"\x89PNG\r\n\x1a\n")
    assert b"<svg" in svg[:500] and svg.rstrip().endswith(b"</svg>")
    for label in (b"time (ms, log scale)", b"error (deg)", b"library default", b"harmony"):
        assert label in svg  # text stays text in the SVG: searchable, selectable
    assert render_plot([_result()], "png") == png  # no date or random ids in the files
    assert render_plot([_result()], "svg") == svg
    with pytest.raises(ConfigError, match=r"format must be one of \['png', 'svg'\], got 'gif'"):
        render_plot([_result()], "gif")


def test_unknown_study_is_refused() -> None:
    with pytest.raises(ConfigError, match=r"unknown study 'nope'"):
        run_studies(["nope"])
