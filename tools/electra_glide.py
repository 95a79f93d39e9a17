#!/usr/bin/env python3
"""Write the bundled vehicle file of the Harley-Davidson Electra-Glide from the Calspan data.

Regenerate (from the repository root)::

    python3 tools/electra_glide.py            # writes python/bikestab/data/vehicles/electra_glide.toml
    python3 tools/electra_glide.py --check    # exit 1 if the committed file differs

Input: the data sheet bundled with the package, ``python/bikestab/data/calspan/electra_glide.toml``
(Roland 1973, Figure 3). The conversion and its assumptions A1-A16 are in
:mod:`bikestab.calspan` (the package needs them for the motorcycle study's sign
sensitivity); this script only renders the vehicle file, repeating the assumptions in it.
"""

from __future__ import annotations

import argparse
import sys
import tomllib
from pathlib import Path

from bikestab import calspan

ROOT = Path(__file__).resolve().parents[1]
SOURCE = ROOT / "python" / "bikestab" / "data" / "calspan" / "electra_glide.toml"
TARGET = ROOT / "python" / "bikestab" / "data" / "vehicles" / "electra_glide.toml"


#: Where each tyre, compliance and damper value comes from (written beside it in the file).
PROVENANCE = {
    "C_alpha": "A8: Calspan data 0.101 /deg",
    "C_gamma": "A8: Calspan data 0.0115 /deg",
    "C_Malpha": "A10: ASSUMED pneumatic trail 0.03 m x C_alpha; no confirmed source",
    "C_Mgamma": "A10: none in the data; Sharp (1971) tyre taken to have none (not confirmed)",
    "C_Mx": "A9: half the 5.10 in section width (Doria & Roa 2017 rule for bicycle tyres)",
    "sigma_alpha": "A11: ASSUMED 0.75 ft; Sharp (1971) value NOT confirmed",
    "sigma_gamma": "A11: 0.1 sigma_alpha (bikestab default)",
    "C_alpha3": "A8: Calspan data -0.00041 /deg^3 (time responses with tyres='cubic' only)",
    "k_beta": "A12: ASSUMED; no confirmed source",
    "c_beta": "A12: ASSUMED; no confirmed source",
    "h_beta": "A12: ASSUMED (near the lower fork crown)",
    "c_delta": "A12: Calspan data 0.59 in-lb/(deg/s)",
}


def render(conv: dict, sheet: dict | None = None) -> str:
    """The vehicle file text (the nested layout of Bicycle.from_file plus the extra
    tables [tyre], [compliance], [steering], [saddle])."""
    from bikestab import Bicycle

    doc = calspan.__doc__.split("Assumptions (A1-A16)")[1].strip("\n-")
    head = [
        "# Harley-Davidson Electra-Glide, standard configuration, with a 220 lb rider, converted",
        "# from the Calspan data (Roland 1973, Figure 3; bikestab/data/calspan/electra_glide.toml)",
        "# by tools/electra_glide.py. Do not edit: rerun the script. SI units, angles in rad.",
        "# Assumptions:",
        *("#" + (" " + line if line else "") for line in doc.strip("\n").splitlines()),
    ]
    bike = Bicycle(conv["bike"], name="electra_glide")
    body = bike.to_toml()
    tables = [
        "[tyre]   # both tyres, normalised by static load",
        *(f"{k} = {v!r}   # {PROVENANCE[k]}" for k, v in conv["tyre"].items()),
    ]
    tables += ["[compliance]   # assumed (A12); the motorcycle study's primary model has a rigid front"]
    tables += [f"{k} = {v!r}   # {PROVENANCE[k]}" for k, v in conv["compliance"].items()]
    tables += ["[steering]", f"c_delta = {conv['c_delta']!r}   # N m s/rad; {PROVENANCE['c_delta']}"]
    tables += [
        "[saddle]   # point of the saddle force [m]",
        *(f"{k} = {v!r}" for k, v in conv["saddle"].items()),
    ]
    sheet = calspan.load_sheet() if sheet is None else sheet
    tables += [
        "# No [aero] table: the bundled vehicle has no aerodynamics (A15). The data sheet's, by",
        "# bikestab.calspan.electra_glide_aero() (A13-A15), for Vehicle.with_aero or a copy of this file:",
        "# [aero]",
        *(f"# {k} = {v!r}" for k, v in calspan.convert_aero(sheet).items()),
    ]
    return "\n".join(head) + "\n" + body + "\n".join(tables) + "\n"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--check", action="store_true", help="compare with the committed file, write nothing")
    p.add_argument("--source", type=Path, default=SOURCE)
    args = p.parse_args(argv)
    sheet = tomllib.loads(args.source.read_text(encoding="utf-8"))
    text = render(calspan.convert(sheet), sheet)
    if args.check:
        same = TARGET.read_text(encoding="utf-8") == text
        print(f"{TARGET}: {'up to date' if same else 'differs from the conversion'}")
        return 0 if same else 1
    TARGET.write_text(text, encoding="utf-8")
    print(f"wrote {TARGET}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
