"""Run the command line as ``python -m tscobs.cli`` (as ``python -m tscobs``)."""

import sys

from tscobs.cli import main

sys.exit(main())
