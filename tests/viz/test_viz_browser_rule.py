"""The browser tests skip without Chromium, unless required (viz_browser_rule)."""

import shutil

import pytest
from viz_browser_rule import browser_or_skip


def test_missing_browser_skips_unless_required(monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    monkeypatch.delenv("UVMS_REQUIRE_BROWSER", raising=False)
    with pytest.raises(pytest.skip.Exception, match=r"apt-get install -y chromium"):
        browser_or_skip()
    monkeypatch.setenv("UVMS_REQUIRE_BROWSER", "1")
    with pytest.raises(pytest.fail.Exception, match=r"UVMS_REQUIRE_BROWSER=1 requires them"):
        browser_or_skip()


def test_a_browser_on_the_path_is_found(monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda name: f"/usr/bin/{name}")
    assert browser_or_skip() == "/usr/bin/chromium"
