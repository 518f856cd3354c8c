"""Real-browser tests: headless Chromium (Debian's package) driven by Playwright.

They skip with the reason when Playwright or a Chromium is missing on a developer's machine;
in CI (``CI`` set) a missing browser fails instead, since ``.ci/run`` installs it. Screenshots
go to ``$CDITM_TEST_ARTIFACTS`` (CI: ``test-artifacts/``) or else pytest's temporary folder.
"""

from __future__ import annotations

import os
import shutil
import threading
from pathlib import Path

import pytest

ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def chromium_path() -> str | None:
    """The Chromium to drive: $CDITM_CHROMIUM, else chromium on the PATH, else /usr/bin's."""
    for candidate in (os.environ.get("CDITM_CHROMIUM"), shutil.which("chromium"),
                      "/usr/bin/chromium"):
        if candidate and Path(candidate).is_file():
            return candidate
    return None


def _unavailable(reason: str) -> None:
    if os.environ.get("CI"):
        pytest.fail(f"browser tests must run in CI, but {reason}")
    pytest.skip(reason)


@pytest.fixture(scope="session")
def artifacts(tmp_path_factory) -> Path:
    folder = os.environ.get("CDITM_TEST_ARTIFACTS")
    path = Path(folder) if folder else tmp_path_factory.mktemp("screenshots")
    path.mkdir(parents=True, exist_ok=True)
    return path


@pytest.fixture(scope="session")
def browser(tmp_path_factory):
    """A persistent Chromium context on a new, empty user-data folder."""
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        _unavailable("Playwright is not installed (pip install \".[test]\")")
    exe = chromium_path()
    if exe is None:
        _unavailable("no Chromium found (apt-get install -y chromium; or set CDITM_CHROMIUM)")
    profile = tmp_path_factory.mktemp("chromium-profile")
    with sync_playwright() as p:
        context = p.chromium.launch_persistent_context(
            str(profile), executable_path=exe, headless=True, args=ARGS,
            viewport={"width": 1300, "height": 1000})
        yield context
        context.close()


class PageLog:
    """Console messages, page errors and requests of a page."""

    def __init__(self, page):
        self.console: list[str] = []
        self.errors: list[str] = []
        self.requests: list[str] = []
        page.on("console", lambda m: self.console.append(f"{m.type}: {m.text}"))
        page.on("pageerror", lambda e: self.errors.append(str(e)))
        page.on("request", lambda r: self.requests.append(r.url))

    def console_errors(self) -> list[str]:
        return [m for m in self.console if m.startswith(("error", "warning"))] + self.errors


@pytest.fixture
def page(browser):
    page = browser.new_page()
    page.log = PageLog(page)
    yield page
    page.close()


@pytest.fixture(scope="session")
def explorer():
    """The explorer's server on a free port of 127.0.0.1, serving from a thread."""
    from cditm.viz.explore import WARM_UP_THREAD, make_server

    server = make_server(0)
    thread = threading.Thread(target=server.serve_forever, kwargs={"poll_interval": 0.05},
                              daemon=True)
    thread.start()
    for other in threading.enumerate():  # warmed up: no compiling beside the tests
        if other.name == WARM_UP_THREAD:
            other.join()
    yield server
    server.shutdown()
    server.server_close()
    thread.join(5)
