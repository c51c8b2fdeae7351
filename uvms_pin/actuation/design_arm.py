"""The design arm of Table 40.1 as a model preset: the 650 mm arm the actuators are sized for.

Table 40.2's simulation links are 50 mm long (150 mm of arm) while Table 40.1's
arm is 650 mm long. :func:`design_arm_preset` stretches the paper preset to the
design length: the shoulder link (Link-1) and the claw are kept, the upper arm
(Link-2) and the forearm (Link-3+4) share the rest equally, so that shoulder
link + upper arm + forearm + jaw length = ``arm_length``; the links keep the
40 mm radius and the mass per length of Table 40.2 (3.2 kg/m). No arm mass for
the design arm is given by the paper; this keeps its only data.
"""

from __future__ import annotations

from uvms_pin.actuation.errors import ActuationError
from uvms_pin.presets.preset import PAPER_PRESET, CylinderLink, UVMSPreset

__all__ = ["design_arm_preset"]


def _stretch(link: CylinderLink, length: float) -> CylinderLink:
    return CylinderLink(length, link.radius, link.mass / link.length * length)


def design_arm_preset(base: UVMSPreset = PAPER_PRESET) -> UVMSPreset:
    """``base`` with the upper arm and forearm stretched to the design length.

    Args:
        base: The preset to stretch (default: the paper's).

    Returns:
        A preset named ``"<base>-design-arm"`` whose arm, from the shoulder axis
        to the jaw tips, is ``base.arm_length`` long.

    Raises:
        ActuationError: when ``arm_length`` leaves no length for the two links.
    """
    rest = base.arm_length - base.link1.length - base.jaw_size[0]
    if rest <= 0.0:
        raise ActuationError(
            f"arm_length {base.arm_length!r} m leaves no room for the upper arm and forearm "
            f"(shoulder link {base.link1.length!r} m, jaws {base.jaw_size[0]!r} m)")
    half = rest / 2.0
    return base.replace(name=f"{base.name}-design-arm", link2=_stretch(base.link2, half),
                        link34=_stretch(base.link34, half))
