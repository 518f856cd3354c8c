"""Crashes and hangs a review found, each now one line (exit 2) before any work."""

from __future__ import annotations

import builtins
import json
import time

import pytest

from cditm.batch import grid, simulate_many
from cditm.cli import main
from cditm.errors import ConfigError


def error_line(capsys, *argv: str) -> str:
    started = time.perf_counter()
    rc = main(list(argv))
    out, err = capsys.readouterr()
    assert out == ""
    assert rc == 2, err
    assert err.startswith("cditm: error:") and err.count("\n") == 1, err
    assert "Traceback" not in err
    assert time.perf_counter() - started < 10.0
    return err


# --------------------------------------------------------------------------- scheduler


@pytest.mark.parametrize(("address", "text"), [
    ("bogus", "not of the form [SCHEME://]HOST:PORT"),
    ("tcp://host", "not of the form"),
    ("tcp://host:99999", "port 99999 is out of range"),
    ("smtp://host:25", "unknown scheme 'smtp'"),
    ("", "not of the form"),
])
def test_a_bad_scheduler_address_is_one_line(capsys, tmp_path, address, text):
    err = error_line(capsys, "sweep", "F1s=30,40", "--t-end", "1", "--no-plot",
                     "--scheduler", address, "--out-dir", str(tmp_path / "s"))
    assert text in err and repr(address) in err
    assert not (tmp_path / "s" / "sweep.csv").exists()


def test_the_batch_api_refuses_a_bad_address_too():
    with pytest.raises(ConfigError, match="bogus"):
        simulate_many(grid(F1s=[30.0]), t_end=1.0, client="bogus")


def test_a_scheduler_that_cannot_be_reached_is_one_line(monkeypatch):
    distributed = pytest.importorskip("distributed")

    def unreachable(address, *args, **kwargs):
        raise OSError(f"Timed out trying to connect to {address} after 30 s\nmore detail")

    monkeypatch.setattr(distributed, "Client", unreachable)
    with pytest.raises(ConfigError) as info:
        simulate_many(grid(F1s=[30.0]), t_end=1.0, client="tcp://127.0.0.1:1")
    msg = str(info.value)
    assert "\n" not in msg
    assert msg.startswith("cannot connect to the Dask scheduler 'tcp://127.0.0.1:1'")
    assert "Timed out" in msg


@pytest.mark.parametrize(("address", "text"), [
    ("bogus", "not of the form [SCHEME://]HOST:PORT"),
    ("tcp://host:0", "port 0 is out of range"),
])
def test_operability_refuses_a_bad_scheduler_address_too(capsys, tmp_path, address, text):
    err = error_line(capsys, "operability", "--hs", "1,2", "--tp", "6", "--scheduler",
                     address, "--out-dir", str(tmp_path / "op"))
    assert text in err
    assert not (tmp_path / "op").exists()


def test_operability_that_cannot_reach_its_scheduler_leaves_no_store(capsys, tmp_path,
                                                                     monkeypatch):
    distributed = pytest.importorskip("distributed")

    def unreachable(address, *args, **kwargs):
        raise OSError(f"Timed out trying to connect to {address} after 10 s")

    monkeypatch.setattr(distributed, "Client", unreachable)
    err = error_line(capsys, "operability", "--hs", "1,2", "--tp", "6", "--scheduler",
                     "tcp://127.0.0.1:1", "--out-dir", str(tmp_path / "op"))
    assert "cannot connect to the Dask scheduler 'tcp://127.0.0.1:1'" in err
    assert not (tmp_path / "op" / "store").exists()  # a rerun needs no --resume


def test_no_scheduler_at_the_address_fails_within_the_timeout():
    pytest.importorskip("distributed")
    from cditm.batch import dask_session

    started = time.perf_counter()
    with pytest.raises(ConfigError) as info, dask_session(address="tcp://127.0.0.1:1",
                                                          timeout=1.0):
        pass
    assert time.perf_counter() - started < 10.0  # Dask's own default waits 30 s
    msg = str(info.value)
    assert "\n" not in msg and msg.startswith("cannot connect to the Dask scheduler")


def test_the_connection_timeout_must_be_positive():
    from cditm.scheduler import connect_scheduler

    with pytest.raises(ConfigError, match=r"timeout=0 s is out of range; allowed: > 0"):
        connect_scheduler("tcp://127.0.0.1:1", timeout=0)


# --------------------------------------------------------------------------- sweep size


def test_a_grid_of_1e8_cases_is_refused_before_any_case_is_built(capsys, tmp_path,
                                                                 monkeypatch):
    import cditm.studies.sweep as sweep

    def forbidden(*args, **kwargs):
        raise AssertionError("the case list was built")

    monkeypatch.setattr(sweep, "grid", forbidden)
    err = error_line(capsys, "sweep", "F1s=1:10000:1", "L_PD=0.1:1000:0.1", "--out-dir",
                     str(tmp_path / "s"))
    assert "100,000,000 cases" in err and "at most 1,000,000" in err
    assert not (tmp_path / "s").exists()
    with pytest.raises(ConfigError, match="at most 1,000,000"):
        sweep.run_sweep({"F1s": [1.0] * 1000, "L_PD": [1.0] * 1000}, laws=["none", "damping"])


def test_a_step_too_small_to_count_is_one_line(capsys, tmp_path):
    err = error_line(capsys, "sweep", "F1s=1:50:1e-320", "--out-dir", str(tmp_path / "s"))
    assert "at most 10000" in err


# --------------------------------------------------------------------------- size


@pytest.mark.parametrize(("argv", "text"), [
    (["--roll-step", "1e-9"], "roll-step=1e-09"),
    (["--roll-step", "1e-320"], "infinitely many"),
    (["--pitch-max", "8", "--pitch-step", "0.001"], "8e+03 pitch scenarios"),
    (["--delta-step", "1e-9"], "delta-step=1e-09"),
    (["--f1s-max", "1e300"], "f1s-max=1e+300"),
    (["--periods", "1e9"], "periods="),
    (["--period", "1e-9"], "period=1e-09"),
])
def test_size_bounds_the_search(capsys, argv, text):
    err = error_line(capsys, "size", *argv)
    assert text in err and ("allowed" in err or "must be" in err)


# --------------------------------------------------------------------------- validate


def _record(tmp_path, end: float, start: float = 0.0, n: int = 400):
    import numpy as np

    t = np.linspace(start, end, n)
    path = tmp_path / "measured.csv"
    path.write_text("t,psi_i\n" + "".join(f"{a:.6f},{np.sin(a):.4f}\n" for a in t))
    return path


def test_validate_takes_a_record_ending_between_output_samples(capsys, tmp_path):
    path = _record(tmp_path, 13.6863)
    rc = main(["validate", "--measured", str(path), "--json"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    assert json.loads(out)["window_s"] == [6.0, 13.6863]


def test_validate_explains_a_record_that_ends_before_0(capsys, tmp_path):
    err = error_line(capsys, "validate", "--measured", str(_record(tmp_path, -6.3, -20.0)))
    assert "the record ends at t=-6.3 s" in err and "after 0 s" in err


def test_validate_blames_the_record_not_a_t_end_nobody_set(capsys, tmp_path):
    path = tmp_path / "measured.csv"
    path.write_text("t,psi_i\n0,0\n1,1\n2,0\n1e9,1\n")
    err = error_line(capsys, "validate", "--measured", str(path))
    assert err.startswith(f"cditm: error: --measured {path}: the record ends at t=1e+09 s")


# --------------------------------------------------------------------------- console script


def test_the_console_entry_catches_ctrl_c_during_the_imports(capsys, monkeypatch):
    import _cditm_console

    real = builtins.__import__

    def interrupted(name, *args, **kwargs):
        if name == "cditm.cli":
            raise KeyboardInterrupt
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", interrupted)
    assert _cditm_console.main() == 130
    assert capsys.readouterr().err == "cditm: interrupted\n"


def test_validate_against_a_run_that_stops_early_exits_3(capsys, tmp_path):
    path = _record(tmp_path, 6.0)
    rc = main(["validate", "--measured", str(path), "--law", "none", "--set", "dpsi_o0=300",
               "--window-start", "0"])
    _, err = capsys.readouterr()
    assert rc == 3, err
    assert err.startswith("cditm: warning: simulation stopped at t=") and err.count("\n") == 1
