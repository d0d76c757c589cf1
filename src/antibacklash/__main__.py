"""``python -m antibacklash``: the command line (:func:`antibacklash.cli.main`)."""

import sys

from .cli import main

sys.exit(main())
