"""``python -m cditm``: the ``cditm`` command."""

import sys

from cditm.cli import main

sys.exit(main())
