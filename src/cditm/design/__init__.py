"""Design of the tagline system: optimisation (``cditm optimize``) and calibration.

Modules: :mod:`.spec` (the frozen, validated optimisation spec), :mod:`.objectives` (metrics
of objectives and constraints), :mod:`.evaluate` (populations of designs as one batch of
runs), :mod:`.optimize` (differential evolution, resumable; outputs), :mod:`.pareto`
(NSGA-II Pareto fronts), :mod:`.tomlio` (designs as TOML files ``cditm simulate`` reads),
:mod:`.calibrate` (least-squares fit to a measured record).
"""

from cditm.design.spec import OptimizeSpec, load_spec

__all__ = ["OptimizeSpec", "load_spec"]
