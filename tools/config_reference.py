"""Write config/README.md, the configuration reference, from the config schema.

``python3 tools/config_reference.py`` rewrites it; ``--check`` only says
whether it is current (exit 1 if not). tests/test_style.py runs the check.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from failcast.atomic import write_text
from failcast.schema import markdown_reference

REFERENCE = Path(__file__).resolve().parents[1] / "config" / "README.md"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if the file is stale")
    args = parser.parse_args(argv)
    text = markdown_reference() + "\n"
    current = REFERENCE.exists() and REFERENCE.read_text() == text
    if args.check:
        if not current:
            print(f"{REFERENCE} is stale: run python3 tools/config_reference.py", file=sys.stderr)
        return 0 if current else 1
    if not current:
        write_text(REFERENCE, text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
