#!/bin/bash
# shimmy simulate from the command line: files, columns, keys, exit codes, messages.
# usage: bash cli_simulate.sh PATH_TO_shimmy SOURCE_DIR
set -u
BIN=$1
SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fails=0
passes=0
ok() { passes=$((passes + 1)); }
bad() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
check() { if eval "$1"; then ok; else bad "$2"; fi; }

# RG-1 without a file: every output, the header and the summary keys
"$BIN" simulate --out "$TMP/rg1" >"$TMP/out.txt" 2>"$TMP/err.txt"
rc=$? # before the message's $(cat ...) resets $?
check '[ $rc -eq 0 ]' "simulate RG-1 exit status: $(cat "$TMP/err.txt")"
for f in timeseries.csv summary.json touchdown.png accelerations.png; do
    check '[ -s "$TMP/rg1/$f" ]' "missing $f"
done
check '[ -z "$(ls "$TMP/rg1" | grep tmp)" ]' "temporary files left behind"
for f in touchdown.png accelerations.png; do
    check '[ "$(head -c 4 "$TMP/rg1/$f" | od -An -tx1 | tr -d " ")" = "89504e47" ]' "$f is not a PNG"
done
header=$(head -1 "$TMP/rg1/timeseries.csv")
for c in t x y gamma beta_dot w n_x n_y F_x F_y M_z N kinetic potential work_aircraft \
    friction_dissipation damping_dissipation; do
    check 'echo ",$header," | grep -q ",$c,"' "column $c missing from: $header"
done
python3 - "$TMP/rg1/summary.json" "$TMP/rg1/timeseries.csv" <<'EOF' || bad "summary.json contents"
import json, sys, csv
s = json.load(open(sys.argv[1]))
keys = ["spinup_time", "max_abs_nx_g", "t_max_nx", "max_abs_nx_after_spinup_g", "max_abs_ny_g",
        "t_max_ny", "max_abs_ny_after_spinup_g", "max_abs_x", "max_abs_y", "max_abs_gamma",
        "beat_period_y", "rhs_evaluations", "steps", "wall_seconds"]
missing = [k for k in keys if k not in s]
assert not missing, missing
# rigid-gear spin-up J V / (R (f1 N R + M_y)) = 0.708 s; the elastic gear is within 0.5 %
assert abs(s["spinup_time"] - 0.70814) < 0.005 * 0.708, s["spinup_time"]
# the CSV agrees with the summary: max |x| over the rows (the summary refines between rows)
rows = list(csv.DictReader(open(sys.argv[2])))
mx = max(abs(float(r["x"])) for r in rows)
assert mx <= s["max_abs_x"] * (1 + 1e-12) and mx > 0.999 * s["max_abs_x"], (mx, s["max_abs_x"])
assert abs(float(rows[-1]["t"]) - 2.0) < 1e-12, rows[-1]["t"]
EOF
check 'grep -q "spin-up time" "$TMP/out.txt"' "no summary on stdout"

# --no-plot, a file, and --set: larger f1 spins up sooner
"$BIN" simulate "$SRC/examples/rg1.ini" --set contact.f1=0.8 --set run.t_end=0.8 --out "$TMP/f1" --no-plot >/dev/null 2>"$TMP/err.txt"
rc=$?
check '[ $rc -eq 0 ]' "simulate with --set: $(cat "$TMP/err.txt")"
check '[ ! -e "$TMP/f1/touchdown.png" ]' "--no-plot wrote a plot"
python3 - "$TMP/rg1/summary.json" "$TMP/f1/summary.json" <<'EOF' || bad "f1 = 0.8 should shorten spin-up"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert b["spinup_time"] < a["spinup_time"], (a["spinup_time"], b["spinup_time"])
EOF

# bad input: exit 2, a message naming the key, nothing written
"$BIN" simulate --set contact.f1=abc --out "$TMP/bad1" >/dev/null 2>"$TMP/err.txt"
check '[ $? -eq 2 ]' "bad value: exit status"
check 'grep -q "f1" "$TMP/err.txt"' "bad value: message does not name the key: $(cat "$TMP/err.txt")"
check '[ ! -e "$TMP/bad1/summary.json" ]' "bad value: output written"
"$BIN" simulate "$TMP/none.ini" --out "$TMP/bad2" >/dev/null 2>"$TMP/err.txt"
check '[ $? -eq 2 ]' "missing file: exit status"
check 'grep -q "none.ini" "$TMP/err.txt"' "missing file: message: $(cat "$TMP/err.txt")"
"$BIN" simulate --set gear.J_x0z0=100 --out "$TMP/bad3" >/dev/null 2>"$TMP/err.txt"
check '[ $? -eq 2 ]' "mass matrix not positive definite: exit status"
check 'grep -q "positive definite" "$TMP/err.txt"' "mass matrix: message: $(cat "$TMP/err.txt")"
"$BIN" simulate --frobnicate >/dev/null 2>"$TMP/err.txt"
check '[ $? -eq 2 ]' "unknown option: exit status"
"$BIN" simulate a.ini b.ini >/dev/null 2>"$TMP/err.txt"
check '[ $? -eq 2 ]' "two configs: exit status"

# a solver failure: time, state and CVODE's reason, exit 1, nothing written
"$BIN" simulate --set gear.lever_l=0.1 --set run.gamma0=1 --out "$TMP/fail" >/dev/null 2>"$TMP/err.txt"
rc=$?
check '[ $rc -eq 1 ]' "solver failure: exit status $rc: $(cat "$TMP/err.txt")"
check 'grep -q "CVODE failed at t = " "$TMP/err.txt" && grep -q "CV_" "$TMP/err.txt"' "solver failure: message: $(cat "$TMP/err.txt")"
check '[ ! -e "$TMP/fail/timeseries.csv" ]' "solver failure: output written"
check '[ ! -e "$TMP/fail" ]' "solver failure: the empty directory it made left behind"

# a quote in the output directory: gnuplot gets it quoted, the figures are written
"$BIN" simulate --set run.t_end=0.05 --out "$TMP/it's" >/dev/null 2>"$TMP/err.txt"
rc=$?
check '[ $rc -eq 0 ]' "quote in --out: exit status: $(cat "$TMP/err.txt")"
check '[ -s "$TMP/it'"'"'s/touchdown.png" ] && [ -s "$TMP/it'"'"'s/accelerations.png" ]' "quote in --out: figures"
check '[ -z "$(ls "$TMP/it'"'"'s" | grep tmp)" ]' "quote in --out: temporary files left behind"

# a line break in --out: gnuplot cannot take it, so refused before anything is made or written;
# without plots it is just a name
NL="$TMP/nl
dir"
"$BIN" simulate --set run.t_end=0.05 --out "$NL" >/dev/null 2>"$TMP/err.txt"
rc=$?
check '[ $rc -eq 2 ] && grep -q "^shimmy simulate: --out .*nl\\\\ndir.*: the name holds a line break" "$TMP/err.txt"' \
    "line break in --out: exit $rc, $(cat "$TMP/err.txt")"
check '[ ! -e "$NL" ] && [ ! -e "$TMP/nl" ]' "line break in --out: something made: $(ls "$TMP")"
"$BIN" simulate --set run.t_end=0.05 --no-plot --out "$NL" >/dev/null 2>"$TMP/err.txt"
check '[ -s "$NL/summary.json" ]' "line break in --out with --no-plot: $(cat "$TMP/err.txt")"

# more rows than a run buffers: exit 2, the file and the keys named; the directories it made
# (all levels) removed again, one that was there kept
"$BIN" simulate --set run.output_step=1e-7 --out "$TMP/rows/a/b" --no-plot >/dev/null 2>"$TMP/err.txt"
rc=$?
check '[ $rc -eq 2 ] && grep -q "RG-1 (examples/rg1.ini): \[run\] t_end = 2 s with output_step = 1e-07 s gives 2e+07 output rows: expected at most 1e+07 (raise run.output_step or lower run.t_end)" "$TMP/err.txt"' \
    "too many rows: exit $rc, $(cat "$TMP/err.txt")"
check '[ ! -e "$TMP/rows" ]' "too many rows: empty directories left: $(find "$TMP/rows" 2>/dev/null)"
mkdir -p "$TMP/there"
"$BIN" simulate --set gear.lever_l=0.1 --set run.gamma0=1 --out "$TMP/there/new" >/dev/null 2>&1
check '[ -d "$TMP/there" ] && [ ! -e "$TMP/there/new" ]' "solver failure: made directory left or the one there removed"
"$BIN" simulate --set gear.lever_l=0.1 --set run.gamma0=1 --out "$TMP/there" >/dev/null 2>&1
check '[ -d "$TMP/there" ]' "solver failure: the directory that was there removed"

# a landing (RG-1L): the loads, the strut and tyre columns and figures; its bad input
"$BIN" simulate "$SRC/examples/rg1_landing.ini" --set run.t_end=0.6 --out "$TMP/land" \
    >"$TMP/out.txt" 2>"$TMP/err.txt"
rc=$?
check '[ $rc -eq 0 ]' "landing: exit status: $(cat "$TMP/err.txt")"
for f in timeseries.csv summary.json touchdown.png accelerations.png loads.png strut.png; do
    check '[ -s "$TMP/land/$f" ]' "landing: missing $f"
done
for w in "spin-up drag" "spring-back drag" "peak vertical load" "strut efficiency" \
    "tyre lift-offs"; do
    check 'grep -q "$w" "$TMP/out.txt"' "landing: '$w' not printed"
done
header=$(head -1 "$TMP/land/timeseries.csv")
for c in N axle_drag axle_side delta stroke strut_force air_force oil_force n_z \
    rolling_radius strut_dissipation tyre_dissipation; do
    check 'echo ",$header," | grep -q ",$c,"' "landing: column $c missing"
done
python3 - "$TMP/land/summary.json" <<'EOF2' || bad "landing summary.json"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["spinup_time"] < s["t_liftoff"] and s["liftoffs"] == 1, s
assert 0 < s["spinup_drag"] and s["t_spinup_drag"] < s["spinup_time"] < s["t_springback"], s
assert abs(s["drag_ratio"] - max(s["spinup_drag"], s["springback_drag"]) / s["max_N"]) < 1e-12
assert s["run"]["effective"]["strut"]["stroke_max"] == 0.4, s["run"]["effective"]["strut"]
EOF2
"$BIN" simulate "$SRC/examples/rg1_landing.ini" --set strut.air_volume=0.005 \
    --out "$TMP/land2" >/dev/null 2>"$TMP/err.txt"
check '[ $? -eq 2 ]' "landing: too little air: exit status"
check 'grep -q "air_volume" "$TMP/err.txt"' "landing: message: $(cat "$TMP/err.txt")"
check '[ ! -e "$TMP/land2/summary.json" ]' "landing: output written on bad input"
"$BIN" simulate --set contact.load=landing --out "$TMP/land3" >/dev/null 2>"$TMP/err.txt"
rc=$? # before the message's $(cat ...) resets $?
check '[ $rc -eq 2 ] && grep -q "missing section \[landing\]" "$TMP/err.txt"' \
    "load = landing without its sections: $(cat "$TMP/err.txt")"

# --set tyre_vertical.force_table is held to the file's rules (it ran with a 0/0 stiffness)
for t in "0.05:1e5" "0:0, 0.05:1e5, 0.1:5e4" "0.01:1e4, 0.05:1e5"; do
    "$BIN" simulate "$SRC/examples/rg1_landing.ini" --set "tyre_vertical.force_table=$t" \
        --out "$TMP/ft" --no-plot >/dev/null 2>"$TMP/err"
    rc=$?
    [ $rc -eq 2 ] && grep -q "tyre_vertical.force_table.*expected" "$TMP/err" && [ ! -e "$TMP/ft" ] &&
        ok || bad "force_table=$t: exit $rc: $(cat "$TMP/err")"
done

echo "cli_simulate: $passes passed, $fails failed"
[ $fails -eq 0 ]
