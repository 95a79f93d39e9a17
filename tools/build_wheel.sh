#!/usr/bin/env bash
# Build the wheel for users without a Rust toolchain (README.md, "Install without Rust"):
# one abi3 wheel (any CPython >= 3.11) for x86-64 Linux, which maturin's built-in
# auditwheel check tags with the oldest manylinux policy the library satisfies (glibc
# 2.35 when built on Debian 12: manylinux_2_35). Needs Rust here; the wheel then installs
# with pip alone:   bash tools/build_wheel.sh && pip install dist/bikestab-*.whl
# Extra arguments go to `maturin build` (e.g. `--zig --compatibility manylinux_2_28` for
# older glibc, after `pip install ziglang`).
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m pip install -q 'maturin>=1.9.3,<2'
# `python3 -m maturin` finds its binary in this interpreter's scripts directory; a venv
# that borrows maturin from system site-packages has it on PATH instead.
maturin() { if python3 -m maturin --version >/dev/null 2>&1; then python3 -m maturin "$@"; else command maturin "$@"; fi; }
rm -f dist/bikestab-*.whl
maturin build --release --out dist "$@"
ls -l dist/bikestab-*.whl
