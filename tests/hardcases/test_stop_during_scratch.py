"""A stop request (SIGTERM / Ctrl-C in ``andar``) while a scratch folder is being made."""

from __future__ import annotations

import tempfile
import threading

import pytest

from andar_py import _atomic
from andar_py.glsl import glslang


class Stopped(Exception):
    """Stands in for the stop request ``andar``'s signal handler raises."""


def test_a_stop_while_the_glslang_scratch_folder_is_made_is_raised_after_it_is_registered(
    tmp_path, monkeypatch
):
    monkeypatch.setattr(glslang, "_workdir", None)
    real = tempfile.TemporaryDirectory

    def made_then_stopped(*args, **kwargs):
        folder = real(*args, dir=tmp_path, **kwargs)
        _atomic.raise_after_commit(Stopped())  # the signal lands right after the folder exists
        return folder

    monkeypatch.setattr(glslang.tempfile, "TemporaryDirectory", made_then_stopped)
    with pytest.raises(Stopped):
        glslang.scratch()
    made = glslang._workdir
    assert made is not None, "the folder was made but not handed to its clean-up"
    made.cleanup()
    assert list(tmp_path.iterdir()) == []


def test_a_worker_threads_commit_section_does_not_hold_back_the_main_threads_stop():
    inside, release = threading.Event(), threading.Event()

    def worker() -> None:  # e.g. a glslang batch on a thread pool, making its folder
        with _atomic.commit_section():
            inside.set()
            release.wait(10)

    t = threading.Thread(target=worker)
    t.start()
    try:
        assert inside.wait(10)
        # The signal handler runs on the main thread, outside any section of its own: the
        # stop is raised there at once, not deferred to (and raised in) the worker.
        with pytest.raises(Stopped):
            _atomic.raise_after_commit(Stopped())
    finally:
        release.set()
        t.join()
    assert _atomic._Commit.depth == 0 and _atomic._Commit.pending is None
