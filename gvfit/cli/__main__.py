"""``python -m gvfit.cli ...``: the same as the ``gvfit`` console script."""

import sys

from gvfit.cli import main

sys.exit(main())
