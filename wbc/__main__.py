"""``python -m wbc``: the same as the ``wbc`` command."""

import sys

from wbc.cli import main

sys.exit(main())
