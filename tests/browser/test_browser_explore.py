"""The explorer in a real browser: loads cleanly, and a slider updates the metrics fast."""

from __future__ import annotations

import statistics
import time

SLIDERS = ("theta1y_amp", "F1s", "L_PD", "c_damp", "beta2", "period", "theta2y")


def _wait_update(page, after: int, timeout: float = 15.0) -> dict:
    """The page's record of its latest update once it is newer than ``after``.

    Polled from here: the page's CSP (script-src 'self') rightly forbids the string
    evaluation that Playwright's wait_for_function would need. The latency itself is measured
    in the page, so the polling interval does not enter it.
    """
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        last = page.evaluate("() => window.cditmLast")
        if last and last["seq"] > after:
            return last
        page.wait_for_timeout(20)
    raise AssertionError(f"no update after #{after} within {timeout} s")


def test_explorer_loads_with_no_console_errors(page, explorer, artifacts):
    page.goto(explorer.url)
    last = _wait_update(page, 0)
    assert last["ok"], last
    page.wait_for_timeout(500)  # let the 3-D view play a little
    page.screenshot(path=str(artifacts / "explorer.png"), full_page=True)
    assert page.log.console_errors() == []
    assert page.locator("#metrics td[data-metric=psi_i_range]").inner_text() != ""
    assert page.locator("input[type=range]").count() == 12
    # everything the page loaded came from the explorer itself
    assert all(u.startswith(explorer.url) or u.startswith("data:") for u in page.log.requests), \
        page.log.requests


def test_a_slider_move_changes_the_metrics_within_0_2_s(page, explorer, artifacts):
    page.goto(explorer.url)
    seq = _wait_update(page, 0)["seq"]
    latencies = []
    for name in SLIDERS:
        before = page.locator("#metrics").inner_text()
        page.focus(f"#slider-{name}")
        page.keyboard.press("ArrowRight")
        last = _wait_update(page, seq)
        seq = last["seq"]
        assert last["ok"], last
        after = page.locator("#metrics").inner_text()
        assert after != before, f"moving {name} did not change the metrics"
        latencies.append(last["latency_ms"])
    page.screenshot(path=str(artifacts / "explorer-after-sliders.png"), full_page=True)
    print("slider -> metrics latency [ms], measured in the browser:",
          [round(x, 1) for x in latencies])
    assert statistics.median(latencies) < 200.0, latencies
    assert page.log.console_errors() == []


def test_a_bad_value_shows_one_line_and_the_server_keeps_serving(page, explorer, artifacts):
    page.goto(explorer.url)
    seq = _wait_update(page, 0)["seq"]
    page.fill("#value-L_PD", "-1")
    page.press("#value-L_PD", "Enter")
    last = _wait_update(page, seq)
    assert not last["ok"]
    error = page.locator("#error").inner_text()
    assert "L_PD=-1 m is out of range" in error and "\n" not in error
    page.screenshot(path=str(artifacts / "explorer-error.png"))
    page.fill("#value-L_PD", "1.1")
    page.press("#value-L_PD", "Enter")
    last = _wait_update(page, last["seq"])
    assert last["ok"] and page.locator("#error").inner_text() == ""
    # law and mechanism choices run too
    for mech in ("rbts", "none"):
        page.select_option("#mechanism", mech)
        last = _wait_update(page, last["seq"])
        assert last["ok"], last
    page.screenshot(path=str(artifacts / "explorer-rbts-none.png"))
