"""Keep numba's on-disk cache consistent across the package's compiled modules.

numba checks a cached function against its own source file only. The kernels here call
compiled functions of other modules (the RK4 loop inlines ``dynamics.rhs``, which calls the
tension laws), so an edit of ``dynamics.py`` would leave the RK4 loop's cache in place, running
the old code. This guard hashes the sources of every compiled module together and, when the
hash changes, removes the package's numba cache files so everything recompiles once. It runs
when ``cditm`` is imported, before any kernel is loaded.
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterable
from pathlib import Path

COMPILED_MODULES = ("dynamics.py", "kinematics.py", "solvers/rk4.py", "sea/irregular.py")
STAMP = "cditm-jit-sources.sha256"


def sources_digest(root: Path, modules: Iterable[str]) -> str:
    """SHA-256 of the named source files under ``root`` (missing files count as empty)."""
    h = hashlib.sha256()
    for name in modules:
        path = root / name
        h.update(name.encode())
        h.update(path.read_bytes() if path.is_file() else b"")
    return h.hexdigest()


def ensure_consistent_cache(root: Path, modules: Iterable[str] = COMPILED_MODULES) -> bool:
    """Drop stale numba cache files under ``root``; return True if any were dropped.

    Does nothing (returns False) when the folder is read-only: numba then caches elsewhere.
    """
    modules = tuple(modules)
    digest = sources_digest(root, modules)
    stamp_dir = root / "__pycache__"
    stamp = stamp_dir / STAMP
    try:
        if stamp.is_file() and stamp.read_text().strip() == digest:
            return False
        dropped = False
        for pattern in ("*.nbi", "*.nbc"):
            for f in root.rglob(f"__pycache__/{pattern}"):
                f.unlink(missing_ok=True)
                dropped = True
        stamp_dir.mkdir(exist_ok=True)
        stamp.write_text(digest + "\n")
        return dropped
    except OSError:
        return False


ensure_consistent_cache(Path(__file__).parent)
