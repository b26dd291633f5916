"""``python -m pinsmc.cli``."""

from pinsmc.cli import run

run()
