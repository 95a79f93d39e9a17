#!/usr/bin/env python3
"""Smoke test of an installed bikestab (the wheel, in .ci/run): the API outside a source
checkout, against the benchmark's known critical speeds and the bundled data."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import bikestab
from bikestab.studies import motorcycle


def main() -> int:
    where = Path(bikestab.__file__).resolve()
    assert "site-packages" in where.parts, f"bikestab imported from {where}, not an installed wheel"
    bike = bikestab.Bicycle.named("benchmark")
    crit = bikestab.Whipple(bike).critical_speeds()
    # Meijaard et al. (2007): weave 4.2923825363, capsize 6.0242620154 m/s
    assert math.isclose(crit.weave_speed, 4.292382536341104, abs_tol=1e-10), crit
    assert math.isclose(crit.capsize_speed, 6.0242620153883589, abs_tol=1e-10), crit
    sweep = bikestab.Extended(bike).sweep(bikestab.parse_speeds("0:10:0.5"))
    print(sweep.indexes(0, 10))
    assert set(bikestab.bundled_names()) >= {"benchmark", "pista_rider", "browser_jason", "electra_glide"}
    table = motorcycle.sign_sensitivity([20.0, 35.0])  # the bundled Calspan data sheet
    assert len(table) > 0 and table["real"].notna().all(), table
    print(f"wheel smoke test ok: bikestab {where.parent}, weave {crit.weave_speed}, capsize {crit.capsize_speed}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
