"""Headless Chromium for the HTML viewer's tests: a screenshot and the DOM after the page's script ran.

Chromium comes from Debian's package (``/usr/bin/chromium``); CI installs it
and sets ``TAMP_REQUIRE_CHROMIUM=1``, so that a missing browser fails there
instead of skipping.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--disable-background-networking", "--disable-component-update", "--disable-sync", "--no-first-run",
         "--disable-extensions", "--virtual-time-budget=30000"]


def chromium() -> str:
    """The browser's path, or skip (fail under ``TAMP_REQUIRE_CHROMIUM=1``)."""
    path = shutil.which("chromium") or shutil.which("chromium-browser")
    if path is None:
        if os.environ.get("TAMP_REQUIRE_CHROMIUM") == "1":
            pytest.fail("TAMP_REQUIRE_CHROMIUM=1 but no chromium on PATH")
        pytest.skip("no chromium on PATH (Debian: apt-get install chromium)")
    return path


def _run(page: Path, fragment: str, extra: list[str], size: tuple[int, int]) -> subprocess.CompletedProcess:
    with tempfile.TemporaryDirectory() as profile:
        return subprocess.run([chromium(), *FLAGS, f"--user-data-dir={profile}", f"--window-size={size[0]},{size[1]}",
                               *extra, page.resolve().as_uri() + fragment],
                              capture_output=True, text=True, timeout=180)


def screenshot(page: Path, out: Path, fragment: str = "", size: tuple[int, int] = (640, 480)) -> Path:
    """A PNG of ``page`` (opened at ``fragment``, e.g. ``#frame=10``) once its script has run."""
    done = _run(page, fragment, [f"--screenshot={out}"], size)
    assert out.exists(), done.stderr[-2000:]
    return out


def dom(page: Path, fragment: str = "", size: tuple[int, int] = (640, 480)) -> str:
    """The page's DOM, serialized, once its script has run."""
    return _run(page, fragment, ["--dump-dom"], size).stdout
