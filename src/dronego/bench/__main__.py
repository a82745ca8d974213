"""``python -m dronego.bench``: see :mod:`dronego.bench`."""

import sys

from dronego.bench import main

sys.exit(main())
