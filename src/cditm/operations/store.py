"""The results store of an operability run: one SQLite file, one row per finished case.

Why SQLite (standard library): one file that many readers and one writer share safely,
transactions that are atomic and durable, and a crash (even SIGKILL, even mid-write) leaves
the last committed state, which the next open recovers from the write-ahead log. Finished
cases are written in one transaction per batch (``put_many``), so a killed run loses at most
the batch in flight and a resumed run recomputes none of the committed cases. Zarr or NetCDF
chunks would need their own locking and atomic renames per chunk for the same guarantees.

Layout of ``DIR/cases.sqlite`` (``PRAGMA journal_mode=WAL``, ``synchronous=FULL``)::

    meta(key PRIMARY KEY, value)    store_format, spec_digest, spec (JSON), cditm_version
    runs(run PRIMARY KEY, started, argv)                       one row per start or resume
    cases(key PRIMARY KEY, cell, seed, status, message, stats, wall_time_s, run)

``stats`` is the JSON of the case's response statistics (:mod:`cditm.operations.operability`;
Python's float repr round-trips exactly, so a table rebuilt from the store is bit for bit the
same). ``run`` says which run computed the case.

Safety: a new store is built in a temporary file and renamed into place, so a store is
either complete or absent; an existing store is never overwritten (``--resume`` continues
it; otherwise the run stops with a one-line error); a store whose spec digest differs from
the run's is refused, naming the first setting that differs; a file that is not a readable
cditm store (bad header, failed ``quick_check``, missing tables) is reported as corrupt and
left untouched; a second run on the same store at the same time is refused (an advisory lock
on ``DIR/.lock``, released by the kernel when a run dies).
"""

from __future__ import annotations

import contextlib
import datetime
import fcntl
import json
import os
import sqlite3
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from cditm.errors import ConfigError

STORE_FILE = "cases.sqlite"
STORE_FORMAT = "cditm-operability-1"
_HEADER = b"SQLite format 3\x00"
_SCHEMA = (
    "CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)",
    "CREATE TABLE runs (run INTEGER PRIMARY KEY, started TEXT NOT NULL, argv TEXT NOT NULL)",
    "CREATE TABLE cases (key TEXT PRIMARY KEY, cell INTEGER NOT NULL, seed INTEGER NOT NULL, "
    "status INTEGER NOT NULL, message TEXT NOT NULL, stats TEXT NOT NULL, wall_time_s REAL, "
    "run INTEGER NOT NULL)",
)


class StoreError(ConfigError):
    """The store cannot be used: corrupt, from another grid, absent, in use (exit 2)."""


@dataclass(frozen=True)
class CaseRecord:
    """One finished case as stored.

    Attributes
    ----------
    key : str
        The case's key (:attr:`cditm.operations.grid.OpsCase.key`).
    cell : int
        Index of its cell in the grid.
    seed : int
        Seed of its sea.
    status : int
        0 finished, > 0 stopped early, -1 error (:mod:`cditm.batch`).
    message : str
        What happened.
    stats : dict
        Response statistics (JSON-ready floats).
    wall_time_s : float
        Solver wall time [s].
    run : int
        The run that computed it (1 for the first).
    """

    key: str
    cell: int
    seed: int
    status: int
    message: str
    stats: dict[str, Any]
    wall_time_s: float
    run: int = 0


def _now() -> str:
    return datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")


class ResultStore:
    """An open store (:meth:`open`); close it with :meth:`close` or use it as a context."""

    def __init__(self, folder: Path, conn: sqlite3.Connection, run: int, lock: Any,
                 reused: int) -> None:
        self.folder = folder
        self.path = folder / STORE_FILE
        self._conn = conn
        self.run = run
        self._lock = lock
        self.reused_at_open = reused

    # ---- opening --------------------------------------------------------------------------
    @classmethod
    def open(cls, folder: str | Path, spec: dict[str, Any], digest: str, *,
             resume: bool = False, argv: str = "") -> ResultStore:
        """Create the store in ``folder``, or continue it with ``resume=True``.

        Raises
        ------
        StoreError
            A store already there without ``resume``; none there with ``resume``; corrupt;
            from another grid (``digest`` differs); in use by another run.
        """
        folder = Path(folder)
        path = folder / STORE_FILE
        if folder.exists() and not folder.is_dir():
            raise StoreError(f"--store {str(folder)!r} is a file, not a folder")
        exists = path.exists()
        if exists and not resume:
            raise StoreError(f"--store {str(folder)!r} already holds a store; give --resume to "
                             f"continue it, or another --store (it is never overwritten)")
        if not exists and resume:
            raise StoreError(f"--resume: --store {str(folder)!r} holds no store "
                             f"({STORE_FILE}); run once without --resume to create it")
        if not exists:
            folder.mkdir(parents=True, exist_ok=True)
        lock = _lock(folder)
        try:
            if not exists:
                _create(path, spec, digest)
            conn = _connect_checked(path, folder)
            _check_spec(conn, folder, spec, digest)
            with conn:
                cur = conn.execute("INSERT INTO runs (started, argv) VALUES (?, ?)",
                                   (_now(), argv))
            run = int(cur.lastrowid)
            reused = int(conn.execute("SELECT COUNT(*) FROM cases").fetchone()[0])
        except BaseException:
            lock.close()
            raise
        return cls(folder, conn, run, lock, reused)

    # ---- reading and writing ------------------------------------------------------------
    def finished_keys(self) -> set[str]:
        return {k for (k,) in self._conn.execute("SELECT key FROM cases")}

    def put_many(self, records: list[CaseRecord]) -> None:
        """Persist finished cases in one transaction (durable when this returns)."""
        if not records:
            return
        rows = [(r.key, r.cell, r.seed, r.status, r.message,
                 json.dumps(r.stats, sort_keys=True, allow_nan=True), r.wall_time_s, self.run)
                for r in records]
        with self._conn:
            self._conn.executemany(
                "INSERT INTO cases (key, cell, seed, status, message, stats, wall_time_s, run) "
                "VALUES (?, ?, ?, ?, ?, ?, ?, ?)", rows)

    def records(self) -> dict[str, CaseRecord]:
        """Every stored case by key."""
        out = {}
        for key, cell, seed, status, message, stats, wall, run in self._conn.execute(
                "SELECT key, cell, seed, status, message, stats, wall_time_s, run FROM cases"):
            out[key] = CaseRecord(key, int(cell), int(seed), int(status), message,
                                  json.loads(stats), float(wall or 0.0), int(run))
        return out

    def count_by_run(self) -> dict[int, int]:
        return {int(r): int(n) for r, n in self._conn.execute(
            "SELECT run, COUNT(*) FROM cases GROUP BY run")}

    def close(self) -> None:
        with contextlib.suppress(sqlite3.Error):
            self._conn.close()
        self._lock.close()

    def __enter__(self) -> ResultStore:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


def _lock(folder: Path) -> Any:
    fh = open(folder / ".lock", "a+")  # held for the run's lifetime
    try:
        fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        fh.close()
        raise StoreError(f"--store {str(folder)!r} is in use by another run") from None
    return fh


def _create(path: Path, spec: dict[str, Any], digest: str) -> None:
    """Build a complete empty store in a temporary file and rename it onto ``path``."""
    from cditm._version import __version__

    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent)
    os.close(fd)
    try:
        conn = sqlite3.connect(tmp)
        try:
            with conn:
                for statement in _SCHEMA:
                    conn.execute(statement)
                conn.executemany("INSERT INTO meta (key, value) VALUES (?, ?)", [
                    ("store_format", STORE_FORMAT), ("spec_digest", digest),
                    ("spec", json.dumps(spec, sort_keys=True)), ("cditm_version", __version__),
                    ("created", _now())])
        finally:
            conn.close()
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _corrupt(folder: Path, why: str) -> StoreError:
    return StoreError(f"--store {str(folder)!r}: {STORE_FILE} is corrupt or not a cditm store "
                      f"({why}); it was left as it is: move it away or give another --store")


def _connect_checked(path: Path, folder: Path) -> sqlite3.Connection:
    try:
        with open(path, "rb") as fh:
            header = fh.read(len(_HEADER))
    except OSError as exc:
        raise StoreError(f"--store {str(folder)!r}: cannot read {STORE_FILE} "
                         f"({exc.strerror})") from None
    if header != _HEADER:
        raise _corrupt(folder, "not an SQLite file")
    try:
        conn = sqlite3.connect(f"file:{path}?mode=rw", uri=True, timeout=30.0)
    except sqlite3.Error as exc:
        raise _corrupt(folder, str(exc)) from None
    try:
        check = conn.execute("PRAGMA quick_check").fetchone()[0]
        if check != "ok":
            raise _corrupt(folder, f"quick_check: {check}")
        tables = {n for (n,) in conn.execute("SELECT name FROM sqlite_master WHERE "
                                             "type='table'")}
        missing = {"meta", "runs", "cases"} - tables
        if missing:
            raise _corrupt(folder, f"no table {sorted(missing)[0]}")
        conn.execute("PRAGMA journal_mode=WAL")
        conn.execute("PRAGMA synchronous=FULL")
    except sqlite3.Error as exc:
        conn.close()
        raise _corrupt(folder, str(exc)) from None
    except BaseException:
        conn.close()
        raise
    return conn


def _check_spec(conn: sqlite3.Connection, folder: Path, spec: dict[str, Any],
                digest: str) -> None:
    meta = dict(conn.execute("SELECT key, value FROM meta"))
    if meta.get("store_format") != STORE_FORMAT:
        conn.close()
        raise _corrupt(folder, f"store format {meta.get('store_format')!r}, expected "
                               f"{STORE_FORMAT!r}")
    if meta.get("spec_digest") == digest:
        return
    conn.close()
    try:
        old = json.loads(meta.get("spec", "{}"))
    except json.JSONDecodeError:
        old = {}
    which = first_difference(old, spec)
    raise StoreError(f"--resume: --store {str(folder)!r} belongs to another grid (spec "
                     f"{str(meta.get('spec_digest'))[:12]}, this run {digest[:12]}; first "
                     f"difference: {which}); give the options it was made with, or another "
                     f"--store")


def first_difference(old: Any, new: Any, where: str = "") -> str:
    """Dotted path and values of the first difference between two JSON documents."""
    if isinstance(old, dict) and isinstance(new, dict):
        for key in sorted(set(old) | set(new)):
            path = f"{where}.{key}" if where else key
            if key not in old or key not in new or old[key] != new[key]:
                if key in old and key in new:
                    return first_difference(old[key], new[key], path)
                return f"{path}: {old.get(key)!r} in the store, {new.get(key)!r} now"
        return where or "(none)"
    return f"{where}: {old!r} in the store, {new!r} now"
