"""Materials: what an object looks like, and hence which render passes it needs.

The renderer maps :class:`MaterialKind` to passes through a table
(:data:`andar_py.render.plan.PASSES_FOR_MATERIAL`), never through ``if`` chains.
Colours are linear RGB triples in [0, 1].
"""

from __future__ import annotations

import enum
import numbers
import sys
from dataclasses import dataclass

from .._io import brief
from ..errors import ConfigError
from .constants import DEFAULT_ETA

__all__ = [
    "DiffuseMaterial",
    "Material",
    "MaterialKind",
    "ReflectionMaterial",
    "RefractionMaterial",
    "schlick_f0",
]

Rgb = tuple[float, float, float]


class MaterialKind(enum.Enum):
    """The closed set of material kinds a scene may use."""

    DIFFUSE = "diffuse"
    REFLECTION = "reflection"
    REFRACTION = "refraction"


def schlick_f0(eta: float) -> float:
    """Reflectance at normal incidence, ((eta - 1) / (eta + 1))^2, for an interface with air.

    ``eta`` is a finite index of refraction > 0; anything else is a ConfigError.
    """
    if (
        isinstance(eta, bool)
        or not isinstance(eta, numbers.Real)
        or not 0.0 < eta <= sys.float_info.max
    ):
        raise ConfigError(
            f"eta must be a finite number > 0, got {brief(eta)}", key="eta", value=eta
        )
    n = float(eta)
    return ((n - 1.0) / (n + 1.0)) ** 2


@dataclass(frozen=True)
class DiffuseMaterial:
    """Lambert shading under a light fixed to the camera (upper left), plus ambient."""

    color: Rgb = (0.8, 0.8, 0.8)
    ambient: float = 0.25  # fraction of the albedo lit regardless of the light direction

    kind = MaterialKind.DIFFUSE


@dataclass(frozen=True)
class ReflectionMaterial:
    """A mirror: the reflected eye ray looks up the cube map folded from the camera frame.

    With ``fresnel`` the reflection is mixed over ``base`` by Schlick's term with
    reflectance ``f0`` at normal incidence, rising to 1 at grazing angles. The default
    ``f0 = 0.8`` is a polished metal (silver and aluminium are 0.9+); lower it (glass and
    lacquer are ~0.04) for a coated look where ``base`` shows face-on.
    """

    tint: Rgb = (1.0, 1.0, 1.0)
    fresnel: bool = False
    f0: float = 0.8
    base: Rgb = (0.12, 0.12, 0.13)
    highlight: float = 0.6  # specular highlight of the camera-fixed light (0: none)

    kind = MaterialKind.REFLECTION


@dataclass(frozen=True)
class RefractionMaterial:
    """Two-interface refraction after Wyman 2005 with index of refraction ``eta``.

    ``fresnel`` mixes in the reflection by Schlick's term (``f0`` defaults to the
    value implied by ``eta``); ``tint`` multiplies the transmitted light.
    """

    eta: float = DEFAULT_ETA
    tint: Rgb = (1.0, 1.0, 1.0)
    fresnel: bool = False
    f0: float | None = None
    highlight: float = 0.6  # specular highlight of the camera-fixed light (0: none)

    kind = MaterialKind.REFRACTION

    @property
    def reflectance(self) -> float:
        """F0 actually used: ``f0`` if given, else :func:`schlick_f0` of ``eta``."""
        return schlick_f0(self.eta) if self.f0 is None else self.f0


Material = DiffuseMaterial | ReflectionMaterial | RefractionMaterial
