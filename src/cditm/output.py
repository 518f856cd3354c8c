"""Writing results to disk, atomically.

Every file is written to a temporary file in the target's folder and then renamed over the
target (:func:`atomic_path`), so an interrupted run never leaves a half-written file.
Supported formats: NetCDF (``.nc``, via xarray's SciPy backend, NetCDF-3 64-bit) and CSV
(``.csv``: ``#`` header lines with version, units and configuration, then a header row whose
first column is ``t``).
"""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from cditm.errors import ConfigError

OUTPUT_FORMATS = (".nc", ".csv")


def check_output_path(path: str | Path, allowed: tuple[str, ...] = OUTPUT_FORMATS,
                      option: str = "--out") -> Path:
    """Validate the extension and folder of an output path before any work is done."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in allowed:
        raise ConfigError(
            f"{option} {str(path)!r}: unsupported output extension {suffix or '(none)'!r}; "
            f"allowed: {', '.join(allowed)}"
        )
    if path.is_dir():
        raise ConfigError(f"{option} {str(path)!r} is a folder, not a file")
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise ConfigError(f"{option} {str(path)!r}: folder {str(folder)!r} does not exist")
    return path


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it onto ``path`` on success."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent or ".")
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        os.chmod(tmp_path, 0o666 & ~_umask())  # mkstemp makes 0600; give the usual mode
        os.replace(tmp_path, path)
    except BaseException:
        tmp_path.unlink(missing_ok=True)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_text(path: str | Path, text: str) -> None:
    """Write ``text`` to ``path`` atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")


def write_netcdf(ds: Any, path: str | Path) -> None:
    """Write an ``xarray.Dataset`` to NetCDF atomically."""
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="scipy", format="NETCDF3_64BIT")


def write_csv(ds: Any, path: str | Path) -> None:
    """Write an ``xarray.Dataset`` with one dimension to CSV atomically.

    The first column is the dimension coordinate (``t``); ``#`` lines before the header give
    the units of each column and every global attribute (configuration as JSON, version).
    """
    (dim,) = ds.dims
    names = [dim, *ds.data_vars]
    columns = [np.asarray(ds[dim].values, dtype=float)]
    columns += [np.asarray(ds[n].values, dtype=float) for n in ds.data_vars]
    units = {n: ds[n].attrs.get("units", "") for n in names}
    lines = [f"# {k}: {v}" for k, v in ds.attrs.items()]
    lines.append("# units: " + json.dumps(units))
    with atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8", newline="") as fh:
        fh.write("\n".join(lines) + "\n")
        fh.write(",".join(names) + "\n")
        np.savetxt(fh, np.column_stack(columns), delimiter=",", fmt="%.10g")


def write_dataset(ds: Any, path: str | Path) -> None:
    """Write ``ds`` in the format given by the extension of ``path``."""
    path = check_output_path(path)
    if path.suffix.lower() == ".nc":
        write_netcdf(ds, path)
    else:
        write_csv(ds, path)


def write_table_csv(path: str | Path, header: list[str], rows: list[list[Any]],
                    comments: dict[str, Any] | None = None) -> None:
    """Write a table (one row per case) to CSV atomically, ``#`` comment lines first."""
    import csv

    with atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8", newline="") as fh:
        for key, value in (comments or {}).items():
            fh.write(f"# {key}: {value}\n")
        writer = csv.writer(fh)
        writer.writerow(header)
        for row in rows:
            writer.writerow([f"{v:.10g}" if isinstance(v, float) else v for v in row])
