"""Root pytest configuration: doctest collection imports every module of
``python/bikestab``; the explorer's web app needs the optional ``serve`` extra, and the
deprecated aliases at the old module paths (``bikestab.grid``, ...) warn when imported,
which ``filterwarnings = error`` would turn into collection errors (tests/test_moved.py
imports them on purpose)."""

import importlib.util

from bikestab._moved import MOVED

collect_ignore = [] if importlib.util.find_spec("starlette") else ["python/bikestab/explorer/app.py"]
collect_ignore += [f"python/{old.replace('.', '/')}.py" for old in MOVED]
