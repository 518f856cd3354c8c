"""The worked example of docs/extending.md runs as written: a new law is one module."""

from __future__ import annotations

import importlib
import re
import sys
from pathlib import Path

import numpy as np

import cditm

DOC = Path(__file__).resolve().parents[1] / "docs" / "extending.md"


def test_the_documented_spring_law_runs_from_its_own_module(request, monkeypatch):
    code = re.search(r"```python\n# mylaws\.py\n(.*?)```", DOC.read_text(), re.S).group(1)
    folder = Path(request.config.cache.mkdir("cditm_doc_law"))  # stable: numba caches there
    path = folder / "mylaws_doc.py"
    if not path.exists() or path.read_text() != code:
        path.write_text(code)
    monkeypatch.syspath_prepend(str(folder))
    try:
        importlib.import_module("mylaws_doc")
        assert "spring" in cditm.law_names()
        r = cditm.simulate(law="spring", t_end=12.0)
        assert r.success
        st = r.statics
        for k in range(3):  # inside its band, and really moving
            assert st.F_s[k] - st.delta[k] - 1e-9 <= r[f"T{k + 1}"].min()
            assert r[f"T{k + 1}"].max() <= st.F_s[k] + st.delta[k] + 1e-9
        assert np.ptp(r["T1"]) > 1.0
        # at rest on a fixed base every spring sits at its pre-tension
        still = cditm.simulate(law="spring", t_end=5.0, excitation=cditm.FixedBase())
        np.testing.assert_allclose(still["T2"], st.F_s[1], atol=1e-9)
    finally:
        from cditm.laws import _REGISTRY

        _REGISTRY.pop("spring", None)
        sys.modules.pop("mylaws_doc", None)
