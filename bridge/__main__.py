"""``python -m bridge``: see :mod:`bridge.cli.main`."""
import sys

from bridge.cli.main import main

sys.exit(main())
