"""The ``andar`` command under hostile inputs, in real processes with a memory cap.

Each case runs the installed ``andar`` script in its own process (a crash, a runaway or a
leaked file is the process's, not the test runner's), under ``RLIMIT_AS`` = :data:`MEMORY_CAP`
and a wall-clock limit, in an empty working folder with a private ``TMPDIR``. Input families:
nesting bombs, YAML alias bombs, ``/dev/zero``, files whose headers declare absurd sizes,
names that are not UTF-8, non-ASCII names under ASCII locales, and a stop signal at a random
point of the work. Every case must end with:

- exit status 0, 1 or 2 (a stop signal: 128 + its number) — no crash, no runaway;
- at most one line on stderr, no traceback, and not "out of memory": a limit in
  :mod:`andar_py.limits` must refuse the input long before the cap does;
- nothing changed outside ``--out`` (the inputs and the working folder as they were) and
  nothing left in ``TMPDIR``.

The cases run a few at a time (they are processes; the CPUs do the rest). The stop signal
lands at a point drawn by hypothesis: two draws per command in the ``ci`` profile, more
with ``HYPOTHESIS_PROFILE=thorough``.
"""

from __future__ import annotations

import os
import resource
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
import zlib
from collections.abc import Iterator, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from andar_py.data import data_path

MEMORY_CAP = 2 * 2**30  # bytes of address space per process (llvmpipe needs ~1.2 GiB)
SIGNAL_TIMEOUT_S = 120.0  # per process of the stop-signal tests
THOROUGH = os.environ.get("HYPOTHESIS_PROFILE", "ci") == "thorough"
SIGNAL_DRAWS = 12 if THOROUGH else 2

CAMERA = str(data_path("camera_para.dat"))
HIRO = str(data_path("patt.hiro"))
LATIN1 = b"caf\xe9"  # 'café' in Latin-1: not UTF-8
ASCII_LOCALES = {
    "ascii-io": {"PYTHONIOENCODING": "ascii"},
    # the C locale without Python's UTF-8 coercion: argv and the streams are really ASCII
    "C": {"LC_ALL": "C", "PYTHONCOERCECLOCALE": "0", "PYTHONUTF8": "0"},
}


def _andar() -> list[str]:
    exe = Path(sys.executable).with_name("andar")
    if not exe.exists():
        pytest.fail("the 'andar' script is not installed: run pip install -e '.[test]'")
    return [str(exe)]


# --------------------------------------------------------------------------- hostile inputs


def _alias_bomb(top: str) -> str:
    """9^8 ≈ 43 million values from ~400 bytes, under the key ``top``."""
    lines = []
    prev = None
    for k in "abcdefgh":
        items = ", ".join([f"*{prev}"] * 9 if prev else ["x"] * 9)
        lines.append(f"{k}: &{k} [{items}]\n")
        prev = k
    return "".join(lines) + f"{top}: *h\n"


def _png_declaring(width: int, height: int) -> bytes:
    """A PNG whose IHDR claims ``width`` x ``height`` (CRC fixed), with one tiny IDAT."""
    ok, buf = cv2.imencode(".png", np.zeros((8, 8, 3), np.uint8))
    assert ok
    data = bytearray(buf.tobytes())
    ihdr = 8 + 8  # signature, then the IHDR chunk's length and type
    data[ihdr : ihdr + 8] = struct.pack(">II", width, height)
    crc = zlib.crc32(bytes(data[ihdr - 4 : ihdr + 13]))
    data[ihdr + 13 : ihdr + 17] = struct.pack(">I", crc)
    return bytes(data)


def _jpeg_declaring(width: int, height: int) -> bytes:
    """A JPEG whose SOF0 claims ``width`` x ``height`` (the scan data is for 16 x 16)."""
    ok, buf = cv2.imencode(".jpg", np.full((16, 16, 3), 128, np.uint8))
    assert ok
    data = bytearray(buf.tobytes())
    sof = data.index(b"\xff\xc0")
    data[sof + 5 : sof + 9] = struct.pack(">HH", height, width)
    return bytes(data)


def _camera_declaring(width: int, height: int) -> bytes:
    """AndAR's 136-byte camera_para.dat (ARToolKit v1) with its image size replaced."""
    raw = bytearray(Path(CAMERA).read_bytes())
    raw[0:8] = struct.pack(">ii", width, height)
    return bytes(raw)


def _write_inputs(d: Path) -> None:
    from andar_py.bench import default_frame

    nest_yaml = "a: " + "[" * 1000 + "]" * 1000 + "\n"
    texts = {
        "nest.yaml": nest_yaml,
        "nest.json": "[" * 100_000 + "]" * 100_000,
        "camera_bomb.yaml": "width: 640\nheight: 480\n" + _alias_bomb("K"),
        "scene_bomb.yaml": _alias_bomb("objects"),
        "profile_bomb.yaml": _alias_bomb("limits"),
        "scene.yaml": "objects:\n  - {name: b, marker: hiro, mesh: {primitive: sphere, radius: 20,"
        " segments: 8, rings: 4}, material: {type: diffuse}}\n",
        "huge.frag": "#version 100\nvoid main() {}\n" + "// padding\n" * 200_000,
    }
    for name, text in texts.items():
        (d / name).write_text(text)
    frame = default_frame().image
    cv2.imwrite(str(d / "frame.png"), frame)
    (d / "caf\u00e9.png").write_bytes((d / "frame.png").read_bytes())
    with open(os.fsencode(d) + b"/" + LATIN1 + b".png", "wb") as fh:
        fh.write((d / "frame.png").read_bytes())
    with open(os.fsencode(d) + b"/" + LATIN1 + b".dat", "wb") as fh:
        fh.write(Path(CAMERA).read_bytes())
    with open(os.fsencode(d) + b"/" + LATIN1 + b".yaml", "wb") as fh:
        fh.write(nest_yaml.encode())
    (d / "huge.png").write_bytes(_png_declaring(20_000, 20_000))
    (d / "huge.jpg").write_bytes(_jpeg_declaring(20_000, 20_000))
    (d / "huge_camera.dat").write_bytes(_camera_declaring(65_536, 65_536))


# --------------------------------------------------------------------------- running a case


@dataclass(frozen=True)
class Case:
    """One command line; ``{in}`` is the inputs folder, ``{out}`` a fresh output path."""

    id: str
    argv: tuple[str | bytes, ...]
    env: dict[str, str] = field(default_factory=dict)
    expect: bytes | None = None  # exit 2 with this in the error (the limit that must refuse it)
    timeout_s: float = 60.0  # a refused input takes well under a second of work


@dataclass
class Outcome:
    case: Case
    returncode: int
    stdout: bytes
    stderr: bytes
    seconds: float
    leftovers: list[str]


def _cap_memory() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_CAP, MEMORY_CAP))


def _snapshot(root: Path) -> dict[bytes, tuple[int, int]]:
    """Every entry under ``root`` (bytes names, so Latin-1 ones too) → (size, mtime_ns)."""
    out = {}
    base = os.fsencode(root)
    for folder, dirs, files in os.walk(base):
        for name in dirs + files:
            p = os.path.join(folder, name)
            st = os.lstat(p)
            out[os.path.relpath(p, base)] = (st.st_size, st.st_mtime_ns)
    return out


def _expand(arg: str | bytes, inputs: Path, out: Path) -> str | bytes:
    if isinstance(arg, bytes):
        return arg.replace(b"{in}", os.fsencode(inputs)).replace(b"{out}", os.fsencode(out))
    return arg.replace("{in}", str(inputs)).replace("{out}", str(out))


def _env(case_env: dict[str, str], scratch: Path) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith(("LC_", "PYTHONIO"))}
    env.update({"TMPDIR": str(scratch), "PYTHONWARNINGS": "ignore", "LANG": "C.UTF-8"})
    env.update(case_env)
    return env


def run_case(case: Case, inputs: Path, base: Path) -> Outcome:
    """Run ``case`` in a fresh folder under ``base``; report what it left behind."""
    work = Path(tempfile.mkdtemp(prefix="case-", dir=base))
    scratch = work / "tmp"
    cwd = work / "cwd"
    scratch.mkdir()
    cwd.mkdir()
    out = cwd / "out"
    argv = [_expand(a, inputs, out) for a in case.argv]
    start = time.perf_counter()
    try:
        proc = subprocess.run(
            [*_andar(), *argv],
            cwd=cwd,
            env=_env(case.env, scratch),
            capture_output=True,
            timeout=case.timeout_s,
            preexec_fn=_cap_memory,
        )
        code, stdout, stderr = proc.returncode, proc.stdout, proc.stderr
    except subprocess.TimeoutExpired as exc:
        code, stdout, stderr = -999, exc.stdout or b"", exc.stderr or b""
    seconds = time.perf_counter() - start
    left = [os.fsdecode(p) for p in _snapshot(scratch)]
    left += [os.fsdecode(p) for p in _snapshot(cwd) if not p.startswith(b"out")]
    shutil.rmtree(work, ignore_errors=True)
    return Outcome(case, code, stdout, stderr, seconds, left)


def check(outcome: Outcome, statuses: Sequence[int] = (0, 1, 2)) -> None:
    """The suite's promises for one finished case."""
    err = outcome.stderr.decode("utf-8", "backslashreplace")
    what = f"{outcome.case.id}: exit {outcome.returncode} after {outcome.seconds:.1f} s"
    assert outcome.returncode != -999, f"{what}: ran past {outcome.case.timeout_s} s"
    assert outcome.returncode in statuses, f"{what}; stderr {err[-800:]!r}"
    assert "Traceback" not in err, f"{what}: {err[-800:]}"
    assert len(err.splitlines()) <= 1, f"{what}: stderr is not one line: {err[-800:]!r}"
    assert "out of memory" not in err, f"{what}: reached the memory cap: {err!r}"
    assert outcome.leftovers == [], f"{what}: left {outcome.leftovers!r}"
    if outcome.case.expect is not None:
        assert outcome.returncode == 2 and outcome.case.expect in outcome.stderr, what


# --------------------------------------------------------------------------- the cases


def _track(
    frame: str | bytes = "{in}/frame.png", camera: str | bytes = CAMERA, pattern: str = HIRO
) -> tuple[str | bytes, ...]:
    return ("track", frame, "--camera", camera, "--marker", f"hiro={pattern}")


def _render(
    scene: str = "{in}/scene.yaml", frame: str | bytes = "{in}/frame.png", *extra: str
) -> tuple[str | bytes, ...]:
    return ("render", scene, "--frame", frame, "--out", "{out}.png", "--device", "desktop", *extra)


def _bundle(*extra: str | bytes, out: str | bytes = "{out}") -> tuple[str | bytes, ...]:
    return ("bundle", "--device", "xoom", *extra, "--out", out)


LATIN1_FRAME = b"{in}/" + LATIN1 + b".png"

CASES = [
    # nesting bombs
    Case("track-camera-nested-yaml", _track(camera="{in}/nest.yaml")),
    Case("track-camera-nested-json", _track(camera="{in}/nest.json")),
    Case("render-scene-nested", _render("{in}/nest.yaml")),
    Case("devices-profile-nested", ("devices", "{in}/nest.yaml")),
    Case("validate-device-nested", ("validate", "--device", "{in}/nest.yaml")),
    Case("bundle-scene-nested", _bundle("--scene", "{in}/nest.yaml")),
    # alias bombs
    Case("track-camera-alias-bomb", _track(camera="{in}/camera_bomb.yaml")),
    Case("render-scene-alias-bomb", _render("{in}/scene_bomb.yaml")),
    Case(
        "render-camera-alias-bomb",
        _render("{in}/scene.yaml", "{in}/frame.png", "--camera", "{in}/camera_bomb.yaml"),
    ),
    Case("devices-profile-alias-bomb", ("devices", "{in}/profile_bomb.yaml")),
    Case("bench-device-alias-bomb", ("bench", "devices", "--device", "{in}/profile_bomb.yaml")),
    Case(
        "demo-device-alias-bomb", ("demo", "--device", "{in}/profile_bomb.yaml", "--out", "{out}")
    ),
    Case("bundle-scene-alias-bomb", _bundle("--scene", "{in}/scene_bomb.yaml")),
    # /dev/zero
    Case("track-camera-dev-zero", _track(camera="/dev/zero")),
    Case("track-pattern-dev-zero", _track(pattern="/dev/zero")),
    Case("render-scene-dev-zero", _render("/dev/zero")),
    Case("devices-dev-zero", ("devices", "/dev/zero")),
    Case("validate-dev-zero", ("validate", "/dev/zero")),
    Case("bundle-camera-dev-zero", _bundle("--camera", "/dev/zero")),
    # headers declaring absurd sizes
    Case("track-png-20000x20000", _track("{in}/huge.png")),
    Case("track-jpeg-20000x20000", _track("{in}/huge.jpg")),
    Case(
        "render-jpeg-20000x20000",
        _render(frame="{in}/huge.jpg"),
    ),
    Case(
        "track-camera-65536x65536",
        _track(camera="{in}/huge_camera.dat"),
    ),
    Case(
        "validate-2mb-shader",
        ("validate", "{in}/huge.frag"),
        expect=b"MAX_SHADER_FILE_BYTES",
    ),
    # names that are not UTF-8
    Case("track-latin1-frame", _track(LATIN1_FRAME)),
    Case("render-latin1-frame", _render(frame=LATIN1_FRAME)),
    Case("track-latin1-camera", _track(camera=b"{in}/" + LATIN1 + b".dat")),
    Case("devices-latin1-profile", ("devices", b"{in}/" + LATIN1 + b".yaml")),
    Case("bundle-latin1-out", _bundle(out=b"{out}-" + LATIN1)),
    # non-ASCII names under ASCII locales
    Case("track-non-ascii-ascii-io", _track("{in}/caf\u00e9.png"), ASCII_LOCALES["ascii-io"]),
    Case(
        "track-non-ascii-c-locale",
        _track("{in}/caf\u00e9.png"),
        ASCII_LOCALES["C"],
    ),
    Case("devices-non-ascii-c-locale", ("devices", "--json", "\u00e9cran"), ASCII_LOCALES["C"]),
    Case("bundle-non-ascii-out-c-locale", _bundle(out="{out}-b\u00fcndel"), ASCII_LOCALES["C"]),
]


@pytest.fixture(scope="module")
def inputs(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("inputs")
    _write_inputs(d)
    return d


@pytest.fixture(scope="module")
def outcomes(inputs, tmp_path_factory) -> Iterator[dict[str, Outcome]]:
    """Every case's outcome, run a few processes at a time; the inputs must not change."""
    before = _snapshot(inputs)
    base = tmp_path_factory.mktemp("cases")
    workers = max(2, min(4, os.cpu_count() or 2))
    with ThreadPoolExecutor(max_workers=workers) as pool:
        results = list(pool.map(lambda c: run_case(c, inputs, base), CASES))
    yield {o.case.id: o for o in results}
    assert _snapshot(inputs) == before, "a case changed its inputs"


@pytest.mark.parametrize("case", [pytest.param(c, id=c.id) for c in CASES])
def test_a_hostile_input_ends_in_one_line_and_leaves_nothing_behind(case, outcomes):
    check(outcomes[case.id])


def test_inputs_the_limits_refuse_are_named_in_the_error(outcomes):
    # the point of a limit is that the user learns which one stopped them
    for case_id, needle in [
        ("track-camera-alias-bomb", b"MAX_STRUCTURE_VALUES"),
        ("devices-profile-nested", b"MAX_NESTING_DEPTH"),
        ("track-camera-dev-zero", b"MAX_CONFIG_FILE_BYTES"),
        ("track-pattern-dev-zero", b"MAX_PATTERN_FILE_BYTES"),
    ]:
        o = outcomes[case_id]
        assert o.returncode == 2 and needle in o.stderr, (case_id, o.stderr)


def test_outputs_named_in_non_utf8_and_non_ascii_names_are_written(inputs, tmp_path):
    # the byte names survive: the folder appears under exactly the bytes given
    for case in (
        c for c in CASES if c.id in ("bundle-latin1-out", "bundle-non-ascii-out-c-locale")
    ):
        work = tmp_path / case.id
        work.mkdir()
        argv = [_expand(a, inputs, work / "out") for a in case.argv]
        proc = subprocess.run(
            [*_andar(), *argv],
            cwd=work,
            env=_env(case.env, work),
            capture_output=True,
            timeout=SIGNAL_TIMEOUT_S,
            preexec_fn=_cap_memory,
        )
        assert proc.returncode == 0, proc.stderr
        names = os.listdir(os.fsencode(work))
        expected = LATIN1 if b"-" + LATIN1 in os.fsencode(argv[-1]) else "b\u00fcndel".encode()
        assert [n for n in names if n.startswith(b"out-")] == [b"out-" + expected], names


# --------------------------------------------------------------------------- stop signals

# (command, what appears once the work is under way, rough seconds of work after it)
SIGNAL_TARGETS = {
    "bundle": (("bundle", "--device", "xoom", "--out", "{out}"), "out-tmp", 1.0),
    "demo": (("demo", "--device", "xoom", "--out", "{out}"), "out-tmp", 3.0),
    "validate": (("validate", "--device", "xoom"), "scratch", 1.5),
    # track prints a line per frame as it goes: stop it between frames
    "track": (("track", *["{in}/frame.png"] * 12, *_track()[2:]), "stdout", 0.5),
}


def _started(kind: str, cwd: Path, scratch: Path) -> bool:
    if kind == "out-tmp":  # atomic_dir has made its temporary folder beside --out
        return any(p.name.startswith(".out.") for p in cwd.iterdir())
    if kind == "scratch":  # the validator has made its glslang scratch folder
        return any(p.name.startswith("andar-glslang-") for p in scratch.iterdir())
    raise AssertionError(kind)


def _stop_mid_work(command: str, fraction: float, inputs: Path, work: Path) -> tuple[int, str]:
    argv, kind, seconds = SIGNAL_TARGETS[command]
    scratch, cwd = work / "tmp", work / "cwd"
    scratch.mkdir(parents=True)
    cwd.mkdir(exist_ok=True)
    t0 = time.perf_counter()
    proc = subprocess.Popen(
        [*_andar(), *(_expand(a, inputs, cwd / "out") for a in argv)],
        cwd=cwd,
        env=_env({}, scratch),
        stdout=subprocess.PIPE if kind == "stdout" else subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        preexec_fn=_cap_memory,
    )
    try:
        if kind == "stdout":  # the first frame's line is out: the work is under way
            assert proc.stdout is not None and proc.stdout.readline()
        while proc.poll() is None and kind != "stdout" and not _started(kind, cwd, scratch):
            if time.perf_counter() - t0 > SIGNAL_TIMEOUT_S:
                pytest.fail(f"{command} never started its work")
            time.sleep(0.005)
        time.sleep(fraction * seconds)
        if proc.poll() is None:
            proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=SIGNAL_TIMEOUT_S)
        err = err or b""
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    left = [os.fsdecode(p) for p in _snapshot(scratch)]
    left += [os.fsdecode(p) for p in _snapshot(cwd) if not p.startswith(b"out")]
    assert left == [], f"{command}: SIGTERM after {fraction:.2f} of the work left {left!r}"
    return proc.returncode, err.decode("utf-8", "backslashreplace")


@pytest.fixture(scope="module")
def previous_outputs(tmp_path_factory) -> dict[str, Path]:
    """A finished ``andar demo`` and ``andar bundle`` output, for the stop signal to spare."""
    from andar_py.cli import main

    d = tmp_path_factory.mktemp("previous")
    for command in ("demo", "bundle"):
        argv = SIGNAL_TARGETS[command][0]
        assert main([_expand(a, d, d / command) for a in argv]) == 0
    return {"demo": d / "demo", "bundle": d / "bundle"}


@pytest.mark.parametrize("command", sorted(SIGNAL_TARGETS))
def test_sigterm_at_a_random_point_leaves_the_previous_output_or_a_complete_new_one(
    command, inputs, previous_outputs, tmp_path
):
    from andar_py._io import check_output_dir

    counter = iter(range(10_000))

    @settings(max_examples=SIGNAL_DRAWS, database=None)
    @given(fraction=st.floats(0.0, 1.0))
    def stop(fraction: float) -> None:
        work = tmp_path / f"draw-{next(counter)}"
        out = work / "cwd" / "out"
        previous = previous_outputs.get(command)
        if previous is not None:
            shutil.copytree(previous, out)
        before = _snapshot(out) if previous is not None else {}
        code, err = _stop_mid_work(command, fraction, inputs, work)
        assert code in (0, 1, 128 + signal.SIGTERM), f"exit {code}: {err[-800:]}"
        assert "Traceback" not in err and len(err.splitlines()) <= 1, err
        if code == 128 + signal.SIGTERM:
            assert err == "andar: stopped by SIGTERM\n", err
            if previous is not None:
                assert _snapshot(out) == before, "the previous output was changed"
        elif previous is not None:  # finished first: a complete, signed new output
            assert check_output_dir(out, kind=command) == out.resolve()
        shutil.rmtree(work)

    stop()
