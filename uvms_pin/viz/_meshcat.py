"""meshcat, imported once and quietly.

``import meshcat`` also imports its zmq server module, which warns that
``zmq.eventloop.ioloop`` is deprecated. No server is used here (commands are
recorded, see :mod:`uvms_pin.viz.recorder`), so that warning is silenced.
"""

from __future__ import annotations

import warnings

with warnings.catch_warnings():
    warnings.simplefilter("ignore", DeprecationWarning)
    import meshcat
    import meshcat.geometry as geometry

Visualizer = meshcat.Visualizer

__all__ = ["Visualizer", "geometry", "meshcat"]
