"""``python -m uvms_pin.cli``: the ``uvms`` command."""

import sys

from uvms_pin.cli.app import main

sys.exit(main())
