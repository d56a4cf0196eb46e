"""``python -m gui``: the editor."""

import sys

from .app import main

sys.exit(main())
