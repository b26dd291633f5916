"""``python -m pinsmc.cli``."""

import sys

try:
    from pinsmc.cli import run
except KeyboardInterrupt:  # Ctrl-C while importing: exit 130 like anywhere else, without a traceback
    sys.exit(130)

run()
