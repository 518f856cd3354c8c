"""Regenerate examples/synthetic_rig_roll8.csv: a SYNTHETIC rig record made by cditm itself.

Table 1 at 8 deg roll (damping law), delayed by 0.25 s, Gaussian noise of 0.3 deg and 0.2 N
from a seeded numpy Generator. It stands in for a measurement in the tests and the README;
it is not one. Usage: ``python examples/make_synthetic_rig.py [OUT.csv]``.
"""

import sys
from pathlib import Path

from cditm.studies.rigdata import write_synthetic_csv

if __name__ == "__main__":
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).with_name(
        "synthetic_rig_roll8.csv")
    print(write_synthetic_csv(out))
