"""Guards shared by the hard-case and fuzz tests: a hang alarm and the "only AndarError" rule."""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Callable, Iterator
from typing import Any

from andar_py.errors import AndarError

# Wall-clock limit for one parser call on one fuzzed input, s. Generous for a loaded 2-core
# machine; a parser that needs longer on a few hundred bytes has a runaway loop.
PARSE_LIMIT_S = 5.0


class Hang(AssertionError):
    """A call ran past its time limit (raised by :func:`time_limit`)."""


@contextlib.contextmanager
def time_limit(seconds: float = PARSE_LIMIT_S, what: str = "call") -> Iterator[None]:
    """Fail with :class:`Hang` if the body runs longer than ``seconds`` (SIGALRM, main thread)."""
    if threading.current_thread() is not threading.main_thread():  # pragma: no cover
        yield
        return

    def _on_alarm(signum: int, frame: Any) -> None:
        raise Hang(f"{what} did not finish within {seconds} s (hang or runaway loop)")

    old = signal.signal(signal.SIGALRM, _on_alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def only_andar_errors(
    fn: Callable[..., Any],
    *args: Any,
    names: tuple[str, ...] = (),
    limit_s: float = PARSE_LIMIT_S,
    **kwargs: Any,
) -> Any:
    """Call ``fn``; let it succeed or raise an :class:`AndarError` whose message is one line
    mentioning at least one of ``names`` (the file, key or value). Any other exception, or a
    call that runs past ``limit_s``, fails the test. Returns the result, or the AndarError."""
    try:
        with time_limit(limit_s, what=getattr(fn, "__qualname__", repr(fn))):
            return fn(*args, **kwargs)
    except AndarError as exc:
        msg = str(exc)
        assert msg.strip(), f"{type(exc).__name__} with an empty message"
        if names:
            assert any(n in msg for n in names), (
                f"{type(exc).__name__} message does not name any of {names!r}: {msg!r}"
            )
        return exc
