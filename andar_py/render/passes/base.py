"""What every pass is: a named step with declared inputs, outputs, shaders and target.

A plan (:func:`andar_py.render.plan.plan`) is a list of pass instances; the renderer runs
them in order against a :class:`~andar_py.render.state.FrameState`. Inputs and outputs are
resource names in the frame state (``"camera"``, ``"ssbb[hiro]"``, ``"cube[hiro]"``,
``"back_normal[glass]"``, ``"back_depth[glass]"``, ``"screen"``), so a plan can be checked
for order without running it.
"""

from __future__ import annotations

import enum
from typing import TYPE_CHECKING, ClassVar

if TYPE_CHECKING:
    from ..state import FrameState

__all__ = ["Pass", "PassTarget"]


class PassTarget(enum.Enum):
    """Where a pass draws."""

    CPU = "cpu"  # no GL work (the SSBB)
    FBO = "fbo"  # an offscreen framebuffer (cube map, back faces)
    SCREEN = "screen"  # the window surface


class Pass:
    """Base of all passes. Subclasses set the class attributes and implement :meth:`run`."""

    kind: ClassVar[str] = "pass"  # short name, e.g. "cube_map"
    target: ClassVar[PassTarget] = PassTarget.CPU
    shaders: ClassVar[tuple[str, ...]] = ()  # program names in glsl_es/programs.yaml
    # Subclasses are frozen dataclasses with a ``subject`` field: the marker or object the
    # pass is for ("" for the background).

    @property
    def name(self) -> str:
        """Label used in pass lists and traces, e.g. ``"cube_map[hiro]"``."""
        subject = getattr(self, "subject", "")
        return f"{self.kind}[{subject}]" if subject else self.kind

    @property
    def inputs(self) -> tuple[str, ...]:
        return ()

    @property
    def outputs(self) -> tuple[str, ...]:
        return ()

    def run(self, state: FrameState) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.name}>"
