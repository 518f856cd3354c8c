"""``python -m cditm.cli``: the ``cditm`` command."""

import sys

from cditm.cli import main

sys.exit(main())
