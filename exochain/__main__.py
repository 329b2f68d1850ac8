"""``python -m exochain``: the same as the ``exochain`` command."""

import sys

from exochain.cli import main

sys.exit(main())
