"""The bench workloads: the effect list and the scenes come from the planner, and the priced
frames are real renders (steady state, the planned passes' programs, nothing hand-built)."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

from andar_py._io import OUTPUT_MARKER, check_output_dir, write_folder
from andar_py.bench import (
    BACKGROUND,
    EFFECTS,
    Workbench,
    bench_frame,
    bench_scene,
    bench_trace,
    price_effects,
    record_trace,
)
from andar_py.device import load_profile
from andar_py.device.trace import Create, Readback
from andar_py.errors import ConfigError, FileAccessError, ProfileError
from andar_py.render import PASSES_FOR_MATERIAL, PassOrder
from andar_py.scene import RenderOptions

REPO = Path(__file__).resolve().parents[2]
DEVICES = ("droid", "harmony", "xoom")


@pytest.fixture(scope="module")
def bench(gl_context):
    with Workbench(ctx=gl_context) as wb:
        yield wb


def test_effects_are_the_background_then_the_planners_material_table():
    assert EFFECTS == (BACKGROUND, *(kind.value for kind in PASSES_FOR_MATERIAL))
    assert EFFECTS == ("background", "diffuse", "reflection", "refraction")


@pytest.mark.parametrize("effect", EFFECTS)
def test_bench_scenes_are_the_quick_start_sphere_with_the_library_defaults(effect):
    scene = bench_scene(effect)
    assert scene.options == RenderOptions()  # shadows off, as the library and the paper
    if effect == BACKGROUND:
        assert scene.objects == ()
        return
    (obj,) = scene.objects
    assert obj.name == effect and obj.marker == "hiro" and obj.kind.value == effect
    assert obj.mesh.positions.shape[0] > 1000  # the sphere primitive's default tessellation
    radius = np.linalg.norm(obj.mesh.positions, axis=1)
    assert np.allclose(radius, 30.0)  # mm
    assert np.allclose(obj.transform[:3, 3], [0.0, 0.0, 30.0])  # resting on the marker
    assert bench_scene(effect, shadows=True).options.shadows is True


def test_bench_scene_refuses_an_unknown_effect():
    with pytest.raises(ConfigError, match=r"effect must be one of \[.*'refraction'\], got 'bloom'"):
        bench_scene("bloom")


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("effect", EFFECTS)
def test_recorded_frames_draw_exactly_the_planned_passes_programs(bench, device, effect):
    scene = bench_scene(effect)
    _frame, tracking = bench_frame()
    planned = bench.renderer(device).plan(scene, tracking)
    programs = {name for p in planned for name in p.shaders}
    trace = bench_trace(effect, device, bench=bench)
    drawn = {d.program.split("+")[0] for d in trace.draws}  # labels are "name+DEFINE..."
    assert drawn == programs
    assert trace.meta["order"] == ("fbo_first" if load_profile(device).tiler else "paper")


@pytest.mark.parametrize("device", DEVICES)
def test_recorded_frames_are_steady_state_renders_at_the_display_size(bench, device):
    trace = bench_trace("refraction", device, bench=bench)
    p = load_profile(device)
    assert trace.meta["source"] == "render" and trace.meta["effect"] == "refraction"
    assert tuple(trace.meta["size"]) == tuple(p.display.size)
    assert tuple(trace.meta["camera_size"]) == (640, 480)
    assert not trace.of(Create)  # programs, textures and framebuffers exist from frame one
    assert not trace.of(Readback)  # the screen read stands in for the display
    assert trace.draws and all(d.measured for d in trace.draws)
    assert all(d.cycles_per_fragment > 0 for d in trace.draws)
    assert trace.fragments > 0.04 * p.display.size[0] * p.display.size[1]
    again = bench_trace("refraction", device, bench=bench)
    assert again.to_json() == trace.to_json()  # a steady state: the same frame every time


def test_a_forced_order_is_the_one_that_ran(bench):
    for order in PassOrder:
        trace = bench_trace("reflection", "droid", order=order, bench=bench)
        assert trace.meta["order"] == order.value
    screen_first = bench_trace("reflection", "droid", order="paper", bench=bench)
    assert screen_first.draws[0].program.startswith("background")


def test_record_takes_a_frame_with_its_tracking_or_neither(bench):
    frame, tracking = bench_frame()
    scene = bench_scene("diffuse")
    own = record_trace(scene, "xoom", frame=frame, tracking=tracking, bench=bench)
    assert own.to_json() == record_trace(scene, "xoom", bench=bench).to_json()
    with pytest.raises(ConfigError, match="give both frame and tracking, or neither"):
        record_trace(scene, "xoom", frame=frame, bench=bench)


def test_a_workbench_keeps_one_renderer_per_profile_and_size_and_closes_them(gl_context):
    with Workbench(ctx=gl_context) as wb:
        r = wb.renderer("xoom")
        assert wb.renderer("xoom") is r and r.size == tuple(load_profile("xoom").display.size)
        assert wb.renderer("xoom", (320, 240)) is not r
    assert wb._renderers == {}


@pytest.mark.parametrize(
    ("size", "message"),
    [
        ("ab", r"size must be two integers, got 'ab'"),
        (5, r"size must be \(width, height\), got 5"),
        ((10.5, 480), r"size must be two integers, got \(10\.5, 480\)"),
    ],
)
def test_a_workbench_refuses_the_sizes_a_renderer_refuses(size, message):
    with Workbench() as wb, pytest.raises(ConfigError, match=message):
        wb.renderer("xoom", size)
    assert wb._renderers == {}


def test_price_effects_rows_follow_the_planner_and_the_paper(bench):
    rows = price_effects(DEVICES, bench=bench)
    assert [(r.device, r.effect) for r in rows] == [(d, e) for d in DEVICES for e in EFFECTS]
    for r in rows:
        assert r.order == ("fbo_first" if load_profile(r.device).tiler else "paper")
        assert r.cost is (r.fbo_first if r.order == "fbo_first" else r.paper)
        assert r.reorder_saves_ms >= -1e-9
        assert (r.fps_paper is not None) == (r.effect == "reflection")
        js = r.to_json()
        assert js["fps_model"] == round(r.cost.fps, 3) and js["shadows"] is False
    droid = {r.effect: r for r in rows if r.device == "droid"}
    assert droid["reflection"].reorder_saves_gpu_ms > 1.0  # the tiler's tile store and reload


def test_price_effects_refuses_unknown_names_before_rendering(monkeypatch):
    import andar_py.bench.devices as devices

    def never(*a, **k):
        raise AssertionError("rendered")

    monkeypatch.setattr(devices, "bench_trace", never)
    with pytest.raises(ConfigError, match="got 'bloom'"):
        price_effects(["xoom"], effects=["bloom"])
    with pytest.raises(ProfileError, match="unknown device profile 'nexus'"):
        price_effects(["xoom", "nexus"])


def _imports(path: Path) -> set[str]:
    """Absolute names of the andar_py modules ``path`` imports (relative imports resolved)."""
    package = ".".join(path.relative_to(REPO).with_suffix("").parts[:-1])
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = package.split(".")[: len(package.split(".")) - node.level + 1]
            mod = node.module or ""
            name = ".".join([*base, mod]) if node.level else mod
            found.add(name.rstrip("."))
            found |= {f"{name}.{a.name}".strip(".") for a in node.names}
    return {n for n in found if n.startswith("andar_py")}


def test_the_device_layer_knows_nothing_of_render_bench_or_studies():
    above = ("andar_py.render", "andar_py.bench", "andar_py.studies", "andar_py.commands")
    offenders = []
    for path in sorted((REPO / "andar_py" / "device").rglob("*.py")):
        offenders += [f"{path.name}: {n}" for n in _imports(path) if n.startswith(above)]
    assert offenders == []
    assert not (REPO / "andar_py" / "device" / "workloads.py").exists()


def test_a_report_folder_replaces_only_a_previous_report(tmp_path):
    out = tmp_path / "report"
    write_folder(out, {"r.json": b"1", "r.txt": b"one"}, kind="r")
    write_folder(out, {"r.json": b"2"}, kind="r")
    assert sorted(p.name for p in out.iterdir()) == [OUTPUT_MARKER, "r.json"]  # replaced whole
    assert (out / "r.json").read_bytes() == b"2"
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "essay.md").write_text("keep me")
    with pytest.raises(FileAccessError, match=r"not an unchanged previous andar output"):
        write_folder(tmp_path / "mine", {"r.json": b"3"}, kind="r")
    assert (tmp_path / "mine" / "essay.md").read_text() == "keep me"
    assert check_output_dir(tmp_path / "new" / "deeper", kind="r").name == "deeper"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine", "report"]
