"""``python -m failcast.bench``: the same as ``failcast-bench``."""

import sys

from failcast.bench import main

sys.exit(main())
