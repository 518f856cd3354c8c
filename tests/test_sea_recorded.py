"""Recorded motion: replay (Savitzky-Golay derivatives, Hermite interpolation), file checks, CLI."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import cditm
from cditm.cli import main
from cditm.errors import ConfigError
from cditm.sea.recorded import RecordedMotion


def write_motion(path, t, columns, fmt="%.12g"):
    names = ["t", *columns]
    data = np.column_stack([t, *columns.values()])
    with open(path, "w") as fh:
        fh.write("# test record\n" + ",".join(names) + "\n")
        np.savetxt(fh, data, delimiter=",", fmt=fmt)


@pytest.mark.parametrize("law", ["none", "damping"])
def test_replayed_regular_motion_gives_the_same_swing(tmp_path, law):
    reg = cditm.RegularMotion(math.radians(2.0), math.radians(6.0), 6.0)
    t = np.arange(0.0, 31.0 + 1e-9, 0.01)
    m = reg.sample(t)
    path = tmp_path / "regular.csv"
    write_motion(path, t, {"theta1x": np.degrees(m.angles[:, 0]),
                           "theta1y": np.degrees(m.angles[:, 1])})
    rec = RecordedMotion.from_csv(path)
    a = cditm.simulate(law=law, t_end=30.0, excitation=reg)
    b = cditm.simulate(law=law, t_end=30.0, excitation=rec)
    assert np.ptp(a["psi_i"]) > 2.0
    for name in ("psi_i", "psi_o", "psi_i_inertial"):
        assert np.max(np.abs(a[name] - b[name])) < 0.01, name
    assert rec.period == pytest.approx(6.0, rel=1e-3)


def test_translations_are_replayed_and_saved(tmp_path):
    t = np.arange(0.0, 12.0, 0.02)
    w = 2 * math.pi / 4.0
    path = tmp_path / "heave.csv"
    write_motion(path, t, {"theta1x": 0 * t, "theta1y": 3 * np.sin(w * t),
                           "heave": 0.05 * np.sin(w * t)})
    rec = RecordedMotion.from_csv(path)
    s = rec.sample(np.array([1.0, 2.5]))
    np.testing.assert_allclose(s.position[:, 2], 0.05 * np.sin(w * np.array([1.0, 2.5])),
                               atol=1e-4)
    np.testing.assert_allclose(s.acceleration[:, 2],
                               -0.05 * w**2 * np.sin(w * np.array([1.0, 2.5])), rtol=0.02,
                               atol=2e-3)
    r = cditm.simulate(excitation=rec, t_end=10.0)
    assert "heave" in r.data and np.ptp(r["heave"]) > 0.09


def test_short_record_warns_and_holds_the_last_pose(tmp_path):
    t = np.arange(0.0, 5.0, 0.01)
    path = tmp_path / "short.csv"
    write_motion(path, t, {"theta1x": 0 * t, "theta1y": np.sin(2 * math.pi * t / 2.0)})
    rec = RecordedMotion.from_csv(path)
    with pytest.warns(UserWarning, match="ends at t=4.99 s"):
        s = rec.sample(np.array([1.0, 8.0]))
    assert s.rates[1, 1] == 0.0
    assert s.angles[1, 1] == pytest.approx(rec.sample(np.array([t[-1]])).angles[0, 1])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rec.sample(np.array([1.0, 4.0]))  # inside the record: silent


HEADER = "t,theta1x,theta1y\n"


def _good_rows(n=400, dt=0.01):
    return "".join(f"{i * dt:.4f},0,{math.sin(i * dt):.6f}\n" for i in range(n))


@pytest.mark.parametrize(("text", "match"), [
    ("t,theta1y\n0,1\n", r"line 1 \(header\): missing column\(s\) theta1x"),
    (HEADER + "0,0,1\n0.01,0,abc\n", "line 3, column theta1y: 'abc' is not a number"),
    (HEADER + "0,0,1\n0.01,0,nan\n", "line 3, column theta1y: 'nan' is not finite"),
    (HEADER + "0,0,1\n0.02,0,1\n0.01,0,1\n", "line 4: t=0.01 s is not after"),
    (HEADER + "0,0,1\n0.01,0\n", "line 3: 2 cells"),
])
def test_bad_motion_files_name_the_row(tmp_path, text, match):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(ConfigError, match=match) as err:
        RecordedMotion.from_csv(path)
    assert "\n" not in str(err.value)


def test_gap_and_coarse_sampling_are_refused(tmp_path):
    rows = _good_rows().splitlines(keepends=True)
    path = tmp_path / "gap.csv"
    path.write_text(HEADER + "".join(rows[:100] + rows[150:]))
    with pytest.raises(ConfigError, match=r"gap of 0.51 s between line 101"):
        RecordedMotion.from_csv(path)
    path.write_text(HEADER + _good_rows(100, dt=0.5))
    with pytest.raises(ConfigError, match="too coarse"):
        RecordedMotion.from_csv(path)
    # fine enough in absolute terms, but 10 samples per period of the motion
    t = np.arange(0.0, 20.0, 0.1)
    write_motion(path, t, {"theta1x": 0 * t, "theta1y": np.sin(2 * math.pi * t)})
    with pytest.raises(ConfigError, match="samples per period"):
        RecordedMotion.from_csv(path)


def test_cli_motion_and_seastates(tmp_path, capsys):
    t = np.arange(0.0, 4.0, 0.01)
    path = tmp_path / "m.csv"
    write_motion(path, t, {"theta1x": 0 * t, "theta1y": 4 * np.sin(2 * math.pi * t / 3)})
    assert main(["simulate", "--motion", str(path), "--t-end", "5"]) == 0
    err = capsys.readouterr().err
    assert "warning: motion record m.csv ends" in err
    assert main(["seastates", "--json"]) == 0
    assert '"code": 9' in capsys.readouterr().out
    assert main(["simulate", "--motion", str(tmp_path / "none.csv")]) == 2
    assert main(["simulate", "--sea-state", "4"]) == 2
    assert main(["simulate", "--sea-state", "4", "--seed", "1", "--motion", str(path)]) == 2
    err = capsys.readouterr().err
    assert all(line.startswith("cditm: error:") for line in err.strip().splitlines())
    out = tmp_path / "sea.csv"
    assert main(["simulate", "--sea-state", "4", "--seed", "2", "--froude-scale", "30",
                 "--heading", "135", "--t-end", "5", "--out", str(out)]) == 0
    assert "seed: 2" in out.read_text()
