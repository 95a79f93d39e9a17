#!/usr/bin/env python3
"""The Electra-Glide's weave with the rider leaning on a hinge (issue 17, item 3).

Prints, for the bundled model (relaxation tyres) and the Calspan-like no-lag model, the
weave eigenvalue's real part at 70, 80 and 87 mph, the weave onset and the wobble's real
part at 80 mph, with the rider
locked (Calspan's weave runs) and hinged at an ASSUMED height of 0.7 m with an ASSUMED
damping of 100 N m s/rad and lean stiffnesses from 2e3 to 1e5 N m/rad (the data sheet
gives none of the three: assumption A16 of bikestab/calspan.py). Softer hinges are left
out: below about 2e3 N m/rad the rider's own lean mode (label "rider") and the weave
hybridise, so a "weave" column would mix modes.
The table in
docs/motorcycle_study.md ("Rider lean") is this output::

    python3 tools/rider_lean_weave.py
"""

from __future__ import annotations

from bikestab import Vehicle, calspan
from bikestab.studies.calspan_models import configure
from bikestab.studies.calspan_variations import evaluate
from bikestab.studies.motorcycle import MPH, label_weave_wobble

HINGE, DAMPING = 0.7, 100.0
STIFFNESSES = (None, 1e5, 1e4, 5e3, 2e3)


def main() -> None:
    base = Vehicle.named("electra_glide")
    print("| model | rider lean k [N m/rad] | weave 70 mph | 80 mph | 87 mph | onset [mph] | wobble 80 mph |")
    print("|---|---|---|---|---|---|---|")
    for name in ("relaxation", "no lag"):
        for k in STIFFNESSES:
            veh = configure(base, name)
            if k is not None:
                veh = veh.with_rider_lean(calspan.electra_glide_rider_lean(HINGE, k, DAMPING), "assumed (A16)")
            rows = [evaluate(veh, mph * MPH, {}) for mph in (70.0, 80.0, 87.0)]
            re = " | ".join(f"{r['eig_real_1_per_s']:+.3f}" for r in rows)
            onset = rows[0]["weave_onset_mph"]
            wobble = label_weave_wobble(veh.model("rigid"), [80.0 * MPH])["wobble"][0].real
            onset_text = "none" if onset != onset else f"{onset:.1f}"
            print(f"| {name} | {'locked' if k is None else f'{k:g}'} | {re} | {onset_text} | {wobble:+.3f} |")


if __name__ == "__main__":
    main()
