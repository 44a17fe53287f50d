#!/bin/bash
# Regenerate the figures and the numbers of docs/bifurcation.md.
# usage: bash docs/bifurcation_figures.sh PATH_TO_shimmy   (from the source directory)
set -euo pipefail
BIN=${1:-build/shimmy}
SRC=$(cd "$(dirname "$0")/.." && pwd)
IMG=$SRC/docs/img
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
mkdir -p "$IMG"

# the nose-gear benchmark over speed, then speed and vertical load
"$BIN" bifurcation "$SRC/examples/nosegear.ini" --param nosegear.speed=0.5:100 --at 20,30,45 \
    --out "$W/nose"
cp "$W/nose/bifurcation.png" "$IMG/bifurcation_nosegear.png"
"$BIN" bifurcation "$SRC/examples/nosegear.ini" --param nosegear.speed=0.5:100 \
    --param2 nosegear.vertical_load=10000:120000 --no-cycles --out "$W/nose2" > /dev/null
cp "$W/nose2/bifurcation_2p.png" "$IMG/bifurcation_nosegear_2p.png"

# Somieski's caster with a side force that saturates at 44 kN (0.8 F_z)
"$BIN" bifurcation "$SRC/examples/somieski.ini" --model classical --param run.speed=1:100 \
    --set tyre.side_force_limit=44000 --at 50 --out "$W/som"
cp "$W/som/bifurcation.png" "$IMG/bifurcation_somieski.png"

# RG-1 rolling on its spot (the regularised exact law): speed and load, then f1 and h
"$BIN" bifurcation --model friction --set contact.method=exact --param run.speed=5:120 \
    --param2 contact.normal_load=2000:60000 --out "$W/rg1"
cp "$W/rg1/bifurcation.png" "$IMG/bifurcation_rg1_friction.png"
cp "$W/rg1/bifurcation_2p.png" "$IMG/bifurcation_rg1_friction_2p.png"
python3 - "$W" <<'PY'
import csv, json, sys
w = sys.argv[1]
for case in ("nose", "som", "rg1"):
    j = json.load(open(f"{w}/{case}/bifurcation.json"))
    p1 = j["parameters"][0]
    for p in j["special_points"]:
        if p["kind"] in ("equilibria", "cycles"):
            amp = p.get("amplitude", {})
            big = max(amp, key=lambda k: abs(amp[k]) if amp[k] is not None else 0) if amp else None
            print(case, p["type"], p["kind"], f"{p[p1]:.9g}", p["period"],
                  "stable" if p.get("stable") else "unstable", big, amp.get(big) if big else "")
    g = list(csv.DictReader(open(f"{w}/{case}/bifurcation_grid.csv"))) if case == "rg1" else []
    if g:
        m = [float(r["max_real_part"]) for r in g if r["max_real_part"] != "nan"]
        print(case, "grid", len(g), "cells, largest real part", max(m), "smallest", min(m))
PY
