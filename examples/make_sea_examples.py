"""Write the sea examples: the parametric vessel's RAOs as a cditm CSV table and as a
Capytaine-layout NetCDF dataset (``python examples/make_sea_examples.py``).

The tables hold the built-in parametric vessel with its roll damping fixed at 11 % of
critical, the equivalent linear damping the vessel reaches at sea state 6 in beam seas
(:meth:`cditm.sea.vessel.ParametricVessel.equivalent_roll_damping`): a RAO table is linear.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from cditm.sea.vessel import ParametricVessel, write_rao_csv

HERE = Path(__file__).parent
HEADINGS = (0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0)
OMEGA = np.round(np.arange(0.10, 3.0001, 0.025), 4)
VESSEL = ParametricVessel(roll_damping=0.11, roll_quadratic=0.0)


def capytaine_dataset(vessel, omega, headings):
    """The RAOs in the layout of ``cpt.post_pro.rao`` after ``separate_complex_values``.

    Inverse of :func:`cditm.sea.vessel.read_rao_netcdf`'s mapping: Capytaine's x forward
    (= y1), y to port (= -x1); ``beta = -heading``; complex amplitudes for ``exp(-i w t)``.
    """
    import xarray as xr

    dofs = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
    sign = {"Roll": 1.0, "Pitch": -1.0}
    values = np.zeros((omega.size, len(headings), len(dofs), 2))
    for j, h in enumerate(headings):
        raos = vessel.rao(omega, h)
        for k, name in enumerate(dofs):
            z = raos.get(name.lower())
            if z is None:
                continue
            x = np.conj(sign[name] * z)
            values[:, j, k, 0], values[:, j, k, 1] = x.real, x.imag
    beta = np.array([math.radians(-h) % (2 * math.pi) for h in headings])
    da = xr.DataArray(values, dims=("omega", "wave_direction", "radiating_dof", "complex"),
                      coords={"omega": omega, "wave_direction": beta,
                              "radiating_dof": list(dofs), "complex": ["re", "im"]},
                      name="RAO", attrs={"long_name": "response amplitude operator"})
    ds = da.to_dataset()
    ds.coords["g"] = 9.80665
    ds.coords["rho"] = 1025.0
    ds.coords["water_depth"] = np.inf
    ds.attrs["note"] = ("cditm parametric vessel in the layout of capytaine.post_pro.rao + "
                        "capytaine.io.xarray.separate_complex_values")
    return ds.sortby("wave_direction")


def main() -> None:
    csv = HERE / "rao_parametric.csv"
    write_rao_csv(VESSEL, csv, omega=OMEGA, headings=HEADINGS)
    text = csv.read_text()
    csv.write_text("# Example RAO table (cditm format, see cditm.sea.vessel): the built-in "
                   "parametric vessel\n# (L 90 m, B 20 m, roll 10 s with 11 % equivalent "
                   "damping, pitch 7 s / 30 %), every 45 deg.\n" + text)
    capytaine_dataset(VESSEL, OMEGA, HEADINGS).to_netcdf(HERE / "rao_capytaine.nc",
                                                        engine="scipy")
    print(f"wrote {csv} and {HERE / 'rao_capytaine.nc'}")


if __name__ == "__main__":
    main()
