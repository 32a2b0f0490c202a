# PYTHON_ARGCOMPLETE_OK
"""``python -m rigsub``."""

import sys

from rigsub.cli import main

sys.exit(main())
