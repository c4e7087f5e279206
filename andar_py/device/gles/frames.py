"""A frame's lifecycle on a DeviceContext: begin, the trace so far, end; current context; release.

Fragment counts come from samples-passed queries. A draw may leave its query pending
(``draw(..., count=False)``): reading a query right after its draw makes the driver finish
the whole frame so far, once per draw, so pending counts are read only when the trace is
(:attr:`FrameMixin.trace`, :meth:`FrameMixin.end_frame`).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from ...errors import RenderError
from ..trace import Draw, FrameTrace, TraceBuilder
from ._base import DeviceBase

__all__ = ["FrameMixin", "release_query"]


def release_query(query: Any) -> None:
    """Release a samples-passed query where moderngl's Query has ``release`` (5.13 has not)."""
    release = getattr(query, "release", None)
    if release is not None:
        release()


class _ReleasedContext:
    """Stands in for the moderngl context of a released DeviceContext: any use is an error."""

    def __init__(self, owner: str) -> None:
        self._owner = owner

    def __getattr__(self, name: str) -> Any:
        raise RenderError(
            f"ctx.{name}: the GL context of {self._owner} was released with it; create a new "
            "DeviceContext (or Renderer)"
        )


class FrameMixin(DeviceBase):
    """begin_frame / trace / end_frame, make_current and release (see the module docstring)."""

    _own_ctx: bool

    def _meta(self) -> dict[str, Any]:
        return {
            "device": self.profile.name,
            "mode": self.mode.value,
            "size": tuple(self.size),
            "depth_bits": self.profile.depth_bits,
        }

    @property
    def trace(self) -> FrameTrace:
        """The events recorded since :meth:`begin_frame` (a snapshot)."""
        self._live("trace")
        self._resolve_pending()
        return self._builder.build()

    def _resolve_pending(self) -> None:
        """Read the deferred samples-passed queries into their draw events."""
        pending, self._pending = self._pending, []
        for index, query in pending:
            try:
                event = self._builder.events[index]
                if isinstance(event, Draw):
                    self._builder.events[index] = replace(event, fragments=int(query.samples))
            finally:
                release_query(query)

    def begin_frame(self, **meta: Any) -> None:
        """Start a new trace. ``meta`` (e.g. ``camera_size=(640, 480)``) is stored with it.

        The currently bound framebuffer stays bound; a bind event for it is recorded first so
        the trace is self-contained.
        """
        self.make_current()
        self._resolve_pending()
        self._builder = TraceBuilder({**self._meta(), **meta})
        self._programs_bound = None
        self._record_bind(self._bound)

    def end_frame(self) -> FrameTrace:
        """Finish the frame (``ctx.finish()``) and return its trace; a new one begins."""
        self._live("end_frame()")
        self.ctx.finish()
        self._resolve_pending()
        out = self._builder.build()
        self._builder = TraceBuilder(self._meta())
        self._programs_bound = None
        return out

    def make_current(self) -> None:
        """Make this object's GL context the calling thread's current one.

        GL calls go to whichever context is current, and creating a second standalone
        context (a second :class:`DeviceContext` or ``Renderer``) makes that one current:
        without this, the first would draw into the second's objects. :meth:`begin_frame`
        and :meth:`release` call it, so a frame's calls always reach their own context.
        """
        self._live("make_current()")
        self.ctx.__enter__()
        # Another DeviceContext on the same moderngl context may have bound its own target.
        self._use(self._bound)

    def release(self) -> None:
        """Release every GL object made here (and the context if this object created it).

        Releasing twice does nothing; any other call after it raises RenderError.
        """
        if self._released:
            return
        self.make_current()
        try:
            # moderngl re-binds the "current" framebuffer after creating others: make it the
            # context's default one, not one of ours that is about to be deleted.
            self.ctx.detect_framebuffer(0).use()
        except Exception:  # no default framebuffer to park on: nothing to protect
            pass
        for _index, query in self._pending:
            release_query(query)
        self._pending.clear()
        for obj in self._owned:
            try:
                obj.release()
            except Exception:  # already released with its owner
                pass
        self._owned.clear()
        if self._own_ctx:
            self.ctx.release()
        self._released = True
        self.ctx = _ReleasedContext(f"DeviceContext({self.profile.name!r})")

    def __exit__(self, *exc: object) -> None:
        self.release()
