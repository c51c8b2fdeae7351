"""Thruster layouts of the bundled models, and the T200 thrust curve they use.

* :data:`T200_16V`: the Blue Robotics T200's force as a function of its normalized
  command (ESC pulse ``(pwm - 1500 us) / 400 us``, -1 .. 1) at 16 V. **An
  approximation**: its end points are Blue Robotics' published maximum thrust at
  16 V (T200 technical details: 5.25 kgf forward, 4.1 kgf reverse, 1 kgf =
  9.80665 N); the points in between follow the shape of their published
  performance chart (about quadratic in the command, a dead band of about +-25 us
  around 1500 us) read approximately, not their data table. Replace it with the
  measured table (``blue-robotics-t200-public-performance-data``) where accuracy
  matters.
* :func:`bluerov2_heavy_thrusters`: the BlueROV2 Heavy's 8 T200s, 4 vectored
  horizontal and 4 vertical. Positions and directions from the gz-sim model
  ``models/bluerov2_heavy/model.sdf`` of clydemcqueen/bluerov2_gz (which cites
  ardusub.com's frame page): thruster k at ``<link name="thrusterk"><pose>``, its
  direction of positive thrust the joint axis ``0 0 -1`` of ``thrusterk_joint``
  turned by that pose's rpy. Those poses are in the gz model's ``base_link`` (FLU,
  like the vehicle frame {0} here); the two origins may differ by a few cm
  (assumed equal).
* :func:`paper_four_thrusters`: a 4-thruster layout for the paper's vehicle (the
  0.7 x 0.5 x 0.5 m box of Table 40.2). **An assumption**: the paper gives none.
  Two horizontal thrusters at the stern corners push along +x (surge, yaw), two
  vertical ones on the sides push along +z (heave, roll); sway and pitch are not
  actuated (allocation then finds the closest wrench). Each is a T200 at 16 V.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence

from uvms_pin.presets.preset import PresetError
from uvms_pin.readers.thrusters import ThrustCurve, ThrusterSpec, thruster_xml

__all__ = [
    "KGF",
    "T200_16V",
    "LAYOUTS",
    "bluerov2_heavy_thrusters",
    "paper_four_thrusters",
    "thruster_layout",
    "add_thrusters",
]

KGF = 9.80665
"""One kilogram-force [N]."""

T200_16V = ThrustCurve(
    command=(-1.0, -0.75, -0.5, -0.25, -0.0625, 0.0625, 0.25, 0.5, 0.75, 1.0),
    thrust=tuple(KGF * f for f in (-4.10, -2.90, -1.60, -0.45, -0.005, 0.005, 0.55, 2.00,
                                   3.70, 5.25)),
    source="approximation of Blue Robotics' T200 chart at 16 V (ends: 5.25 kgf / -4.1 kgf)",
)
"""T200 at 16 V: normalized command -> thrust [N] (an approximation, module docstring)."""

_S = math.sqrt(0.5)

_BLUEROV2_HEAVY = (
    # name, xyz in {0} [m], direction (the SDF joint axis turned by the link pose's rpy)
    ("thruster1", (0.14, -0.092, 0.0), (-_S, -_S, 0.0)),
    ("thruster2", (0.14, 0.092, 0.0), (-_S, _S, 0.0)),
    ("thruster3", (-0.14, -0.092, 0.0), (_S, -_S, 0.0)),
    ("thruster4", (-0.14, 0.092, 0.0), (_S, _S, 0.0)),
    ("thruster5", (0.118, -0.215, 0.064), (0.0, 0.0, -1.0)),
    ("thruster6", (0.118, 0.215, 0.064), (0.0, 0.0, -1.0)),
    ("thruster7", (-0.118, -0.215, 0.064), (0.0, 0.0, -1.0)),
    ("thruster8", (-0.118, 0.215, 0.064), (0.0, 0.0, -1.0)),
)


def bluerov2_heavy_thrusters(link: str = "vehicle") -> tuple[ThrusterSpec, ...]:
    """The BlueROV2 Heavy's 8 T200s at 16 V on ``link`` (sources: module docstring)."""
    return tuple(ThrusterSpec(name, link, xyz, axis, -1.0, 1.0, T200_16V)
                 for name, xyz, axis in _BLUEROV2_HEAVY)


def paper_four_thrusters(link: str = "vehicle",
                         size: tuple[float, float, float] = (0.7, 0.5, 0.5)
                         ) -> tuple[ThrusterSpec, ...]:
    """An assumed 4-thruster layout on the paper's box vehicle (module docstring).

    Args:
        link: The vehicle link.
        size: Box size (x, y, z) [m] (Table 40.2: 0.7 x 0.5 x 0.5).
    """
    lx, ly, _ = (0.5 * s for s in size)
    return (
        ThrusterSpec("stern_port", link, (-lx, ly, 0.0), (1.0, 0.0, 0.0), -1.0, 1.0, T200_16V),
        ThrusterSpec("stern_starboard", link, (-lx, -ly, 0.0), (1.0, 0.0, 0.0), -1.0, 1.0,
                     T200_16V),
        ThrusterSpec("vertical_port", link, (0.0, ly, 0.0), (0.0, 0.0, 1.0), -1.0, 1.0,
                     T200_16V),
        ThrusterSpec("vertical_starboard", link, (0.0, -ly, 0.0), (0.0, 0.0, 1.0), -1.0, 1.0,
                     T200_16V),
    )


LAYOUTS = {"bluerov2-heavy-8": bluerov2_heavy_thrusters, "paper-4": paper_four_thrusters}
"""Layout name -> function of the vehicle link (``uvms urdf --thrusters``)."""


def thruster_layout(name: str, link: str = "vehicle") -> tuple[ThrusterSpec, ...]:
    """The named layout (:data:`LAYOUTS`) on ``link``."""
    try:
        return LAYOUTS[name](link)
    except KeyError:
        raise PresetError(f"unknown thruster layout {name!r}; one of "
                          f"{', '.join(sorted(LAYOUTS))}") from None


def add_thrusters(urdf_text: str, specs: Sequence[ThrusterSpec]) -> str:
    """``urdf_text`` with ``<thruster>`` elements for ``specs`` before ``</robot>``.

    The rest of the text is kept as it is; the loader checks the links exist.
    """
    end = urdf_text.rfind("</robot>")
    if end < 0:
        raise PresetError("the URDF text has no closing </robot>")
    lines = "".join("  " + ET.tostring(thruster_xml(s), encoding="unicode") + "\n"
                    for s in specs)
    return urdf_text[:end] + lines + urdf_text[end:]
