#!/bin/bash
# Regenerate the figures and the tables of docs/landing.md.
# usage: bash docs/landing_figures.sh PATH_TO_shimmy   (from the source directory)
set -euo pipefail
BIN=${1:-build/shimmy}
SRC=$(cd "$(dirname "$0")/.." && pwd)
IMG=$SRC/docs/img
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
mkdir -p "$IMG"
INI=$SRC/examples/rg1_landing.ini

# RG-1L: the reference landing, and the same at the CS friction limit 0.8
"$BIN" simulate "$INI" --out "$W/rg1l" >"$W/rg1l.txt"
cp "$W/rg1l/loads.png" "$IMG/landing_rg1l_loads.png"
cp "$W/rg1l/strut.png" "$IMG/landing_rg1l_strut.png"
"$BIN" simulate "$INI" --set contact.f1=0.8 --set contact.f2=0.8 --out "$W/f08" --no-plot >/dev/null

# the CS 25.473 cases: both weights at their sink speeds, three speeds, friction 0.4 and 0.8
"$BIN" sweep "$INI" --vary landing.weight=landing,takeoff --vary run.speed=60,70,80 \
    --vary contact.f1=0.4,0.8 --vary contact.f2=0.4,0.8 --out "$W/cs" >/dev/null
cp "$W/cs/loads_envelope.png" "$IMG/landing_envelope.png"

/usr/bin/python3 - "$W" "$INI" <<'EOF'
import csv, json, math, sys
w = sys.argv[1]
J, V = 12.0, 70.0  # RG-1's wheel: J_y0, and the speed of RG-1L

def run(name, f):
    s = json.load(open(f"{w}/{name}/summary.json"))
    rows = list(csv.DictReader(open(f"{w}/{name}/timeseries.csv")))
    peak = max(rows, key=lambda r: float(r["N"]))
    R = float(peak["rolling_radius"])            # the rolling radius under the peak load
    friction = max(-float(r["F_x"]) for r in rows if float(r["t"]) < s["spinup_time"])
    FV, ts = s["max_N"], s["t_max_N"]            # Appendix D's F_Vmax and its rise time
    t_su = math.sqrt(2 * J * V * ts / (f * R * R * FV))
    FH = math.sqrt(2 * J * V * f * FV / ts) / R
    cap = f * FV                                 # the estimate never exceeds f F_Vmax
    print(f"| f = {f} | {FV/1e3:.1f} kN at {ts*1e3:.1f} ms | {s['spinup_time']*1e3:.1f} ms "
          f"| {t_su*1e3:.1f} ms{' (> t_s)' if t_su > ts else ''} "
          f"| {friction/1e3:.1f} | {s['spinup_drag']/1e3:.1f} | {min(FH, cap)/1e3:.1f}"
          f"{' (f F_Vmax)' if FH > cap else ''} | {s['springback_drag']/1e3:.1f} "
          f"| {min(FH, cap)/1e3:.1f} | {0.25*FV/1e3:.1f} |")

print("| RG-1L | peak vertical | spin-up, shimmy | spin-up, App. D | friction drag, kN "
      "| spin-up axle drag, kN | App. D drag, kN | spring-back, kN | App. D spring-back, kN "
      "| 25 % of vertical, kN |")
print("|---|---|---|---|---|---|---|---|---|---|")
run("rg1l", 0.6)
run("f08", 0.8)
print()
print("| design load | value | vertical load then | time | case: weight, speed, f1, f2 |")
print("|---|---|---|---|---|")
for r in csv.DictReader(open(f"{w}/cs/design_loads.csv")):
    print(f"| {r['load']} | {float(r['value_N'])/1e3:.1f} kN | {float(r['vertical_N'])/1e3:.1f} kN "
          f"| {float(r['time_s'])*1e3:.1f} ms | {r['landing.weight']}, {r['run.speed']} m/s, "
          f"{r['contact.f1']}, {r['contact.f2']} |")
EOF
sed -n '2,100p' "$W/rg1l.txt"
