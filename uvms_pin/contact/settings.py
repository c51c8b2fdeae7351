"""The settings of the constrained dynamics: Baumgarte gains and the contact solver's."""

from __future__ import annotations

import math
from dataclasses import dataclass

from uvms_pin.contact.errors import ContactError

__all__ = ["ContactSettings", "DEFAULT_SETTINGS"]


@dataclass(frozen=True)
class ContactSettings:
    """Baumgarte stabilization and solver settings.

    Every constraint is asked ``J a + J_dot v = -kd * e_v - kp * e_p`` (bilateral; for a
    contact the normal row's right side is the same bound, ``>=``): ``e_p`` the position
    error (a weld's ``log6`` of the frame's placement relative to its target, LOCAL;
    an anchor's world offset; a contact's gap along the normal, only when penetrating),
    ``e_v = J v`` its rate. Restitution is 0 (no bounce term).

    Args:
        kp: Baumgarte position gain [1/s^2] (default 100: a 10 rad/s correction).
        kd: Baumgarte velocity gain [1/s] (default 20: critically damped with kp).
        tolerance: The contact solver's absolute tolerance on the complementarity,
            primal and dual residuals [N, m/s^2].
        max_iterations: The contact solver's iteration limit.
        rank_tolerance: A bilateral constraint set whose Jacobian's smallest singular
            value is below this times its largest is refused as redundant.
    """

    kp: float = 100.0
    kd: float = 20.0
    tolerance: float = 1e-10
    max_iterations: int = 2000
    rank_tolerance: float = 1e-9

    def __post_init__(self) -> None:
        for name in ("kp", "kd", "tolerance", "rank_tolerance"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) \
                    or not math.isfinite(value) or value < 0:
                raise ContactError(f"contact settings: {name} must be a finite number >= 0, "
                                   f"got {value!r}")
        if self.tolerance <= 0:
            raise ContactError(f"contact settings: tolerance must be > 0, got {self.tolerance}")
        if isinstance(self.max_iterations, bool) or not isinstance(self.max_iterations, int) \
                or self.max_iterations < 1:
            raise ContactError(f"contact settings: max_iterations must be an integer >= 1, "
                               f"got {self.max_iterations!r}")


DEFAULT_SETTINGS = ContactSettings()
"""The defaults (kp = 100 1/s^2, kd = 20 1/s, tolerance 1e-10, 2000 iterations)."""
