"""Latest-frame processing: a worker thread and a one-slot mailbox, as AndAR ran its detector.

AndAR (``CameraPreviewHandler``) handed each ``onPreviewFrame`` buffer to a worker only if the
worker was idle, so a slow detector never built a queue and the matrices always described a
recent frame. :class:`LatestFrameProcessor` does the same with a worker thread and a
*one-slot mailbox*: :meth:`~LatestFrameProcessor.submit` (cheap, callable from the camera's
callback thread) puts the frame in the slot, replacing (dropping) a frame still waiting there;
the worker always takes the newest frame. Nothing is ever queued, and every frame is counted
exactly once in :class:`LiveStats`: ``received = processed + failed + dropped + pending +
in_progress`` (``pending`` and ``in_progress`` are 0 or 1) at every instant, whatever
``process`` or the callbacks raise. The difference from AndAR, which dropped the *newcomer*, is
deliberate: the frame processed next is the newest one, never a stale one.

:meth:`android_bridge.live.Bridge.live` builds one over a bridge.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass
from types import TracebackType
from typing import Any, Generic, TypeVar

import numpy as np

from andar_py._io import brief
from andar_py.errors import ConfigError

__all__ = ["STOP_TIMEOUT_S", "LatestFrameProcessor", "LiveStats"]

STOP_TIMEOUT_S = 5.0  # s, how long stop() waits for the frame in progress by default

F = TypeVar("F")
R = TypeVar("R")


@dataclass(frozen=True)
class LiveStats:
    """Frame counts of a :class:`LatestFrameProcessor`.

    ``received = processed + failed + dropped + pending + in_progress`` at every instant (a
    snapshot is taken under the processor's lock), whatever the callbacks raise.

    Attributes
    ----------
    received : int
        Frames handed to :meth:`~LatestFrameProcessor.submit`.
    processed, failed : int
        Frames whose ``process`` returned / raised.
    dropped : int
        Frames replaced in the mailbox by a newer one, or submitted or waiting while stopped.
    pending : int
        Frames waiting in the mailbox (0 or 1).
    busy : bool
        A frame is being processed (``in_progress`` is 1).
    callback_errors : int
        Exceptions raised by ``on_result`` or ``on_error`` (the frame still counts once).
    """

    received: int = 0
    processed: int = 0
    failed: int = 0
    dropped: int = 0
    pending: int = 0
    busy: bool = False
    callback_errors: int = 0

    @property
    def in_progress(self) -> int:
        """1 while a frame is being processed, else 0."""
        return int(self.busy)


def _callable_or_none(name: str, value: Any) -> None:
    if value is not None and not callable(value):
        raise ConfigError(
            f"{name} must be callable or None, got {type(value).__name__!r}", key=name, value=value
        )


def _timeout(value: Any) -> float | None:
    """``value`` as a timeout in seconds (None: wait for ever); ConfigError otherwise."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise ConfigError(
            f"timeout must be a number of seconds or None, got {type(value).__name__!r}",
            key="timeout",
            value=value,
        )
    t = float(value)
    if not t >= 0.0:  # NaN too
        raise ConfigError(f"timeout must be >= 0 s, got {brief(value)}", key="timeout", value=value)
    return t


class LatestFrameProcessor(Generic[F, R]):
    """Process the newest frame on a worker thread; drop (and count) the ones it cannot take.

    Parameters
    ----------
    process : callable ``frame -> result``
        Runs on the worker thread, one frame at a time.
    on_result : callable ``result -> None``, optional
        Called on the worker thread after each successful frame (e.g. to hand the matrices to
        the GL thread and request a render).
    on_error : callable ``exception -> None``, optional
        Called on the worker thread when ``process`` raises; the worker carries on.
    prepare : callable ``frame -> frame``, optional
        Runs in :meth:`submit`, on the caller's thread, before the frame enters the mailbox —
        e.g. a copy, because Android reuses its preview callback buffers. What it raises
        reaches the caller, and the frame is not counted as received.
    name : str
        The worker thread's name.

    Failures never go silent and never break the counts (:class:`LiveStats`): an exception
    from ``process`` fails that frame; one from ``on_result`` or ``on_error`` is counted in
    ``callback_errors``; each is kept in :attr:`last_error`. An exception that is not an
    ``Exception`` (``SystemExit``, ``KeyboardInterrupt``), from ``process`` or a callback, ends
    the worker as :meth:`stop` would, after counting its frame: the waiting frame is dropped,
    :attr:`running` turns False, later frames are dropped, and the exception is kept in
    :attr:`fatal_error` (:meth:`start` clears it and starts a new worker).

    Use as a context manager (``with LatestFrameProcessor(fn) as proc: ...``) or call
    :meth:`start` / :meth:`stop`. Every method is thread-safe.
    """

    def __init__(
        self,
        process: Callable[[F], R],
        *,
        on_result: Callable[[R], None] | None = None,
        on_error: Callable[[BaseException], None] | None = None,
        prepare: Callable[[F], F] | None = None,
        name: str = "andar-live",
    ) -> None:
        if not callable(process):
            raise ConfigError(
                f"process must be callable, got {type(process).__name__!r}", key="process"
            )
        for option, value in (("on_result", on_result), ("on_error", on_error)):
            _callable_or_none(option, value)
        _callable_or_none("prepare", prepare)
        if not isinstance(name, str):
            raise ConfigError(
                f"name must be a string, got {type(name).__name__!r}", key="name", value=name
            )
        self._process = process
        self._on_result = on_result
        self._on_error = on_error
        self._prepare = prepare
        self._name = name
        self._cond = threading.Condition()
        self._slot: list[F] = []  # the one-slot mailbox: empty or one frame
        self._busy = False
        self._stopping = False
        self._thread: threading.Thread | None = None
        self._received = self._processed = self._failed = self._dropped = 0
        self._callback_errors = 0
        self._latest: R | None = None
        self.last_error: BaseException | None = None
        self.fatal_error: BaseException | None = None

    # ---------------------------------------------------------------- lifecycle
    def start(self) -> LatestFrameProcessor[F, R]:
        """Start the worker thread (idempotent while running). Returns self.

        After :meth:`stop` (or a fatal error) a new worker starts, once the old one has
        finished the frame it holds; :attr:`fatal_error` is cleared.
        """
        with self._cond:
            old = self._thread
            if old is not None and old.is_alive() and not self._stopping:
                return self
        if old is not None and old is not threading.current_thread():
            old.join()  # a stopping worker ends after its frame: never two workers at once
        with self._cond:
            if self._thread is not old:  # another thread restarted it meanwhile
                return self
            if old is not None and old.is_alive():  # start() from the stopping worker itself
                return self
            self._stopping = False
            self.fatal_error = None
            self._thread = threading.Thread(target=self._run, name=self._name, daemon=True)
            self._thread.start()
        return self

    def stop(self, timeout: float | None = STOP_TIMEOUT_S) -> bool:
        """Stop the worker: a frame waiting in the mailbox is dropped; the one in progress is
        finished. Returns False if the worker was still busy after ``timeout`` seconds."""
        wait = _timeout(timeout)
        with self._cond:
            self._stop_locked()
            thread = self._thread
        if thread is None or thread is threading.current_thread():
            return True
        thread.join(wait)
        return not thread.is_alive()

    def _stop_locked(self) -> None:
        self._stopping = True
        if self._slot:
            self._slot.clear()
            self._dropped += 1
        self._cond.notify_all()

    @property
    def running(self) -> bool:
        """True between :meth:`start` and :meth:`stop` (False once a fatal error ended it)."""
        with self._cond:
            return self._thread is not None and self._thread.is_alive() and not self._stopping

    def __enter__(self) -> LatestFrameProcessor[F, R]:
        return self.start()

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.stop()

    # ---------------------------------------------------------------- frames
    def submit(self, frame: F) -> bool:
        """Hand over a frame; never blocks on the processing.

        Returns True if the frame went into the mailbox (replacing, and dropping, one that was
        waiting there), False if the processor is stopped (the frame is dropped).
        """
        if self._prepare is not None:
            frame = self._prepare(frame)
        with self._cond:
            self._received += 1
            if self._stopping:
                self._dropped += 1
                return False
            if self._slot:
                self._dropped += 1  # the older waiting frame is never processed
                self._slot[0] = frame
            else:
                self._slot.append(frame)
            self._cond.notify_all()
            return True

    @property
    def stats(self) -> LiveStats:
        """A consistent snapshot of the counters."""
        with self._cond:
            return LiveStats(
                self._received,
                self._processed,
                self._failed,
                self._dropped,
                len(self._slot),
                self._busy,
                self._callback_errors,
            )

    @property
    def latest(self) -> R | None:
        """The most recent successful result, or None."""
        with self._cond:
            return self._latest

    def wait_idle(self, timeout: float | None = None) -> bool:
        """Block until the mailbox is empty and no frame is in progress (or ``timeout`` s).

        Returns True when idle. With the worker stopped and a frame waiting, returns False at
        the timeout.
        """
        wait = _timeout(timeout)
        with self._cond:
            return self._cond.wait_for(lambda: not self._slot and not self._busy, wait)

    # ---------------------------------------------------------------- worker
    def _run(self) -> None:
        while True:
            with self._cond:
                self._cond.wait_for(lambda: self._stopping or bool(self._slot))
                if self._stopping:
                    return
                frame = self._slot.pop()
                self._busy = True
            fatal = self._handle(frame)
            if fatal is not None:
                with self._cond:
                    self.fatal_error = fatal
                    self._stop_locked()
                return

    def _callback(self, callback: Callable[[Any], None] | None, arg: Any) -> BaseException | None:
        """Run a user callback; count and keep what it raises. Returns a fatal exception."""
        if callback is None:
            return None
        try:
            callback(arg)
        except BaseException as exc:  # counted and kept; a fatal one ends the worker
            with self._cond:
                self.last_error = exc
                self._callback_errors += 1
            return None if isinstance(exc, Exception) else exc
        return None

    def _handle(self, frame: F) -> BaseException | None:
        """Process one frame and count it exactly once; returns an exception that ends the
        worker (one that is not an ``Exception``), else None."""
        try:
            result = self._process(frame)
        except BaseException as exc:  # every frame is counted, whatever ends it
            with self._cond:
                self.last_error = exc
            later = self._callback(self._on_error, exc)
            with self._cond:
                self._failed += 1
                self._busy = False
                self._cond.notify_all()
            return exc if not isinstance(exc, Exception) else later
        fatal = self._callback(self._on_result, result)
        with self._cond:
            self._latest = result
            self._processed += 1
            self._busy = False
            self._cond.notify_all()
        return fatal
