#!/bin/bash
# Regenerate the figures and the numbers of docs/studies.md (RG-1 parameter studies).
# usage: bash docs/studies_figures.sh PATH_TO_shimmy [WORK_DIR]   (WORK_DIR kept if given)
set -euo pipefail
BIN=${1:-build/shimmy}
SRC=$(cd "$(dirname "$0")/.." && pwd)
IMG=$SRC/docs/img
CFG=$SRC/examples/rg1.ini
if [ $# -ge 2 ]; then W=$2; mkdir -p "$W"; else W=$(mktemp -d); trap 'rm -rf "$W"' EXIT; fi
mkdir -p "$IMG"
rm -rf "$W/h" "$W/f1" "$W/speed" "$W/map" "$W/conv" "$W/ramp" "$W/f1_03"

"$BIN" sweep "$CFG" --vary contact.rolling_h=0:12:25 --out "$W/h"
"$BIN" sweep "$CFG" --vary contact.f1=0.3:0.9:25 --out "$W/f1"
"$BIN" sweep "$CFG" --vary run.speed=40:90:26 --out "$W/speed"
"$BIN" sweep "$CFG" --vary contact.rolling_h=0:12:13 --vary contact.f1=0.3:0.9:13 --out "$W/map"
# is the jagged n_y numerical? regularisation and tolerance
"$BIN" sweep "$CFG" --vary contact.regularisation=1e-3,3e-4,1e-4,3e-5,1e-5 \
    --vary run.rtol=1e-6,1e-8 --no-plot --out "$W/conv"
# a rising normal load instead of the paper's constant one
"$BIN" sweep "$CFG" --set contact.load_initial=0 --set contact.load_rise_time=0.1 --set contact.load=ramp \
    --vary contact.load_rise_time=0.02,0.05,0.1,0.2 --no-plot --out "$W/ramp"
"$BIN" simulate "$CFG" --set contact.f1=0.3 --out "$W/f1_03" >/dev/null
cp "$W/h/sweep.png" "$IMG/studies_h_all.png"
cp "$W/map/sweep_map.png" "$IMG/studies_map_all.png"
cp "$W/f1_03/touchdown.png" "$IMG/studies_f1_03_touchdown.png"

gnuplot <<GP
set datafile separator ','
set datafile columnheaders
set datafile missing 'nan'
set terminal pngcairo size 1200,800 font ',10'
set grid
set style data linespoints
set termoption noenhanced
do for [study in "h f1 speed"] {
  key = study eq "h" ? "contact.rolling_h" : (study eq "f1" ? "contact.f1" : "run.speed")
  lab = study eq "h" ? "rolling-friction coefficient h, 1/m" : (study eq "f1" ? "sliding friction f1 (f2 = 0.5)" : "speed V, m/s")
  set output '$IMG/studies_'.study.'.png'
  set multiplot layout 2,2 title 'RG-1: touchdown against '.key
  set xlabel lab
  set title 'spin-up time, s'
  plot '$W/'.study.'/sweep.csv' using (column(key)):(column("spinup_time")) pt 7 ps 0.7 notitle
  set title 'lateral amplitude max |y|, mm'
  plot '$W/'.study.'/sweep.csv' using (column(key)):(1e3*column("max_abs_y")) pt 7 ps 0.7 notitle
  set title 'lateral acceleration max |n_y|, g'
  plot '$W/'.study.'/sweep.csv' using (column(key)):(column("max_abs_ny_g")) pt 7 ps 0.7 title 'whole run', \
       '' using (column(key)):(column("max_abs_ny_after_spinup_g")) pt 6 ps 0.7 title 'after spin-up'
  set title 'longitudinal acceleration max |n_x|, g'
  plot '$W/'.study.'/sweep.csv' using (column(key)):(column("max_abs_nx_g")) pt 7 ps 0.7 title 'whole run', \
       '' using (column(key)):(column("max_abs_nx_after_spinup_g")) pt 6 ps 0.7 title 'after spin-up'
  unset multiplot
}
set output '$IMG/studies_map.png'
set terminal pngcairo size 1200,900 font ',10'
set multiplot layout 2,2 title 'RG-1: map over (h, f1)'
set palette rgb 33,13,10
set xlabel 'h, 1/m'; set ylabel 'f1'
set autoscale xfix; set autoscale yfix
set title 'spin-up time, s'
plot '$W/map/sweep.csv' using (column("contact.rolling_h")):(column("contact.f1")):(column("spinup_time")) with image notitle
set title 'max |y|, mm'
plot '$W/map/sweep.csv' using (column("contact.rolling_h")):(column("contact.f1")):(1e3*column("max_abs_y")) with image notitle
set title 'max |n_y|, g (whole run)'
plot '$W/map/sweep.csv' using (column("contact.rolling_h")):(column("contact.f1")):(column("max_abs_ny_g")) with image notitle
set title 'max |n_y| after spin-up, g'
plot '$W/map/sweep.csv' using (column("contact.rolling_h")):(column("contact.f1")):(column("max_abs_ny_after_spinup_g")) with image notitle
unset multiplot
GP

# The numbers quoted in docs/studies.md.
for d in h f1 speed map; do
    awk -F, -v d=$d 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
        { n++; dt = $(c["t_max_ny"]) - $(c["spinup_time"]); if (dt >= 0 && dt < 0.02) near++
          if ($(c["beat_period_y"]) != "nan") { nb++; b = $(c["beat_period_y"]) + 0
              if (nb == 1 || b < bmin) bmin = b; if (nb == 1 || b > bmax) bmax = b }
          if ($(c["max_abs_ny_g"]) + 0 > ny) ny = $(c["max_abs_ny_g"]) + 0
          if ($(c["t_max_nx"]) + 0 > 1e-3) late++ }
        END { printf "%s: %d cases; n_y peak within 20 ms after spin-up in %d; beat found in %d (%.2f..%.2f s); max n_y %.2f g; n_x peak after t = 0 in %d\n",
              d, n, near, nb, bmin, bmax, ny, late }' "$W/$d/sweep.csv"
done
for d in h f1 speed; do
    echo "== $d: key spinup_time max_abs_y max_abs_ny_g max_abs_nx_g max_abs_nx_after_spinup_g beat_period_y"
    awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
        { printf "%s %.4g %.4g %.3g %.3g %.3g %s\n", $2, $(c["spinup_time"]), $(c["max_abs_y"]),
          $(c["max_abs_ny_g"]), $(c["max_abs_nx_g"]), $(c["max_abs_nx_after_spinup_g"]), $(c["beat_period_y"]) }' "$W/$d/sweep.csv"
done
echo "== conv: regularisation rtol spinup_time max_abs_ny_g max_abs_nx_after_spinup_g"
awk -F, 'NR > 1 { printf "%s %s %.9g %.6g %.6g\n", $2, $3, $4, $8, $7 }' "$W/conv/sweep.csv"
echo "== ramp: rise_time spinup_time max_abs_nx_g t_max_nx"
awk -F, 'NR > 1 { printf "%s %.4g %.3g %.4g\n", $2, $3, $4, $5 }' "$W/ramp/sweep.csv"
