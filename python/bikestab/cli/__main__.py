"""``python -m bikestab.cli ARGS``: the same as ``bikestab ARGS``."""

import sys

from bikestab.cli.commands import main

if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
