"""`andar devices` and `andar bench devices|tradeoffs`."""

from __future__ import annotations

import json

import pytest

from andar_py.cli import main


def _json(capsys) -> dict:
    out = capsys.readouterr().out.strip().splitlines()
    return json.loads(out[-1])


def test_devices_lists_every_profile(capsys):
    assert main(["devices"]) == 0
    out = capsys.readouterr().out
    for name in ("droid", "harmony", "xoom", "es2-minimum", "desktop"):
        assert name in out


def test_devices_json_lists_summaries(capsys):
    assert main(["devices", "--json"]) == 0
    data = _json(capsys)
    names = [d["name"] for d in data["devices"]]
    assert names == ["desktop", "droid", "es2-minimum", "harmony", "xoom"]
    xoom = data["devices"][-1]
    assert xoom["screen"] == [1280, 800] and xoom["depth_texture"] is False


def test_devices_show_prints_limits_with_sources(capsys):
    assert main(["devices", "droid"]) == 0
    out = capsys.readouterr().out
    assert "MAX_TEXTURE_SIZE" in out and "[[S1]]" in out
    assert "fitted to paper" in out


def test_devices_show_json_is_the_full_profile(capsys):
    assert main(["devices", "harmony", "--json"]) == 0
    data = _json(capsys)
    assert data["name"] == "harmony" and data["driver"]["debug_build"] is True
    assert data["limits"]["MAX_VERTEX_TEXTURE_IMAGE_UNITS"] == 0


def test_unknown_device_is_one_error_line_and_exit_2(capsys):
    assert main(["devices", "nexus"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "unknown device profile 'nexus'" in err[0]


def test_bench_devices_json_has_the_documented_shape(capsys, tmp_path):
    assert main(["bench", "devices", "--json", "--out", str(tmp_path)]) == 0
    data = _json(capsys)
    rows = data["devices"]
    assert len(rows) == 3 * 4
    for r in rows:
        assert {"device", "effect", "fps_model", "ms", "fps_paper", "breakdown"} <= set(r)
        assert r["fps_model"] > 0 and r["ms"] > 0
        assert r["reorder_saves_ms"] >= -1e-6
    refl = {r["device"]: r for r in rows if r["effect"] == "reflection"}
    assert {d: r["fps_paper"] for d, r in refl.items()} == {
        "droid": 3.0,
        "harmony": 12.0,
        "xoom": 60.0,
    }
    assert all(r["fps_paper"] is None for r in rows if r["effect"] != "reflection")
    assert refl["droid"]["reorder_saves_gpu_ms"] > 1.0
    assert data["calibration"]["ok"] is True
    assert json.loads((tmp_path / "bench_devices.json").read_text())["devices"] == rows
    assert "calibration" in (tmp_path / "bench_devices.txt").read_text()


def test_bench_devices_table_shows_the_paper_figures(capsys):
    assert main(["bench", "devices", "--device", "droid"]) == 0
    out = capsys.readouterr().out
    assert "reflection" in out and "residual" in out and "droid" in out


def test_bench_tradeoffs_dispatches_to_the_studies(monkeypatch, capsys):
    import andar_py.studies as studies

    seen = {}

    def fake(out, *, quick, **kwargs):
        seen["quick"] = quick
        return studies.Tradeoffs((), quick, ("droid", "harmony", "xoom"))

    monkeypatch.setattr(studies, "run_tradeoffs", fake, raising=False)
    assert main(["bench", "tradeoffs", "--quick"]) == 0
    assert seen == {"quick": True}


def test_bench_tradeoffs_without_the_studies_is_a_config_error(monkeypatch, capsys):
    import sys

    monkeypatch.setitem(sys.modules, "andar_py.studies", None)
    assert main(["bench", "tradeoffs"]) == 2
    assert "andar_py.studies" in capsys.readouterr().err


@pytest.mark.parametrize("bad", [["bench"], ["bench", "nothing"]])
def test_bench_needs_devices_or_tradeoffs(bad, capsys):
    assert main(bad) == 2


def test_bench_fit_reproduces_the_profile_numbers(capsys):
    assert main(["bench", "devices", "--fit", "--json"]) == 0
    fit = _json(capsys)["fit"]
    assert set(fit) == {"droid.tracking.cycles_per_pixel", "harmony.driver.debug_factor"}
    for row in fit.values():
        assert row["fitted"] == pytest.approx(row["profile"], rel=0.02)
        assert "paper" in row["fitted_to"]
