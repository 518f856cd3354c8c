"""The paper's new section (studies.linear_study): modes verdict, the 76 % at small amplitude
only, the band's saturation amplitude, and the report hook."""

from __future__ import annotations

import math

import pytest

from cditm.studies import linear_study


@pytest.fixture(scope="module")
def study():
    return linear_study.run_linear_study()


def test_the_reduction_is_large_only_at_infinitesimal_roll(study):
    red = {row["roll_deg"]: row["reduction"] for row in study["reductions"]}
    assert red[None] > study["threshold"]  # the paper's 76 % is there at small amplitude
    assert red[4.0] < 0.2 and red[8.0] < 0.2  # and gone at Table 1's 4 and 8 deg
    assert red[None] > red[1.0] > red[4.0] > red[8.0]
    # the band saturates below 1 deg for taglines II/III, so 1 deg already loses some of it
    assert min(study["onset_deg"]) < 1.0


def test_modes_overdamped_at_small_motion_and_period_verdict(study):
    small, *rolls = study["modes"]
    assert small["damped_period_s"] is None and small["damping_ratio"] > 1.0
    assert study["free_period_s"] == pytest.approx(2 * math.pi * math.sqrt(1.2 / 9.8),
                                                   rel=1e-9)
    growth = [r["damped_growth"] for r in rolls]
    expected = "reproduced" if all(g > 0.05 for g in growth) else (
        "partly" if any(g > 0.05 for g in growth) else "not reproduced")
    assert study["period_verdict"] == expected


def test_report_hook_adds_the_row_and_the_section(study):
    md = ("# t\n\n| Claim | Figure | Computed | Verdict |\n|---|---|---|---|\n"
          "| Swing period grows with CDITM | Figs. 21-22 | x | partly |\n\n## Run\n\n- x\n")
    out = linear_study.add_to_report(md, study, "rao.png")
    lines = out.splitlines()
    i = lines.index("| Swing period grows with CDITM | Figs. 21-22 | x | partly |")
    assert lines[i + 1].startswith("| Swing period grows with CDITM, from the modes |")
    assert out.index("## Linear analysis") < out.index("## Run")
    assert "![RAO with and without CDITM](rao.png)" in out
