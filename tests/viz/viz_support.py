"""Shared trajectories and an independent decoder of the exported HTML (tests only)."""

from __future__ import annotations

import base64
import functools
import json
import re
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import umsgpack

from hydrodynamics import Fluid

import models

COMMANDS_ID = "uvms-commands"
ARM_AMPLITUDE = [0.8, 1.2, 0.9, 1.5]


@functools.cache
def bundled_with_current():
    """The bundled UVMS in a 0.3 m/s current along x and y (W)."""

    return models.uvms(fluid=Fluid(current=(0.3, 0.2, 0.0)))


@functools.cache
def simulated_trajectory():
    """A real simulation: the arm swings out and back while the vehicle floats, 3 s."""
    from uvms_pin.sim import QuinticWaypoints, simulate

    uvms = bundled_with_current()
    motion = QuinticWaypoints.back_and_forth(ARM_AMPLITUDE, start=0.2, move_time=1.2)
    return simulate(uvms, uvms.neutral(), None, 3.0, motion=motion, output_dt=0.05)


def kinematic_trajectory(uvms, t, joints, p_W=None, yaw=None):
    """A Trajectory with given joint angles (N, n) and optional vehicle path and yaw."""
    from uvms_pin.sim import Trajectory

    t = np.asarray(t, dtype=float)
    n = len(t)
    q = np.tile(uvms.neutral(), (n, 1))
    q[:, 7:] = joints
    if p_W is not None:
        q[:, :3] = p_W
    if yaw is not None:
        q[:, 5] = np.sin(0.5 * np.asarray(yaw))
        q[:, 6] = np.cos(0.5 * np.asarray(yaw))
    zeros = np.zeros((n, uvms.nv))
    return Trajectory(t=t, q=q, v=zeros, a=zeros.copy(), tau=zeros.copy(),
                      kinetic_energy=np.zeros(n), potential_energy=np.zeros(n),
                      meta={"joint_names": list(uvms.joint_names)})


class _Scripts(HTMLParser):
    """Collects <script> elements (attributes and text) and every src/href attribute."""

    def __init__(self):
        super().__init__()
        self.scripts: list[tuple[dict, str]] = []
        self.links: list[tuple[str, str, str]] = []
        self.tags: set[str] = set()
        self._current: dict | None = None
        self._text: list[str] = []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        self.tags.add(tag)
        for key in ("src", "href", "data", "action", "poster"):
            if key in attrs:
                self.links.append((tag, key, attrs[key] or ""))
        if tag == "script":
            self._current, self._text = attrs, []

    def handle_data(self, data):
        if self._current is not None:
            self._text.append(data)

    def handle_endtag(self, tag):
        if tag == "script" and self._current is not None:
            self.scripts.append((self._current, "".join(self._text)))
            self._current = None


def parse_page(text: str) -> _Scripts:
    parser = _Scripts()
    parser.feed(text)
    parser.close()
    return parser


def decode_commands(html_text: str) -> list[dict]:
    """The meshcat commands embedded in a page, in order (msgpack ext kept as Ext)."""
    page = parse_page(html_text)
    blobs = [text for attrs, text in page.scripts if attrs.get("id") == COMMANDS_ID]
    assert len(blobs) == 1, "the page must hold exactly one command block"
    return [umsgpack.unpackb(base64.b64decode(item)) for item in json.loads(blobs[0])]


def float32(ext) -> np.ndarray:
    """A msgpack Float32Array extension (type 0x17) as a numpy array."""
    assert isinstance(ext, umsgpack.Ext) and ext.type == 0x17, ext
    return np.frombuffer(ext.data, dtype="<f4").astype(float)


def commands_by_type(commands, kind):
    return [c for c in commands if c["type"] == kind]


def set_objects(commands) -> dict[str, dict]:
    return {c["path"]: c["object"] for c in commands_by_type(commands, "set_object")}


def transforms(commands) -> dict[str, np.ndarray]:
    """Last static transform per path, as a 4x4 matrix (meshcat sends column-major)."""
    out = {}
    for c in commands_by_type(commands, "set_transform"):
        out[c["path"]] = np.array(c["matrix"], dtype=float).reshape(4, 4).T
    return out


def animation_tracks(command) -> dict[str, dict]:
    """path -> {'fps', 'times' (s), 'position' (F,3), 'quaternion' (F,4)}."""
    out = {}
    for item in command["animations"]:
        clip = item["clip"]
        entry = {"fps": clip["fps"]}
        for track in clip["tracks"]:
            times = float32(track["times"]) / clip["fps"]
            values = float32(track["values"])
            if track["name"] == ".position":
                assert track["type"] == "vector3"
                entry["position"] = values.reshape(-1, 3)
            else:
                assert track["name"] == ".quaternion" and track["type"] == "quaternion"
                entry["quaternion"] = values.reshape(-1, 4)
            entry.setdefault("times", times)
            np.testing.assert_array_equal(entry["times"], times)
        out[item["path"]] = entry
    return out


URL = re.compile(r"(?:https?|wss?|ftp)://[A-Za-z0-9.-]+", re.IGNORECASE)


def leading_comment(text: str) -> tuple[str, str]:
    """(the license comment after the doctype, the rest of the page)."""
    start = text.index("<!--")
    end = text.index("-->", start) + 3
    return text[start:end], text[:start] + text[end:]


def mesh_stl(path: Path) -> bytes:
    """Write a binary STL of one triangle and return its bytes."""
    header = b"uvms-pin test mesh".ljust(80, b" ")
    tri = np.array([0, 0, 1, 0, 0, 0, 0.1, 0, 0, 0, 0.1, 0], dtype="<f4").tobytes()
    data = header + np.uint32(1).tobytes() + tri + b"\x00\x00"
    path.write_bytes(data)
    return data
