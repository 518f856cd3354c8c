"""``cditm compare`` never hides a run that stopped early: marked, warned, no reduction, exit 3."""

from __future__ import annotations

import json
import re

from cditm.cli import main
from cditm.studies.compare import Comparison, reductions

# 20 deg pitch and 10 deg roll at a 1.2 s period: the constant-tension run passes the 85 deg
# in-plane limit at t = 2.55 s; the baseline (none) and damping reach 3 s.
STOPPING = ["compare", "--set", "theta1x_amp=20", "--set", "theta1y_amp=10", "--set",
            "period=1.2", "--t-end", "3"]


def run(capsys, *argv: str) -> tuple[int, str, str]:
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def test_a_stopped_law_is_marked_warned_and_gives_no_reduction(capsys):
    rc, out, err = run(capsys, *STOPPING)
    assert rc == 3
    assert "Traceback" not in err
    warnings = [line for line in err.splitlines() if line.startswith("cditm: warning:")]
    assert len(warnings) == 1 and "law constant" in warnings[0] and "stopped at t=" in warnings[0]
    assert len(err.splitlines()) == 1
    metrics_text, reductions_text = out.split("reduction vs none")
    table = {line.split()[0]: line for line in metrics_text.splitlines()[2:]}
    assert "STOPPED: stopped at t=2.55 s" in table["constant"]
    assert "STOPPED" not in table["none"] and "STOPPED" not in table["damping"]
    constant = next(line for line in reductions_text.splitlines() if "constant" in line)
    assert "stopped: no reduction" in constant and "%" not in constant
    damping = next(line for line in reductions_text.splitlines() if "damping" in line)
    assert re.search(r"range\s+-?\d+\.\d %", damping)


def test_the_json_says_status_and_message_and_null_reductions(capsys):
    rc, out, err = run(capsys, *STOPPING, "--json")
    assert rc == 3 and "law constant" in err
    data = json.loads(out)
    assert data["runs"]["none"] == {"status": "finished", "message": "finished"}
    assert data["runs"]["constant"]["status"] == "stopped"
    assert data["runs"]["constant"]["message"].startswith("stopped at t=2.55 s")
    rows = {r["law"]: r for r in data["reduction"]}
    assert rows["constant"]["status"] == "stopped"
    assert rows["constant"]["message"] == data["runs"]["constant"]["message"]
    assert all(rows["constant"][k] is None for k in ("peak", "range", "rms", "peak inertial",
                                                     "range inertial", "rms inertial"))
    assert rows["damping"]["status"] == "finished" and rows["damping"]["range"] is not None


def test_the_reduction_figure_is_drawn_without_the_stopped_law(capsys, tmp_path):
    rc, _, err = run(capsys, *STOPPING, "--laws", "none,constant", "--plot-reduction",
                     str(tmp_path / "r.png"))
    assert rc == 3, err
    assert (tmp_path / "r.png").stat().st_size > 1000


def test_a_stopped_baseline_voids_every_reduction():
    metrics = {"psi_i_max": 5.0, "psi_i_min": -5.0, "psi_i_range": 10.0, "psi_i_rms": 3.0,
               "psi_i_inertial_max": 5.0, "psi_i_inertial_min": -5.0,
               "psi_i_inertial_range": 10.0, "psi_i_inertial_rms": 3.0}
    comp = Comparison("x", {"none": {**metrics, "status": 2.0},
                            "damping": {**metrics, "status": 0.0}},
                      messages={"none": "stopped at t=2 s: ...", "damping": "finished"})
    (row,) = reductions(comp)
    assert row["status"] == "stopped" and row["message"].startswith("baseline none stopped")
    assert row["peak"] is None and row["rms inertial"] is None
    assert comp.stopped() == {"none": "stopped at t=2 s: ..."}


def test_a_finished_comparison_still_exits_0(capsys):
    rc, out, _ = run(capsys, "compare", "--laws", "none,damping", "--t-end", "3", "--json")
    assert rc == 0
    data = json.loads(out)
    assert {r["status"] for r in data["runs"].values()} == {"finished"}
    assert data["reduction"][0]["status"] == "finished"
