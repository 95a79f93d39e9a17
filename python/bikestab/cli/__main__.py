"""``python -m bikestab.cli ARGS``: the same as ``bikestab ARGS``."""

from bikestab.cli.commands import run

if __name__ == "__main__":  # pragma: no cover
    run()
