"""Offline visualization: a simulated UVMS motion as one self-contained HTML file.

>>> from uvms_pin.viz import export_html
>>> export_html(uvms, trajectory, "motion.html", fps=30)   # doctest: +SKIP

The page embeds meshcat's viewer and plays the motion of the vehicle, the arm and
the claw with meshcat's animation controls, with no Python, server or network
(docs/viz.md).
"""

from uvms_pin.viz.errors import VisualizationError
from uvms_pin.viz.export import RecordedAnimation, export_html, record_animation

__all__ = ["RecordedAnimation", "VisualizationError", "export_html", "record_animation"]
