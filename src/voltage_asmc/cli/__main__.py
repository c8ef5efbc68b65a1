"""``python -m voltage_asmc.cli``: the same as the ``voltage-asmc`` command."""

import sys

from .app import main

if __name__ == "__main__":
    sys.exit(main())
