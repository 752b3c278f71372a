"""Headless Chromium for the tests: Debian's chromium, driven through its chromedriver by selenium.

Where selenium, chromium or chromedriver is missing the browser tests skip and say which; with
TEAMSYNTH_BROWSER_TESTS=required in the environment (`.ci/run` sets it, after installing both)
a missing browser fails them instead, so CI cannot go green by skipping (support/required.py).
"""

from __future__ import annotations

import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any, NoReturn

from support.required import unavailable

BROWSERS = ("chromium", "chromium-browser")
#: as root (CI and the sessions here), with no network: no sandbox, nothing phoning home
FLAGS = (
    "--headless=new",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-dev-shm-usage",
    "--window-size=1400,950",
)


def _unavailable(reason: str) -> NoReturn:
    unavailable("TEAMSYNTH_BROWSER_TESTS", reason, "apt-get install chromium chromium-driver")


def find_browser() -> tuple[str, str]:
    """(chromium, chromedriver) paths, or skip/fail saying what is missing."""
    try:
        import selenium  # noqa: F401
    except ImportError:
        _unavailable("selenium is not installed (pip install -e '.[test]')")
    browser = next((p for p in map(shutil.which, BROWSERS) if p), None)
    driver = shutil.which("chromedriver")
    if browser is None:
        _unavailable("chromium is not on PATH")
    if driver is None:
        _unavailable("chromedriver is not on PATH")
    return browser, driver


@contextmanager
def chromium() -> Iterator[Any]:
    """A selenium WebDriver on a fresh headless Chromium profile, quit afterwards."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    browser, driver_path = find_browser()
    with tempfile.TemporaryDirectory(prefix="teamsynth-chromium-") as profile:
        options = webdriver.ChromeOptions()
        # both paths given: selenium looks for nothing itself (its manager would go online)
        options.binary_location = browser
        for flag in (*FLAGS, f"--user-data-dir={profile}"):
            options.add_argument(flag)
        options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
        driver = webdriver.Chrome(options=options, service=Service(driver_path))
        try:
            driver.set_page_load_timeout(30)
            yield driver
        finally:
            driver.quit()
