"""Pose smoothing: a One Euro filter on translation and rotation.

Marker poses jitter by a fraction of a degree from frame to frame (image noise on the corners);
the jitter is inherent and smoothing trades it for lag (ARToolKit maintainers, plattysoft/
ArToolKitJpctBaseLib#13; ARToolKit5 ships a plain low-pass, ``arFilterTransMat.c``). The One Euro
filter (Casiez, Roussel & Vogel, CHI 2012) adapts the trade: a low cut-off while the marker is
still (no jitter) and a higher one as it moves (little lag).

Rotation is filtered as a rotation vector relative to the last filtered rotation, so it never
leaves SO(3) and never wraps; translation per component in mm. Everything is deterministic in
the timestamps given; no NaN can come out of finite input.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from ..errors import ConfigError

__all__ = ["MIN_CUTOFF_HZ", "OneEuroPoseFilter"]

MIN_CUTOFF_HZ = 1.0  # Hz, cut-off while still
BETA_TRANSLATION = 0.02  # 1/mm: cut-off increase per mm/s of speed
BETA_ROTATION = 0.5  # 1/rad: cut-off increase per rad/s of angular speed
DERIVATIVE_CUTOFF_HZ = 1.0  # Hz, cut-off of the speed estimate


def _alpha(cutoff_hz: float, dt_s: float) -> float:
    tau = 1.0 / (2.0 * math.pi * cutoff_hz)
    return 1.0 / (1.0 + tau / dt_s)


@dataclass
class _State:
    t_s: float
    rotation: np.ndarray
    translation: np.ndarray
    d_translation: np.ndarray
    d_angle: float


class OneEuroPoseFilter:
    """One Euro filter for marker poses, one state per marker name.

    Parameters
    ----------
    min_cutoff_hz : float
        Cut-off frequency at rest, Hz (lower: smoother, more lag).
    beta_translation : float
        Cut-off increase per mm/s of translation speed.
    beta_rotation : float
        Cut-off increase per rad/s of angular speed.
    d_cutoff_hz : float
        Cut-off of the speed estimates, Hz.
    """

    def __init__(
        self,
        min_cutoff_hz: float = MIN_CUTOFF_HZ,
        beta_translation: float = BETA_TRANSLATION,
        beta_rotation: float = BETA_ROTATION,
        d_cutoff_hz: float = DERIVATIVE_CUTOFF_HZ,
    ) -> None:
        for name, v in (
            ("min_cutoff_hz", min_cutoff_hz),
            ("beta_translation", beta_translation),
            ("beta_rotation", beta_rotation),
            ("d_cutoff_hz", d_cutoff_hz),
        ):
            try:
                ok = math.isfinite(float(v)) and float(v) >= 0.0
            except (TypeError, ValueError):
                ok = False
            if not ok or (name.endswith("_hz") and float(v) <= 0.0):
                raise ConfigError(f"{name} must be a finite number > 0 (>= 0 for beta), got {v!r}")
        self.min_cutoff_hz = float(min_cutoff_hz)
        self.beta_translation = float(beta_translation)
        self.beta_rotation = float(beta_rotation)
        self.d_cutoff_hz = float(d_cutoff_hz)
        self._state: dict[str, _State] = {}

    def reset(self, name: str | None = None) -> None:
        """Forget one marker's history (or every marker's)."""
        if name is None:
            self._state.clear()
        else:
            self._state.pop(name, None)

    def __call__(
        self, name: str, rotation: np.ndarray, translation: np.ndarray, t_s: float
    ) -> tuple[np.ndarray, np.ndarray]:
        """Filter one marker's pose at time ``t_s`` (seconds, increasing).

        Parameters
        ----------
        rotation : (3, 3) float64
        translation : (3,) float64, mm

        Returns
        -------
        rotation : (3, 3) float64
        translation : (3,) float64
        """
        rot = np.asarray(rotation, dtype=np.float64)
        tr = np.asarray(translation, dtype=np.float64).reshape(3)
        st = self._state.get(name)
        if st is None or not t_s > st.t_s:
            self._state[name] = _State(float(t_s), rot.copy(), tr.copy(), np.zeros(3), 0.0)
            return rot.copy(), tr.copy()
        dt = float(t_s) - st.t_s
        # Translation.
        dx = (tr - st.translation) / dt
        a_d = _alpha(self.d_cutoff_hz, dt)
        d_tr = st.d_translation + a_d * (dx - st.d_translation)
        cut = self.min_cutoff_hz + self.beta_translation * float(np.linalg.norm(d_tr))
        new_tr = st.translation + _alpha(cut, dt) * (tr - st.translation)
        # Rotation: the step from the filtered rotation, as a rotation vector, scaled down.
        delta = rot @ st.rotation.T
        rvec, _ = cv2.Rodrigues(delta)
        angle = float(np.linalg.norm(rvec))
        d_ang = st.d_angle + a_d * (angle / dt - st.d_angle)
        cut_r = self.min_cutoff_hz + self.beta_rotation * d_ang
        step, _ = cv2.Rodrigues(rvec * _alpha(cut_r, dt))
        new_rot = step @ st.rotation
        u, _, vt = np.linalg.svd(new_rot)  # keep it exactly orthonormal over long runs
        new_rot = u @ vt
        if not (np.all(np.isfinite(new_rot)) and np.all(np.isfinite(new_tr))):
            new_rot, new_tr = rot.copy(), tr.copy()
            d_tr, d_ang = np.zeros(3), 0.0
        self._state[name] = _State(float(t_s), new_rot, new_tr, d_tr, d_ang)
        return new_rot.copy(), new_tr.copy()
