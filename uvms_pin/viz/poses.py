"""World poses of the links along a motion, from the Pinocchio frames.

Every URDF link is a BODY frame of the Pinocchio model, also the links that
Pinocchio's parser lumped into their parent (fixed joints) and those that
``pinocchio.buildReducedModel`` merged when their joint was locked: in the
bundled model ``jaw_fixed`` and ``jaw_moving`` ride on the wrist joint. The pose
of link L in the world frame W is ``data.oMf[frame of L]`` after
``pinocchio.framesForwardKinematics``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from uvms_pin.errors import ModelMismatchError

__all__ = ["LinkPoses", "link_frame_ids", "link_poses"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class LinkPoses:
    """Poses of some links at F instants.

    Attributes:
        links: Link names, (L,).
        p_WL: Link origins in W [m], (F, L, 3).
        quat_WL: Link orientations in W, unit quaternions (x, y, z, w), (F, L, 4);
            the sign is chosen continuous in time (``quat[k] . quat[k-1] >= 0``).
    """

    links: tuple[str, ...]
    p_WL: FloatArray
    quat_WL: FloatArray


def link_frame_ids(model: pin.Model, links: Sequence[str]) -> list[int]:
    """The BODY frame id of each link.

    Raises:
        ModelMismatchError: when the model has no BODY frame of that name.
    """
    ids = []
    for name in links:
        fid = model.getFrameId(name, pin.FrameType.BODY)
        if fid >= model.nframes:
            raise ModelMismatchError(f"the model has no body frame for the link '{name}'")
        ids.append(int(fid))
    return ids


def link_poses(model: pin.Model, links: Sequence[str], q: FloatArray) -> LinkPoses:
    """World poses of ``links`` at each configuration of ``q``.

    Args:
        model: Pinocchio model (floating base).
        links: Names of URDF links.
        q: Configurations, (F, nq).

    Returns:
        The poses, frame by frame.
    """
    ids = link_frame_ids(model, links)
    data = model.createData()
    frames = q.shape[0]
    p_WL = np.empty((frames, len(ids), 3))
    quat_WL = np.empty((frames, len(ids), 4))
    for k in range(frames):
        pin.framesForwardKinematics(model, data, q[k])
        for j, fid in enumerate(ids):
            oMf = data.oMf[fid]
            p_WL[k, j] = oMf.translation
            quat_WL[k, j] = pin.Quaternion(oMf.rotation).coeffs()
    if frames > 1:
        # q and -q are the same rotation: keep neighbours in one hemisphere so that
        # the viewer's interpolation between keys takes the short way.
        dots = np.einsum("kli,kli->kl", quat_WL[1:], quat_WL[:-1])
        flips = np.cumprod(np.where(dots < 0.0, -1.0, 1.0), axis=0)
        quat_WL[1:] *= flips[:, :, None]
    return LinkPoses(links=tuple(links), p_WL=p_WL, quat_WL=quat_WL)
