"""The andar command stops quietly when the reader of its output goes away."""

from __future__ import annotations

import fcntl
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

F_SETPIPE_SZ = 1031  # Linux fcntl: set a pipe's capacity (bytes)


def _andar() -> str:
    found = shutil.which("andar") or str(Path(sys.executable).with_name("andar"))
    if not Path(found).exists():
        pytest.fail("the 'andar' script is not installed: run pip install -e '.[test]'")
    return found


def test_a_closed_pipe_ends_the_command_without_a_traceback():
    read_end, write_end = os.pipe()
    # A one-page pipe: the ~56 kB of validation JSON cannot all be buffered before the
    # reader leaves, so the command really writes into a closed pipe.
    fcntl.fcntl(write_end, F_SETPIPE_SZ, 4096)
    proc = subprocess.Popen(
        [_andar(), "validate", "--device", "all", "--json"],
        stdout=write_end,
        stderr=subprocess.PIPE,
    )
    os.close(write_end)
    with os.fdopen(read_end, "rb") as reader:
        assert reader.read(5) == b'{"res'
    err = proc.communicate(timeout=120)[1].decode()
    assert "Traceback" not in err, err
    assert proc.returncode == 141, (proc.returncode, err)
