"""Fuzzing the ``andar`` command line: random option/value soups for every subcommand.

Whatever the argv, :func:`andar_py.cli.main` returns an exit status (0, 1 or 2) — no
exception escapes, no traceback is printed, and a status of 2 comes with exactly one stderr
line. Option names are taken from the real parser, values from a pool of hostile strings
(empty, flags as values, NUL-free control characters, huge numbers, paths that do not exist,
paths that are folders). ``demo`` and ``bench`` always get one unknown flag as well, so their
(slow) real work is never started; the others may succeed quickly (``devices``, ``validate``).
"""

from __future__ import annotations

import argparse
import os
import tempfile
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from andar_py.cli import build_parser, main
from andar_py.data import data_path

from ._guards import time_limit

_TMP = Path(tempfile.mkdtemp(prefix="andar-fuzz-cli-"))
(_TMP / "a_folder").mkdir()
(_TMP / "empty.png").write_bytes(b"")
(_TMP / "junk.yaml").write_text("{[")


def _options() -> dict[str, list[str]]:
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    out = {}
    for name, p in sub.choices.items():
        out[name] = [s for a in p._actions for s in a.option_strings if s not in ("-h", "--help")]
    return out


OPTIONS = _options()
SLOW = {"demo", "bench"}

_values = st.one_of(
    st.sampled_from(
        [
            "",
            "-",
            "--",
            "=",
            "hiro=",
            "=patt",
            "hiro=patt.hiro:",
            "hiro=patt.hiro:nan",
            "hiro=patt.hiro:inf",
            "hiro=patt.hiro:-0",
            "hiro=patt.hiro:1e400",
            "x=y=z",
            "0x0",
            "640x",
            "x480",
            "-640x480",
            "99999999999x99999999999",
            "nan",
            "-1",
            "1e400",
            "all",
            "xoom",
            "desktop",
            "emulate",
            "strict",
            "otsu",
            "adaptive",
            "256",
            "ippe",
            "K=V",
            "1=1",
            "GL_X=1",
            "A__B=1",
            "devices",
            "tradeoffs",
            "\t",
            " ",
            "é€😀",
            str(_TMP / "a_folder"),
            str(_TMP / "empty.png"),
            str(_TMP / "junk.yaml"),
            str(_TMP / "does" / "not" / "exist.png"),
            str(data_path("patt.hiro")),
            str(data_path("camera_para.dat")),
            "x" * 300,
        ]
    ),
    st.text(
        alphabet=st.characters(blacklist_categories=("Cs",), blacklist_characters="\x00"),
        max_size=12,
    ),
)


@st.composite
def argvs(draw):
    cmd = draw(st.sampled_from(sorted(OPTIONS)))
    opts = OPTIONS[cmd]
    argv = [cmd]
    for _ in range(draw(st.integers(0, 6))):
        kind = draw(st.integers(0, 3))
        if kind == 0 and opts:
            argv.append(draw(st.sampled_from(opts)))
        elif kind == 1 and opts:
            argv += [draw(st.sampled_from(opts)), draw(_values)]
        else:
            argv.append(draw(_values))
    if cmd in SLOW:
        argv.insert(draw(st.integers(1, len(argv))), "--no-such-option-fuzz")
    return argv


@given(argvs())
def test_any_argv_returns_an_exit_status_without_a_traceback(argv):
    import contextlib
    import io

    out, err = io.StringIO(), io.StringIO()
    cwd = os.getcwd()
    os.chdir(_TMP)  # anything a command writes by default lands in the scratch folder
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            with time_limit(60.0, what=f"andar {' '.join(argv)!r}"):
                code = main(argv)
    finally:
        os.chdir(cwd)
    assert code in (0, 1, 2), f"andar {argv!r} returned {code!r}"
    text = err.getvalue()
    assert "Traceback" not in text, text
    if code == 2:
        lines = text.splitlines()
        assert len(lines) == 1 and lines[0].startswith("andar"), f"{argv!r}: {text!r}"


@pytest.mark.parametrize("cmd", sorted(OPTIONS))
def test_every_option_without_its_value_is_a_usage_error(cmd, capsys):
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    for action in sub.choices[cmd]._actions:
        if not action.option_strings or action.nargs == 0 or action.option_strings[0] == "-h":
            continue
        code = main([cmd, action.option_strings[-1]])
        err = capsys.readouterr().err
        assert code == 2, (cmd, action.option_strings)
        assert len(err.splitlines()) == 1 and action.option_strings[-1] in err, err
