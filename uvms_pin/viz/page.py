r"""The self-contained HTML page: meshcat's viewer script and the recorded commands.

Layout of the page, in order:

1. an HTML comment with the viewer script's license notices (three.js and the
   other bundled libraries are MIT/BSD licensed and ask for their notices);
2. the viewer script ``meshcat/viewer/dist/main.min.js`` of the installed meshcat
   package, inlined in a ``<script>`` element (about 0.85 MB);
3. the recorded commands, a JSON array of base64 strings (one msgpack packet
   each) in a ``<script type="application/json" id="uvms-commands">`` element;
4. a short bootstrap script that creates ``MeshCat.Viewer``, decodes each packet
   and hands it to ``viewer.handle_command_bytearray`` in order, synchronously.

Every text from the model (link, joint and robot names) is escaped for where it
lands: :func:`html.escape` in the title and caption, and :func:`script_json` in the
JSON of a ``<script>`` element (``<``, ``>``, ``&``, U+2028 and U+2029 written as
``\uXXXX`` escapes, so that no name like ``<!--<script>`` can end or swallow the
element and blank the page).

Nothing is fetched: no ``src``/``href`` to another file or host, no server
(meshcat's ``static_html()`` needs its zmq server to collect the scene; this page
is written from the recorded commands instead).

The page understands one URL fragment: ``page.html#t=2.5`` opens the animation
paused at 2.5 s (used by the browser test; handy to share a moment of a motion).
"""

from __future__ import annotations

import base64
import html
import json
from collections.abc import Sequence
from importlib import resources
from pathlib import Path

from uvms_pin.viz.errors import VisualizationError

__all__ = [
    "COMMANDS_ELEMENT_ID",
    "OVERLAY_ELEMENT_ID",
    "build_page",
    "script_json",
    "viewer_script",
    "viewer_script_path",
]

COMMANDS_ELEMENT_ID = "uvms-commands"
"""Id of the ``<script type="application/json">`` element that holds the commands."""
OVERLAY_ELEMENT_ID = "uvms-overlay-data"
"""Id of the JSON element with the overlay table (:mod:`uvms_pin.viz.overlay`)."""

_BOOTSTRAP = """
(function () {
  "use strict";
  var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
  var packets = JSON.parse(document.getElementById("%(commands_id)s").textContent);
  packets.forEach(function (text) {
    var raw = atob(text);
    var bytes = new Uint8Array(raw.length);
    for (var i = 0; i < raw.length; i++) { bytes[i] = raw.charCodeAt(i); }
    viewer.handle_command_bytearray(bytes);
  });
  if (%(show_controls)s) {
    viewer.gui.open();
    var scene = viewer.gui.__folders && viewer.gui.__folders["Scene"];
    if (scene) { scene.close(); }
  }
  function seekFromHash() {
    var match = /(?:^#|&)t=([-+0-9.eE]+)/.exec(window.location.hash);
    if (!match || !viewer.animator.actions.length) { return; }
    var animator = viewer.animator;
    var t = Math.max(0, Math.min(animator.duration, parseFloat(match[1])));
    animator.play();
    animator.pause();
    animator.seek(t);
    animator.display_progress(t);
  }
  seekFromHash();
  window.addEventListener("hashchange", seekFromHash);
  window.uvmsViewer = viewer;
  var overlayData = document.getElementById("%(overlay_id)s");
  var overlay = document.getElementById("uvms-overlay");
  if (overlayData && overlay) {
    var table = JSON.parse(overlayData.textContent);
    var sign = function (x, digits) { return (x >= 0 ? "+" : "") + x.toFixed(digits); };
    var shown = -1;
    var drawOverlay = function () {
      var actions = viewer.animator.actions;
      var t = actions.length ? actions[0].time : 0;
      var k = 0;  // the last frame at or before t (frames are sorted)
      var lo = 0, hi = table.t.length - 1;
      while (lo <= hi) {
        var mid = (lo + hi) >> 1;
        if (table.t[mid] <= t + 1e-9) { k = mid; lo = mid + 1; } else { hi = mid - 1; }
      }
      if (k !== shown) {
        shown = k;
        var joints = table.joint_names.map(function (name, j) {
          var unit = table.joint_units[j];
          return name + " " + sign(table.joints[k][j], unit === "m" ? 3 : 1) + " " + unit;
        });
        overlay.textContent = "t = " + table.t[k].toFixed(2) + " s   roll " +
          sign(table.roll[k], 2) + " deg   pitch " + sign(table.pitch[k], 2) +
          " deg   depth " + sign(table.depth[k], 3) + " m\\n" + joints.join("   ");
      }
      window.requestAnimationFrame(drawOverlay);
    };
    drawOverlay();
  }
})();
"""

_STYLE = """
body { margin: 0; background: rgb(%(bg)s); overflow: hidden; }
#meshcat-pane { width: 100vw; height: 100vh; overflow: hidden; }
#uvms-caption { position: absolute; left: 10px; bottom: 8px; color: #cfe8ff;
  font: 13px/1.35 sans-serif; pointer-events: none; text-shadow: 0 0 3px #000; }
#uvms-overlay { position: absolute; left: 10px; bottom: 30px; color: #ffffff;
  font: 13px/1.35 monospace; white-space: pre; pointer-events: none;
  text-shadow: 0 0 3px #000; }
"""


_SCRIPT_UNSAFE = str.maketrans({"<": "\\u003c", ">": "\\u003e", "&": "\\u0026",
                                "\u2028": "\\u2028", "\u2029": "\\u2029"})


def script_json(text: str) -> str:
    r"""JSON text made safe inside a ``<script>`` element (the same JSON value).

    ``<``, ``>`` and ``&`` (which can only occur inside JSON strings) and the line
    separators U+2028 and U+2029 become ``\uXXXX`` escapes: the HTML tokenizer
    then sees no ``</script``, ``<!--`` or ``<script`` in the element's text.
    """
    return text.translate(_SCRIPT_UNSAFE)


def viewer_script_path() -> Path:
    """Path of meshcat's bundled viewer script, ``meshcat/viewer/dist/main.min.js``."""
    return Path(str(resources.files("meshcat").joinpath("viewer", "dist", "main.min.js")))


def viewer_script() -> str:
    """The viewer script's text.

    Raises:
        VisualizationError: when the installed meshcat has no viewer script, or one
            that cannot be inlined (it would contain ``</script``).
    """
    path = viewer_script_path()
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise VisualizationError(f"meshcat's viewer script is missing ({path}): {exc}") from exc
    if "</script" in text.lower():
        raise VisualizationError(f"meshcat's viewer script {path} cannot be inlined")
    return text


def _license_notice() -> str:
    path = viewer_script_path().with_name("main.min.js.LICENSE.txt")
    try:
        notice = path.read_text(encoding="utf-8")
    except OSError:
        notice = ""
    notice = notice.replace("--", "- -")
    return (
        "<!-- The viewer below is meshcat's (github.com/meshcat-dev/meshcat, MIT license), "
        "which bundles three.js (MIT) and other libraries; their notices:\n"
        f"{notice}\n-->"
    )


def build_page(
    packets: Sequence[bytes],
    *,
    title: str,
    caption: str,
    show_controls: bool = True,
    background: tuple[int, int, int] = (2, 12, 30),
    overlay_json: str | None = None,
) -> str:
    """The HTML document that replays ``packets`` in meshcat's viewer.

    Args:
        packets: msgpack-packed meshcat commands, in order.
        title: Page title (plain text).
        caption: One line shown at the bottom left (plain text).
        show_controls: Open meshcat's control panel (play, pause, reset, time
            scrubber, speed) with the scene tree folded.
        background: Page color behind the viewer (red, green, blue in 0..255).
        overlay_json: The overlay table (:meth:`OverlayTable.to_json
            <uvms_pin.viz.overlay.OverlayTable.to_json>`): time, roll, pitch, depth
            and joint angles of the frame shown, printed above the caption; None
            for no overlay.

    Returns:
        The page.
    """
    commands = script_json(json.dumps([base64.b64encode(p).decode("ascii") for p in packets]))
    bootstrap = _BOOTSTRAP % {"commands_id": COMMANDS_ELEMENT_ID,
                              "show_controls": "true" if show_controls else "false",
                              "overlay_id": OVERLAY_ELEMENT_ID}
    style = _STYLE % {"bg": ", ".join(str(int(c)) for c in background)}
    overlay_safe = None if overlay_json is None else script_json(overlay_json)
    return "\n".join([
        "<!DOCTYPE html>",
        _license_notice(),
        '<html lang="en">',
        "<head>",
        '<meta charset="utf-8">',
        f"<title>{html.escape(title)}</title>",
        f"<style>{style}</style>",
        "</head>",
        "<body>",
        '<div id="meshcat-pane"></div>',
        f'<div id="uvms-caption">{html.escape(caption)}</div>',
        *([] if overlay_json is None else [
            '<div id="uvms-overlay"></div>',
            f'<script type="application/json" id="{OVERLAY_ELEMENT_ID}">'
            f"{overlay_safe}</script>"]),
        f"<script>\n{viewer_script()}\n</script>",
        f'<script type="application/json" id="{COMMANDS_ELEMENT_ID}">{commands}</script>',
        f"<script>{bootstrap}</script>",
        "</body>",
        "</html>",
        "",
    ])
