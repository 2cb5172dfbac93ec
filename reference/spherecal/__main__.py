"""``python -m spherecal``: the ``spherecal`` command."""

import sys

from .cli import main

sys.exit(main())
