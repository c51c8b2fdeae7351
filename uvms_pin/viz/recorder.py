"""A meshcat window that records commands instead of sending them to a server.

``meshcat.Visualizer(window=...)`` accepts any object with a ``send(command)``
method. :class:`CommandRecorder` packs each command the way meshcat's own
window does (``umsgpack.packb(command.lower())``) and keeps the packets in
order; the HTML page replays them in the browser through the viewer's
``handle_command_bytearray``. No zmq server is started.
"""

from __future__ import annotations

from typing import Any, Protocol

import umsgpack

__all__ = ["CommandRecorder", "Command"]


class Command(Protocol):
    """What meshcat's Visualizer sends: an object that lowers to a msgpack-able dict."""

    def lower(self) -> dict[str, Any]:
        """The command as plain data (meshcat's wire format)."""


class CommandRecorder:
    """Records meshcat commands as msgpack packets, in the order they are sent.

    Attributes:
        packets: The packed commands.
    """

    def __init__(self) -> None:
        self.packets: list[bytes] = []

    def send(self, command: Command) -> None:
        """Pack and keep ``command``."""
        self.packets.append(umsgpack.packb(command.lower()))

    @property
    def size(self) -> int:
        """Total size of the packets [bytes]."""
        return sum(len(p) for p in self.packets)

    def __len__(self) -> int:
        return len(self.packets)
