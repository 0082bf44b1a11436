"""Headless Chromium (Debian's `chromium` + `chromium-driver`) driven with selenium, for the studio's page."""

from __future__ import annotations

import os
import shutil
import tempfile
from typing import TYPE_CHECKING, Any

import pytest

if TYPE_CHECKING:
    from selenium.webdriver.remote.webdriver import WebDriver

CHROMIUM_FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--enable-unsafe-swiftshader",  # WebGL on the CPU (SwiftShader), as there is no GPU
    "--window-size=1400,1000",
)


def missing(reason: str) -> None:
    """Skip locally; in CI (CI=true) a missing browser is a failure, not a skip."""
    if os.environ.get("CI") == "true":
        pytest.fail(f"{reason} (CI=true: the browser test must run; .ci/run installs chromium)")
    pytest.skip(reason)


def chromium_driver(profile: str | None = None) -> WebDriver:
    """A headless Chromium with a fresh profile folder (removed by `quit_driver`)."""
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        missing("selenium is not installed (pip install '.[test]')")
    browser = shutil.which("chromium")
    driver = shutil.which("chromedriver")
    if browser is None or driver is None:
        missing("chromium and chromium-driver are not installed (apt-get install chromium chromium-driver)")
    options = webdriver.ChromeOptions()
    options.binary_location = browser
    for flag in CHROMIUM_FLAGS:
        options.add_argument(flag)
    profile = profile or tempfile.mkdtemp(prefix="spg-chromium-")
    options.add_argument(f"--user-data-dir={profile}")
    d = webdriver.Chrome(service=Service(driver), options=options)
    d.profile_dir = profile  # type: ignore[attr-defined]
    return d


def quit_driver(d: Any) -> None:
    """Close the browser and remove its profile folder."""
    d.quit()
    shutil.rmtree(getattr(d, "profile_dir", ""), ignore_errors=True)


def click_cell(d: Any, cell: list[int]) -> None:
    """Click the canvas where the page says the cell's click point is (a real pointer click)."""
    from selenium.webdriver.common.action_chains import ActionChains

    canvas = d.find_element("id", "view")
    # WebDriver offsets count from the centre of the element's part inside the viewport
    dx, dy = d.execute_script(
        """const at = window.studio.cellToCanvas(arguments[0]);
        const r = document.getElementById('view').getBoundingClientRect();
        const cx = (Math.max(r.left, 0) + Math.min(r.right, innerWidth)) / 2;
        const cy = (Math.max(r.top, 0) + Math.min(r.bottom, innerHeight)) / 2;
        return [r.left + at.x - cx, r.top + at.y - cy];""",
        cell,
    )
    ActionChains(d).move_to_element_with_offset(canvas, round(dx), round(dy)).click().perform()


def wait_for(d: Any, script: str, timeout: float = 60.0) -> Any:
    """Wait until a JavaScript expression is truthy; its value."""
    from selenium.webdriver.support.ui import WebDriverWait

    return WebDriverWait(d, timeout, poll_frequency=0.1).until(
        lambda drv: drv.execute_script(f"return {script}")
    )


def status_after(d: Any, button: str, timeout: float = 60.0) -> str:
    """Click a button and wait for the status line to report a result (ok or error); its text."""
    d.execute_script("document.getElementById('status').className = 'busy'")
    d.find_element("id", button).click()
    wait_for(d, "['ok', 'error'].includes(document.getElementById('status').className)", timeout)
    return str(d.find_element("id", "status").text)
