"""The body table packed into stacked arrays for vectorized evaluation."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hydrodynamics import StripSet
from hydrodynamics.line_drag import SegmentSet
from uvms_pin.model import BodyTable

__all__ = ["BodyArrays"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class BodyArrays:
    """Per-body parameters stacked over the n bodies of a table (link frames).

    Attributes:
        frame_ids: Pinocchio frame of each body, length n.
        mass: Rigid mass [kg], shape (n,).
        com_L: Center of gravity [m], shape (n, 3).
        volume: Displaced volume [m^3], shape (n,).
        cob_L: Center of buoyancy [m], shape (n, 3).
        added_mass_L: Added mass at the link origin, shape (n, 6, 6).
        strips: All drag strips, concatenated.
        strip_body: Index of the body of each strip, shape (N,).
        segments: All closed-form drag lines (two-axis cuboids), concatenated.
        segment_body: Index of the body of each segment, shape (N_s,).
        linear_damping_L: D_L of the damping law per body, shape (n, 6, 6)
            (:mod:`hydrodynamics.damping`; zeros for bodies without one).
        quadratic_damping_L: Q of the damping law per body, shape (n, 6, 6).
        forward_speed_damping_L: D_LFS of the damping law per body, shape (n, 6, 6).
    """

    frame_ids: tuple[int, ...]
    mass: FloatArray
    com_L: FloatArray
    volume: FloatArray
    cob_L: FloatArray
    added_mass_L: FloatArray
    strips: StripSet
    strip_body: NDArray[np.intp]
    segments: SegmentSet
    segment_body: NDArray[np.intp]
    linear_damping_L: FloatArray
    quadratic_damping_L: FloatArray
    forward_speed_damping_L: FloatArray

    @staticmethod
    def from_table(table: BodyTable) -> BodyArrays:
        """Pack ``table`` (its frame ids refer to the model it was built for)."""
        rows = table.rows
        return BodyArrays(
            frame_ids=tuple(r.frame_id for r in rows),
            mass=np.array([r.mass for r in rows]),
            com_L=np.array([r.com_L for r in rows]).reshape(-1, 3),
            volume=np.array([r.volume for r in rows]),
            cob_L=np.array([r.center_of_buoyancy_L for r in rows]).reshape(-1, 3),
            added_mass_L=np.array([r.added_mass_L for r in rows]).reshape(-1, 6, 6),
            strips=StripSet.concatenate([r.hydro.strips for r in rows]),
            strip_body=np.concatenate(
                [np.full(len(r.hydro.strips), i, dtype=np.intp) for i, r in enumerate(rows)]
                or [np.zeros(0, dtype=np.intp)]
            ),
            segments=SegmentSet.concatenate([r.hydro.segments for r in rows]),
            segment_body=np.concatenate(
                [np.full(len(r.hydro.segments), i, dtype=np.intp) for i, r in enumerate(rows)]
                or [np.zeros(0, dtype=np.intp)]
            ),
            linear_damping_L=np.array([r.hydro.linear_damping_L for r in rows]).reshape(-1, 6, 6),
            quadratic_damping_L=np.array(
                [r.hydro.quadratic_damping_L for r in rows]
            ).reshape(-1, 6, 6),
            forward_speed_damping_L=np.array(
                [r.hydro.forward_speed_damping_L for r in rows]
            ).reshape(-1, 6, 6),
        )

    @property
    def has_damping_law(self) -> bool:
        """True when any body has a non-zero damping-law matrix."""
        return bool(
            np.any(self.linear_damping_L)
            or np.any(self.quadratic_damping_L)
            or np.any(self.forward_speed_damping_L)
        )

    @property
    def n(self) -> int:
        """Number of bodies."""
        return len(self.frame_ids)
