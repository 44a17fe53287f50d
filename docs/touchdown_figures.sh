#!/bin/bash
# Regenerate the figures and the table of docs/touchdown.md.
# usage: bash docs/touchdown_figures.sh PATH_TO_shimmy   (from the source directory)
set -euo pipefail
BIN=${1:-build/shimmy}
SRC=$(cd "$(dirname "$0")/.." && pwd)
IMG=$SRC/docs/img
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
mkdir -p "$IMG"

# RG-1: the paper's figs. 2 and 3
"$BIN" simulate --out "$W/rg1" >/dev/null
cp "$W/rg1/touchdown.png" "$IMG/touchdown_rg1.png"
cp "$W/rg1/accelerations.png" "$IMG/accelerations_rg1.png"

# variations of h and f1
for h in 0 2.5 5 7.5 10 12; do
    "$BIN" simulate --set contact.rolling_h=$h --out "$W/h$h" --no-plot >/dev/null
done
for f in 0.4 0.5 0.6 0.7 0.8; do
    "$BIN" simulate --set contact.f1=$f --out "$W/f$f" --no-plot >/dev/null
done
# the exact law, and a finer regularisation, for comparison
"$BIN" simulate --set contact.method=exact --out "$W/exact" --no-plot >/dev/null
"$BIN" simulate --set contact.method=exact --set contact.regularisation=1e-5 --out "$W/exact5" --no-plot >/dev/null

gnuplot <<EOF
set datafile separator ','
set key autotitle columnhead
set terminal pngcairo size 1000,800 font ',10'
set output '$IMG/touchdown_h.png'
set multiplot layout 2,1 title 'Effect of the rolling-friction coefficient h (RG-1, f1 = 0.6)'
set grid
set ylabel 'y, mm'
plot for [h in "0 5 10 12"] '$W/h'.h.'/timeseries.csv' using 1:(\$3*1000) with lines title 'h = '.h
set ylabel 'n_y, g'
set xlabel 't, s'
set yrange [-4:4]
plot for [h in "0 5 10 12"] '$W/h'.h.'/timeseries.csv' using 1:8 with lines title 'h = '.h
unset multiplot
set output '$IMG/touchdown_f1.png'
set yrange [*:*]
set multiplot layout 2,1 title 'Effect of the friction coefficient f1 (RG-1, h = 5 1/m)'
set xlabel ''
set ylabel 'y, mm'
plot for [f in "0.4 0.5 0.6 0.7 0.8"] '$W/f'.f.'/timeseries.csv' using 1:(\$3*1000) with lines title 'f1 = '.f
set ylabel 'slip w, m/s'
set xlabel 't, s'
plot for [f in "0.4 0.5 0.6 0.7 0.8"] '$W/f'.f.'/timeseries.csv' using 1:6 with lines title 'f1 = '.f
unset multiplot
EOF

# sticking: the regularised law against the set-valued treatment (the section "Sticking")
"$BIN" simulate --set contact.stick=setvalued --out "$W/sv" --no-plot >/dev/null
"$BIN" simulate --set contact.stick=setvalued --set contact.method=exact --set run.rtol=1e-10 \
    --set run.atol=1e-12 --out "$W/svref" --no-plot >/dev/null
gnuplot <<EOF
set datafile separator ','
set key autotitle columnhead
set terminal pngcairo size 1000,900 font ',10'
set output '$IMG/touchdown_stick.png'
set multiplot layout 3,1 title 'After spin-up: the regularised law (delta = 1e-4 m/s) and stick = setvalued (RG-1)'
set grid
set xrange [0.68:1.3]
set ylabel 'y, mm'
plot '$W/rg1/timeseries.csv' using 1:(\$3*1000) with lines lw 2 title 'regularised', \
     '$W/sv/timeseries.csv' using 1:(\$3*1000) with lines title 'setvalued', \
     '$W/svref/timeseries.csv' using 1:(\$3*1000) with lines dt 2 title 'setvalued, exact law, rtol 1e-10'
set ylabel 'gamma, deg'
plot '$W/rg1/timeseries.csv' using 1:(\$4*180/pi) with lines lw 2 title 'regularised', \
     '$W/sv/timeseries.csv' using 1:(\$4*180/pi) with lines title 'setvalued', \
     '$W/svref/timeseries.csv' using 1:(\$4*180/pi) with lines dt 2 title 'setvalued, exact law, rtol 1e-10'
set ylabel 'M_z, N m'
set xlabel 't, s'
plot '$W/rg1/timeseries.csv' using 1:11 with lines lw 2 title 'regularised', \
     '$W/sv/timeseries.csv' using 1:11 with lines title 'setvalued'
unset multiplot
EOF

# the table of docs/touchdown.md
/usr/bin/python3 - "$W" <<'EOF'
import json, os, sys
w = sys.argv[1]
keys = ["spinup_time", "max_abs_nx_after_spinup_g", "max_abs_ny_g", "t_max_ny", "max_abs_y",
        "max_abs_gamma", "beat_period_y", "steps", "wall_seconds"]
print("| case | " + " | ".join(keys) + " |")
print("|" + "---|" * (len(keys) + 1))
cases = [("RG-1 (table)", "rg1"), ("RG-1 exact law", "exact"), ("exact, delta = 1e-5", "exact5"),
         ("RG-1 setvalued", "sv")]
cases += [("h = %s" % h, "h%s" % h) for h in ["0", "2.5", "5", "7.5", "10", "12"]]
cases += [("f1 = %s" % f, "f%s" % f) for f in ["0.4", "0.5", "0.6", "0.7", "0.8"]]
for name, d in cases:
    s = json.load(open(os.path.join(w, d, "summary.json")))
    cells = []
    for k in keys:
        v = s[k]
        cells.append("none" if v is None else ("%d" % v if k == "steps" else "%.4g" % v))
    print("| " + name + " | " + " | ".join(cells) + " |")
EOF
