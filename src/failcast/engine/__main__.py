"""``python -m failcast.engine``: the same as ``failcast-engine``."""

import sys

from failcast.engine.builder import main

sys.exit(main())
