"""``python -m cditm``: the ``cditm`` command, with the console script's handling of Ctrl-C."""

import sys

from _cditm_console import main

sys.exit(main())
