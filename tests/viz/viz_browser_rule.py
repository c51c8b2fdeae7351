"""Whether the browser tests run: skip without Chromium, unless UVMS_REQUIRE_BROWSER=1.

The README's test command on a machine without Debian's ``chromium`` skips the browser
tests with one line in pytest's summary saying how to install it; ``.ci/run``
installs it and sets ``UVMS_REQUIRE_BROWSER=1``, so there they fail instead of
skipping.
"""

from __future__ import annotations

import os
import shutil

import pytest

BROWSERS = ("chromium", "chromium-browser", "google-chrome")
MESSAGE = ("headless Chromium is not installed: to run the browser tests, "
           "'apt-get install -y chromium' (as .ci/run does)")


def browser_or_skip(module: bool = False) -> str:
    """The path of a headless-capable browser; else skip (or fail when it is required).

    Args:
        module: Skip the whole calling module (at import) instead of one test.
    """
    for name in BROWSERS:
        found = shutil.which(name)
        if found:
            return found
    if os.environ.get("UVMS_REQUIRE_BROWSER") == "1":
        pytest.fail(MESSAGE + "; UVMS_REQUIRE_BROWSER=1 requires them", pytrace=False)
    pytest.skip(MESSAGE, allow_module_level=module)
