#!/usr/bin/env bash
# The project's test command (README.md): install bikestab with its test extras, then run
# the Rust tests, clippy and the Python tests (pytest + hypothesis + doctests). Everything
# they read is in the repository (reference data: tests/reference/).
set -euo pipefail
cd "$(dirname "$0")/.."
# BIKESTAB_EXTRAS adds extras, e.g. test,serve,browser (.ci/run) for the explorer tests.
python3 -m pip install -q -e ".[${BIKESTAB_EXTRAS:-test}]"
cargo test --workspace --exclude bikestab --release
cargo clippy --workspace --all-targets -- -D warnings
# Exit 5 = no tests collected (a wrong directory or a broken conftest): fail, and say so.
python3 -m pytest -q || {
  rc=$?
  [ "$rc" -eq 5 ] && echo "tools/test.sh: pytest collected no tests" >&2
  exit "$rc"
}
python3 -m mypy.stubtest bikestab._core
