"""``python -m bridge``: see :mod:`bridge.cli`."""
import sys

from bridge.cli import main

sys.exit(main())
