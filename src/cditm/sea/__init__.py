"""Irregular ship motion: sea states, wave spectra, vessel response (RAO) and recorded motion.

Modules: :mod:`~cditm.sea.spectra` (JONSWAP, Pierson-Moskowitz, DNV-RP-C205),
:mod:`~cditm.sea.states` (WMO sea-state code table), :mod:`~cditm.sea.vessel` (RAO tables and
the built-in parametric vessel, Froude scaling), :mod:`~cditm.sea.irregular` (the
:class:`IrregularMotion` excitation) and :mod:`~cditm.sea.recorded` (the
:class:`RecordedMotion` excitation from a CSV record).
"""

from cditm.sea.irregular import IrregularMotion, SeaSpec
from cditm.sea.recorded import RecordedMotion, read_motion_csv
from cditm.sea.spectra import dnv_gamma, jonswap, pierson_moskowitz, spectral_moment
from cditm.sea.states import SEA_STATES, SeaState, sea_state
from cditm.sea.vessel import DOFS, ParametricVessel, RAOTable, read_rao_csv, write_rao_csv

__all__ = [
    "DOFS", "SEA_STATES", "IrregularMotion", "ParametricVessel", "RAOTable", "RecordedMotion",
    "SeaSpec", "SeaState", "dnv_gamma", "jonswap", "pierson_moskowitz", "read_motion_csv",
    "read_rao_csv", "sea_state", "spectral_moment", "write_rao_csv",
]
