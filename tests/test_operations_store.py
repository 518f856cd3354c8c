"""cditm operability: the results store, resume after SIGKILL, bad input, the outputs."""

from __future__ import annotations

import json
import pickle
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from cditm.cli import main
from cditm.operations.grid import LazySea, OperabilitySpec
from cditm.operations.store import ResultStore, StoreError

SMALL = ["--hs", "1,2", "--tp", "7", "--seeds", "2", "--duration", "5", "--froude-scale", "30",
         "--no-plot", "--workers", "2"]


def _run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def _one_line_error(err: str, *words: str) -> None:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("cditm: error:"), err
    for w in words:
        assert w in lines[0], lines[0]


def test_run_reuse_and_rejudge(tmp_path, capsys):
    out = tmp_path / "o"
    code, text, _ = _run(capsys, "operability", *SMALL, "--laws", "none,damping,winch",
                         "--out-dir", str(out), "--json", "--criterion", "winch_torque=4",
                         "--criterion", "tension_ratio_min=0.1", "--criterion", "psi_i=10")
    assert code == 0
    res = json.loads(text)
    assert res["cases_computed"] == 12 and res["cases_reused"] == 0
    assert res["seeds"] == [0, 1]
    cells = {(c["law"], c["hs"]): c for c in res["cells"]}
    assert cells["none", 1.0]["tension_ratio_min"]["value"] is None  # no taglines: n/a
    assert cells["none", 1.0]["winch_torque"]["value"] is None
    w = cells["winch", 1.0]["winch_torque"]
    assert w["value"] > 0 and w["p90_lo"] <= w["value"]
    for c in res["cells"]:
        psi = c["psi_i"]
        assert psi["min"] <= psi["mean"] <= psi["max"] and psi["rayleigh_mpm"] > 0
    for name in ("operability.csv", "operability_limits.csv", "operability.nc"):
        assert (out / name).is_file()
    # other limits on the same store: nothing runs again
    code, text, _ = _run(capsys, "operability", *SMALL, "--laws", "none,damping,winch",
                         "--out-dir", str(out), "--json", "--resume", "--criterion", "psi_i=1",
                         "--characteristic", "gumbel_p90")
    res2 = json.loads(text)
    assert code == 0 and res2["cases_computed"] == 0 and res2["cases_reused"] == 12
    assert res2["characteristic"] == "gumbel_p90"
    assert not all(c["pass"] for c in res2["cells"])


def test_cases_that_stop_early_fail_their_cells_and_exit_3(tmp_path, capsys):
    # a 25 m sea at scale 10 swings the payload over the top within seconds: every case
    # stops; the files are written (the cells fail) and the exit code says so, as sweep's
    out = tmp_path / "o"
    code, text, err = _run(capsys, "operability", "--hs", "25", "--tp", "6", "--seeds", "1",
                           "--duration", "30", "--froude-scale", "10", "--no-plot",
                           "--out-dir", str(out), "--json")
    assert code == 3, err
    res = json.loads(text)
    assert res["cases_not_finished"] == res["cases_total"] > 0
    assert not any(c["pass"] for c in res["cells"])
    assert "did not finish" in err and "85 deg" in err
    for name in ("operability.csv", "operability_limits.csv", "operability.nc"):
        assert (out / name).is_file()


@pytest.mark.parametrize("argv, words", [
    (["--hs", "", "--tp", "7"], ["--hs", "empty"]),
    (["--hs", "0,1", "--tp", "7"], ["--hs", "0.0", "[0.001, 30] m"]),
    (["--hs", "1", "--tp=-2"], ["--tp", "-2", "[0.5, 60] s"]),
    (["--hs", "1e300", "--tp", "7"], ["--hs", "1e+300", "[0.001, 30] m"]),
    (["--hs", "1", "--tp", "7", "--seeds", "0"], ["--seeds 0", ">= 1"]),
    (["--hs", "1", "--tp", "7", "--criterion", "sway=3"], ["unknown criterion 'sway'"]),
    (["--hs", "1", "--tp", "7", "--criterion", "psi_i=-3"], ["psi_i=-3", "allowed"]),
    (["--hs", "1", "--tp", "7", "--laws", "none,magic"], ["magic"]),
    (["--hs", "1", "--tp", "7", "--duration", "0"], ["--duration", "> 0 s"]),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, argv, words):
    code, _, err = _run(capsys, "operability", *argv, "--out-dir", str(tmp_path / "o"))
    assert code == 2
    _one_line_error(err, *words)
    assert not (tmp_path / "o").exists()  # refused before any work


def test_store_of_another_grid_and_missing_store_are_refused(tmp_path, capsys):
    store = tmp_path / "s"
    assert _run(capsys, "operability", *SMALL, "--laws", "none", "--store", str(store),
                "--out-dir", str(tmp_path / "o"))[0] == 0
    before = (store / "cases.sqlite").read_bytes()
    other = [a if a != "1,2" else "1,3" for a in SMALL]
    code, _, err = _run(capsys, "operability", *other, "--laws", "none", "--store", str(store),
                        "--out-dir", str(tmp_path / "o"), "--resume")
    assert code == 2
    _one_line_error(err, "another grid", "hs_m")
    code, _, err = _run(capsys, "operability", *SMALL, "--laws", "none", "--store", str(store),
                        "--out-dir", str(tmp_path / "o"))
    assert code == 2
    _one_line_error(err, "already holds a store", "--resume")
    code, _, err = _run(capsys, "operability", *SMALL, "--laws", "none", "--resume",
                        "--store", str(tmp_path / "nothing"), "--out-dir", str(tmp_path / "o"))
    assert code == 2
    _one_line_error(err, "holds no store")
    assert (store / "cases.sqlite").read_bytes() == before


@pytest.mark.parametrize("damage", ["garbage", "truncated"])
def test_corrupt_store_is_reported_and_left_alone(tmp_path, capsys, damage):
    store = tmp_path / "s"
    assert _run(capsys, "operability", *SMALL, "--laws", "none", "--store", str(store),
                "--out-dir", str(tmp_path / "o"))[0] == 0
    db = store / "cases.sqlite"
    data = db.read_bytes()
    db.write_bytes(b"not a database at all" * 50 if damage == "garbage" else data[:1500])
    damaged = db.read_bytes()
    code, _, err = _run(capsys, "operability", *SMALL, "--laws", "none", "--store", str(store),
                        "--out-dir", str(tmp_path / "o"), "--resume")
    assert code == 2
    _one_line_error(err, "corrupt", "left as it is")
    assert db.read_bytes() == damaged


def test_store_lock_and_lazy_sea_pickles(tmp_path):
    spec = OperabilitySpec(hs=(1.0,), tp=(7.0,), seeds=1, duration=5.0,
                           sea={"froude_scale": 30.0})
    with ResultStore.open(tmp_path / "s", {"a": 1}, spec.digest()):
        with pytest.raises(StoreError, match="in use"):
            ResultStore.open(tmp_path / "s", {"a": 1}, spec.digest(), resume=True)
    sea = LazySea(spec.sea_spec(1.0, 7.0, 90.0, 3))
    _ = sea.motion
    back = pickle.loads(pickle.dumps(sea))
    assert back._motion is None and back.spec == sea.spec
    assert back.describe()["seed"] == 3


def _count(db: Path) -> int:
    try:
        with sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=1.0) as conn:
            return int(conn.execute("SELECT COUNT(*) FROM cases").fetchone()[0])
    except sqlite3.Error:
        return 0


def test_sigkill_then_resume_gives_the_same_table_bit_for_bit(tmp_path, capsys):
    grid = ["operability", "--hs", "1,1.5", "--tp", "6,8", "--seeds", "3", "--duration", "30",
            "--froude-scale", "30", "--laws", "none,damping", "--workers", "1", "--chunk", "1",
            "--no-plot", "--json"]
    total = 2 * 2 * 3 * 2
    store, out = tmp_path / "store", tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "cditm", *grid, "--store", str(store),
                             "--out-dir", str(out)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE)
    db = store / "cases.sqlite"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if db.exists() and _count(db) >= 2:
            break
        time.sleep(0.005)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert proc.returncode == -signal.SIGKILL, proc.stderr.read()
    killed = _count(db)
    assert 0 < killed < total
    assert not (out / "operability.csv").exists()
    code, text, _ = _run(capsys, *grid, "--store", str(store), "--out-dir", str(out),
                         "--resume")
    res = json.loads(text)
    assert code == 0 and res["cases_reused"] == killed > 0
    assert res["cases_computed"] == total - killed
    with sqlite3.connect(db) as conn:
        by_run = dict(conn.execute("SELECT run, COUNT(*) FROM cases GROUP BY run"))
    assert by_run == {1: killed, 2: total - killed}  # no finished case computed twice
    code, text, _ = _run(capsys, *grid, "--store", str(tmp_path / "s2"), "--out-dir",
                         str(tmp_path / "o2"))
    assert code == 0 and json.loads(text)["cases_computed"] == total
    assert json.loads(text)["cells"] == res["cells"]
    for name in ("operability.csv", "operability_limits.csv", "operability.nc"):
        assert (out / name).read_bytes() == (tmp_path / "o2" / name).read_bytes(), name


def test_sigterm_during_the_cases_is_one_line_and_143(tmp_path, capsys, monkeypatch):
    # the store's line was printed, then the command's own "cditm: terminated" a second time
    import cditm.operations.operability as op
    from cditm.errors import Terminated

    def terminated(*args, **kwargs):
        raise Terminated(15)

    monkeypatch.setattr(op, "run_cases", terminated)
    code, _, err = _run(capsys, "operability", *SMALL, "--out-dir", str(tmp_path / "o"))
    assert code == 143
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("cditm: terminated: 0 of 8 case(s)"), err
