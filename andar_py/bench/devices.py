"""Modelled frame costs of every bench effect on every device (``andar bench devices``).

Each effect's bench scene (:func:`andar_py.bench.scenes.bench_scene`) is rendered under each
profile at its display size and the recorded frame costed by
:func:`andar_py.device.estimate`, in both pass orders: every FBO pass before the first draw to
the screen (``fbo_first``, what the planner does on a tiler) and the background first with each
marker's FBO passes just before its objects (``paper``, the paper's application and what the
planner does on an immediate-mode GPU). The row's own figures are those of the order the planner
picks for the device; the other order says what the reordering saves.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from ..device.cost import PAPER_FPS, FrameCost, estimate
from ..profiles import DeviceProfile, load_profile
from ..render import PassOrder
from .calibration import CALIBRATION_EFFECT
from .scenes import EFFECTS, check_effect
from .workloads import Workbench, bench_trace, planned_order

__all__ = ["EffectCost", "price_effects"]


@dataclass(frozen=True)
class EffectCost:
    """One bench effect on one device, in both pass orders.

    Attributes
    ----------
    device, effect : str
    shadows : bool
        Whether the frame had a contact shadow.
    order : str
        The order the planner picks on this device (``cost`` is that order's).
    fbo_first, paper : FrameCost
        The frame in each order.
    fps_paper : float or None
        The paper's figure for this device and effect (reflection only).
    """

    device: str
    effect: str
    shadows: bool
    order: str
    fbo_first: FrameCost
    paper: FrameCost
    fps_paper: float | None

    @property
    def cost(self) -> FrameCost:
        """The frame in the planner's order."""
        return self.fbo_first if self.order == PassOrder.FBO_FIRST.value else self.paper

    @property
    def reorder_saves_ms(self) -> float:
        """What drawing every FBO pass first saves against the paper's order, ms."""
        return self.paper.ms - self.fbo_first.ms

    @property
    def reorder_saves_gpu_ms(self) -> float:
        """The GPU part of :attr:`reorder_saves_ms`, ms."""
        return self.paper.gpu_ms - self.fbo_first.gpu_ms

    def to_json(self) -> dict[str, Any]:
        """The row of ``andar bench devices --json`` (ms rounded to µs)."""
        c, p = self.cost, self.paper
        return {
            "device": self.device,
            "effect": self.effect,
            "shadows": self.shadows,
            "order": self.order,
            "fps_model": round(c.fps, 3),
            "ms": round(c.ms, 3),
            "fps_paper": self.fps_paper,
            "breakdown": {k: round(v, 3) for k, v in c.breakdown.items()},
            "gpu_ms": round(c.gpu_ms, 3),
            "cpu_ms": round(c.cpu_ms, 3),
            "vsync_capped": c.vsync_capped,
            "tracking_ms": round(c.tracking_ms, 3),
            "tracking_fps": round(c.tracking_fps, 3),
            "fps_paper_order": round(p.fps, 3),
            "ms_paper_order": round(p.ms, 3),
            # + 0.0 turns a rounded -0.0 into 0.0
            "reorder_saves_ms": round(self.reorder_saves_ms, 3) + 0.0,
            "reorder_saves_gpu_ms": round(self.reorder_saves_gpu_ms, 3) + 0.0,
            "switches_after_screen_paper_order": p.counts["switches_after_screen"],
        }


def price_effects(
    devices: Sequence[DeviceProfile | str],
    *,
    effects: Sequence[str] = EFFECTS,
    shadows: bool = False,
    bench: Workbench | None = None,
) -> list[EffectCost]:
    """Every effect of ``effects`` on every device of ``devices``, device by device.

    Parameters
    ----------
    devices : sequence of DeviceProfile or str
    effects : sequence of str
        Bench effects (default all of :data:`~andar_py.bench.scenes.EFFECTS`).
    shadows : bool
        Price the frames with the contact shadow pass.
    bench : Workbench, optional
        Renderers to record with (default: one for this call).

    Raises
    ------
    ProfileError
        An unknown device profile (before anything is rendered).
    ConfigError
        An unknown effect (before anything is rendered).
    AndarError
        Whatever the renderer, the shader validator or glslang raised: nothing is priced
        from other numbers.
    """
    profiles = [load_profile(d) for d in devices]
    for effect in effects:  # refuse an unknown effect before minutes of rendering
        check_effect(effect)
    if bench is None:
        with Workbench() as own:
            return price_effects(profiles, effects=effects, shadows=shadows, bench=own)
    rows = []
    for p in profiles:
        planner = planned_order(p)
        for effect in effects:
            costs = {
                o: estimate(bench_trace(effect, p, order=o, shadows=shadows, bench=bench), p)
                for o in PassOrder
            }
            paper_fps = PAPER_FPS.get(p.name) if effect == CALIBRATION_EFFECT else None
            rows.append(
                EffectCost(
                    p.name,
                    effect,
                    bool(shadows),
                    planner.value,
                    costs[PassOrder.FBO_FIRST],
                    costs[PassOrder.PAPER],
                    paper_fps,
                )
            )
    return rows
