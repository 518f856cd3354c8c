"""Keep numba's on-disk cache consistent across the package's compiled modules.

numba checks a cached function against its own source file only. The kernels here call
compiled functions of other modules (each law's RK4 loop inlines ``core/rk4.py`` and
``core/pendulum.py``), so an edit of ``core/pendulum.py`` would leave the laws' cached loops
in place, running the old code. This guard hashes the sources of every compiled module
together and, when the hash changes, removes the package's numba cache files so everything
recompiles once. It runs when ``cditm`` is imported, before any kernel is loaded.
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterable
from pathlib import Path

COMPILED_PATTERNS = ("core/*.py", "laws/*.py", "sea/irregular.py")


def compiled_modules(root: Path) -> tuple[str, ...]:
    """Source files (relative to ``root``) whose compiled functions may inline each other."""
    return tuple(sorted({p.relative_to(root).as_posix() for pattern in COMPILED_PATTERNS
                         for p in root.glob(pattern)}))
STAMP = "cditm-jit-sources.sha256"


def sources_digest(root: Path, modules: Iterable[str]) -> str:
    """SHA-256 of the named source files under ``root`` (missing files count as empty)."""
    h = hashlib.sha256()
    for name in modules:
        path = root / name
        h.update(name.encode())
        h.update(path.read_bytes() if path.is_file() else b"")
    return h.hexdigest()


def ensure_consistent_cache(root: Path, modules: Iterable[str] | None = None) -> bool:
    """Drop stale numba cache files under ``root``; return True if any were dropped.

    ``modules`` defaults to :func:`compiled_modules`. Does nothing (returns False) when the
    folder is read-only: numba then caches elsewhere.
    """
    modules = tuple(compiled_modules(root) if modules is None else modules)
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
