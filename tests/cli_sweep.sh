#!/bin/bash
# shimmy sweep from the shell: bad input (exit 2), jobs 1 vs 2 bit-identical, a failing case's
# row, plots, SIGKILL and SIGINT in the middle followed by --resume, foreign journals.
# usage: bash cli_sweep.sh PATH_TO_shimmy SOURCE_DIR
set -u
BIN=$1
SRC=$2
CFG=$SRC/examples/rg1.ini
T=$(mktemp -d /tmp/cli_sweep.XXXXXX)
trap 'rm -rf "$T"' EXIT
fails=0
passes=0
ok() { passes=$((passes + 1)); }
bad() { fails=$((fails + 1)); echo "FAIL: $*" >&2; }
check() { if eval "$1"; then ok; else bad "$2"; fi; }

# data lines of every journal in a directory
jlines() { cat "$1"/journal*.csv 2>/dev/null | grep -vc '^#'; }

# --- bad input: exit 2 and a message that names the problem ---------------------------------
expect2() { # expect2 PATTERN ARGS...: exit 2, stderr matching PATTERN, no sweep.csv
    local pat=$1
    shift
    "$BIN" sweep "$@" >"$T/out" 2>"$T/err"
    local rc=$?
    if [ $rc -ne 2 ]; then bad "sweep $* gave $rc, expected 2"; return; fi
    if ! grep -q -- "$pat" "$T/err"; then bad "sweep $*: stderr lacks '$pat': $(cat "$T/err")"; return; fi
    ok
}
expect2 "start:stop:count" "$CFG" --vary contact.f1=0.3:0.9 --out "$T/b1"
expect2 "count '0'" "$CFG" --vary contact.f1=0.3:0.9:0 --out "$T/b1"
expect2 "start 'x'" "$CFG" --vary contact.f1=x:0.9:3 --out "$T/b1"
expect2 "value 2 is empty" "$CFG" --vary contact.f1=0.3,,0.5 --out "$T/b1"
expect2 "SECTION.KEY=SPEC" "$CFG" --vary f1=0.3,0.5 --out "$T/b1"
expect2 "unknown key 'nokey'" "$CFG" --vary contact.nokey=1,2 --out "$T/b1"
expect2 "value '-1'" "$CFG" --vary contact.f1=-1,0.5 --out "$T/b1"
expect2 "varied twice" "$CFG" --vary contact.f1=0.3,0.5 --vary contact.f1=0.6 --out "$T/b1"
expect2 "--out DIR missing" "$CFG" --vary contact.f1=0.3,0.5
expect2 "no --vary" "$CFG" --out "$T/b1"
expect2 "--jobs 'zero'" "$CFG" --vary contact.f1=0.3,0.5 --jobs zero --out "$T/b1"
expect2 "unknown option" "$CFG" --vary contact.f1=0.3,0.5 --bogus --out "$T/b1"
expect2 "CONFIG missing" --vary contact.f1=0.3,0.5 --out "$T/b1"
"$BIN" sweep "$T/no_such.ini" --vary contact.f1=0.3,0.5 --out "$T/b1" 2>"$T/err"
rc=$?
check '[ $rc -ne 0 ] && grep -q no_such.ini "$T/err"' "missing CONFIG: exit $rc, $(cat "$T/err")"
check '[ ! -e "$T/b1/sweep.csv" ]' "no sweep.csv after bad input"

# --- jobs 1 vs 2: the same file to the bit; 2-D heat map ---------------------------------------
V1="--vary contact.rolling_h=0:12:3 --vary contact.f1=0.4,0.8"
"$BIN" sweep "$CFG" $V1 --jobs 1 --out "$T/j1" >/dev/null 2>"$T/err" || bad "jobs 1: $(cat "$T/err")"
"$BIN" sweep "$CFG" $V1 --jobs 2 --out "$T/j2" >/dev/null 2>"$T/err" || bad "jobs 2: $(cat "$T/err")"
check 'cmp -s "$T/j1/sweep.csv" "$T/j2/sweep.csv"' "sweep.csv differs between 1 and 2 jobs"
check '[ "$(wc -l <"$T/j1/sweep.csv")" -eq 7 ]' "6 rows and a header"
check 'head -1 "$T/j1/sweep.csv" | grep -q "^case,contact.rolling_h,contact.f1,spinup_time,.*,steps,jacobian_evaluations,friction_evaluations,status$"' "header"
check '[ "$(cut -d, -f1-3 "$T/j1/sweep.csv" | tr "\n" " ")" = "case,contact.rolling_h,contact.f1 0,0,0.4 1,0,0.8 2,6,0.4 3,6,0.8 4,12,0.4 5,12,0.8 " ]' \
    "rows in case order, last key fastest: $(cut -d, -f1-3 "$T/j1/sweep.csv" | tr '\n' ' ')"
check '[ "$(awk -F, "NR > 1 && \$NF != \"ok\"" "$T/j1/sweep.csv" | wc -l)" -eq 0 ]' "every case ok"
check '[ -s "$T/j1/sweep_map.png" ]' "2-D sweep: heat map"
# a larger f1 shortens spin-up (docs/model.md §4), h fixed at 0: column 4 is spinup_time
s04=$(awk -F, 'NR == 2 {print $4}' "$T/j1/sweep.csv")
s08=$(awk -F, 'NR == 3 {print $4}' "$T/j1/sweep.csv")
check 'awk -v a="$s04" -v b="$s08" "BEGIN {exit !(b < a && b > 0)}"' "spin-up f1 0.8 ($s08) < f1 0.4 ($s04)"

# --- a failing case: its row with the reason; the sweep goes on --------------------------------
"$BIN" sweep "$CFG" --vary contact.semi_axis_a=0.08,0.1 --vary contact.rolling_h=5,12 --no-plot \
    --out "$T/fail" >"$T/out" 2>"$T/err"
rc=$?
check '[ $rc -eq 0 ]' "failing case stops the sweep: $(cat "$T/err")"
check 'grep -q "^3,0.1,12,nan,.*configuration error.*" "$T/fail/sweep.csv"' "row 3 has the reason"
check '[ "$(grep -c ",ok$" "$T/fail/sweep.csv")" -eq 3 ]' "three cases ok"
check 'grep -q "1 failed" "$T/out"' "summary line counts the failure: $(cat "$T/out")"
check '[ ! -e "$T/fail/sweep.png" ] && [ ! -e "$T/fail/sweep_map.png" ]' "--no-plot"

# --- the overrides reach the run: at touchdown the wheel slides, n_x(0) = f1 N / (m g) ---------
"$BIN" sweep "$CFG" --vary contact.f1=0.3,0.9 --vary contact.normal_load=5000,20000 --no-plot \
    --out "$T/nx" >/dev/null 2>"$T/err" || bad "n_x sweep: $(cat "$T/err")"
check '[ "$(awk -F, "NR > 1 { w = \$2 * \$3 / (150 * 9.80665); d = \$5 - w; if (d < 0) d = -d; if (d > 1e-6 * w) bad++ } END { print bad + 0 }" "$T/nx/sweep.csv")" -eq 0 ]' \
    "max_abs_nx_g = f1 N / (m g): $(cut -d, -f2-5 "$T/nx/sweep.csv" | tr '\n' ' ')"

# --- 1-D plot ------------------------------------------------------------------------------------
"$BIN" sweep "$CFG" --vary run.speed=40,90 --out "$T/one" >/dev/null 2>"$T/err" || bad "1-D: $(cat "$T/err")"
check '[ -s "$T/one/sweep.png" ]' "1-D sweep: line plots"

# --- a text-valued key (tic labels) in a directory whose name has a quote: the map is drawn ----
Q="$T/it's"
"$BIN" sweep "$CFG" --vary contact.method=table,pade --vary run.speed=40,70 --out "$Q" \
    >/dev/null 2>"$T/err" || bad "text axis, quoted dir: $(cat "$T/err")"
check '[ -s "$Q/sweep_map.png" ] && [ "$(grep -c ",ok$" "$Q/sweep.csv")" -eq 4 ]' \
    "text axis in a quoted directory: map and 4 rows ($(ls "$Q" | tr '\n' ' '))"
check '[ -z "$(find "$T" -name "*.tmp")" ]' "temp files left: $(find "$T" -name "*.tmp")"

# --- SIGKILL in the middle, then --resume -------------------------------------------------------
V2="--vary contact.rolling_h=0:12:12 --vary contact.f1=0.3:0.9:5"
N2=60
"$BIN" sweep "$CFG" $V2 --jobs 2 --no-plot --out "$T/ref" >/dev/null 2>"$T/err" || bad "ref: $(cat "$T/err")"
"$BIN" sweep "$CFG" $V2 --jobs 1 --no-plot --out "$T/kill" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 3000); do [ "$(jlines "$T/kill")" -ge 5 ] && break; sleep 0.01; done
kill -KILL $pid 2>/dev/null
wait $pid 2>/dev/null
k=$(jlines "$T/kill")
check '[ "$k" -ge 5 ] && [ "$k" -lt $N2 ]' "killed in the middle ($k of $N2 journalled)"
check '[ ! -e "$T/kill/sweep.csv" ]' "no sweep.csv from a killed sweep"
# a line torn by the kill
printf '0123abcd 17,0,0x1.8p+0,0x1' >>"$T/kill/journal.csv"
expect2 "--resume" "$CFG" $V2 --jobs 2 --no-plot --out "$T/kill"
check 'grep -q "1 torn or corrupt journal line(s) ignored; no case was run again" "$T/err" && ! grep -q "were run" "$T/err"' \
    "refused sweep: no case said to be run again: $(cat "$T/err")"
"$BIN" sweep "$CFG" $V2 --jobs 2 --no-plot --resume --out "$T/kill" >"$T/out" 2>"$T/err"
rc=$?
check 'grep -q "1 torn or corrupt journal line(s) ignored; the $((N2 - k)) case(s) without a good record were run" "$T/err"' \
    "resume: the cases run again counted: $(cat "$T/err")"
check '[ $rc -eq 0 ]' "resume after SIGKILL: $(cat "$T/err")"
check 'cmp -s "$T/ref/sweep.csv" "$T/kill/sweep.csv"' "killed + resumed = uninterrupted"
check '[ "$(jlines "$T/kill")" -eq $N2 ]' "each case once in the journal ($(jlines "$T/kill"))"
check 'grep -q "torn or corrupt" "$T/err"' "torn line reported"
check 'grep -q "$k from the journal" "$T/out"' "resume took the $k journalled cases: $(cat "$T/out")"

# --- SIGINT in the middle: journalled cases kept, exit 1, then --resume --------------------------
"$BIN" sweep "$CFG" $V2 --jobs 2 --no-plot --out "$T/int" >/dev/null 2>"$T/interr" &
pid=$!
for _ in $(seq 1 3000); do [ "$(jlines "$T/int")" -ge 5 ] && break; sleep 0.01; done
# a second sweep in the same directory meanwhile: refused, the running one untouched
"$BIN" sweep "$CFG" $V2 --jobs 1 --no-plot --resume --out "$T/int" >/dev/null 2>"$T/err2"
rc=$?
check '[ $rc -eq 1 ] && grep -q "in use by another running sweep" "$T/err2"' \
    "second sweep in a busy directory: exit $rc, $(cat "$T/err2")"
kill -INT $pid
wait $pid
rc=$?
i=$(jlines "$T/int")
check '[ $rc -eq 1 ]' "SIGINT exit status $rc, expected 1"
check 'grep -q "interrupted after .* --resume" "$T/interr"' "SIGINT message: $(cat "$T/interr")"
check '[ "$i" -ge 5 ] && [ "$i" -lt $N2 ]' "interrupted in the middle ($i of $N2)"
check '[ ! -e "$T/int/sweep.csv" ]' "no sweep.csv from an interrupted sweep"
"$BIN" sweep "$CFG" $V2 --jobs 2 --no-plot --resume --out "$T/int" >/dev/null 2>"$T/err"
rc=$?
check '[ $rc -eq 0 ]' "resume after SIGINT: $(cat "$T/err")"
check 'cmp -s "$T/ref/sweep.csv" "$T/int/sweep.csv"' "interrupted + resumed = uninterrupted"
check '[ "$(jlines "$T/int")" -eq $N2 ]' "each case once in the journal"

# --- a journal of another sweep is refused -----------------------------------------------------
expect2 "belongs to another sweep" "$CFG" --vary contact.rolling_h=0:12:13 --vary contact.f1=0.3:0.9:5 \
    --resume --no-plot --out "$T/ref"
sed 's/^f1 = 0.6/f1 = 0.61/' "$CFG" >"$T/other.ini"
expect2 "# base" "$T/other.ini" $V2 --resume --no-plot --out "$T/ref"
expect2 "belongs to another sweep" "$CFG" $V2 --set run.speed=60 --resume --no-plot --out "$T/ref"
# ... but an empty one (0 bytes) holds no case: taken as none and written anew, with or without
# --resume; a complete journal after it is not "empty"
for r in "" --resume; do
    mkdir -p "$T/empty$r"
    : >"$T/empty$r/journal.csv"
    "$BIN" sweep "$CFG" --vary run.speed=40,60 --set run.t_end=0.05 --no-plot $r --out "$T/empty$r" \
        >"$T/out" 2>"$T/err"
    rc=$?
    check '[ $rc -eq 0 ] && [ "$(jlines "$T/empty$r")" -eq 2 ] && head -1 "$T/empty$r/journal.csv" | grep -q "^# shimmy sweep journal"' \
        "empty journal ${r:-without --resume}: exit $rc, $(cat "$T/err")"
done
check 'grep -q "2 cases (0 from the journal, 2 run)" "$T/out"' "empty journal: $(cat "$T/out")"
# a line break in --out: refused before the journal (or anything) is written
"$BIN" sweep "$CFG" --vary run.speed=40,60 --out "$T/nl
dir" >/dev/null 2>"$T/err"
rc=$?
check '[ $rc -eq 2 ] && grep -q -- "--out .*: the name holds a line break" "$T/err" && [ ! -e "$T/nl" ]' \
    "line break in --out: exit $rc, $(cat "$T/err")"

# a landing sweep over CS 25.473's weights and two friction coefficients: the loads files
"$BIN" sweep "$SRC/examples/rg1_landing.ini" --vary landing.weight=landing,takeoff \
    --vary contact.f1=0.4,0.8 --set run.t_end=0.4 --out "$T/cs" >/dev/null 2>"$T/err"
rc=$?
check '[ $rc -eq 0 ]' "landing sweep: $(cat "$T/err")"
for f in loads.csv design_loads.csv loads_envelope.png sweep_map.png; do
    check '[ -s "$T/cs/$f" ]' "landing sweep: missing $f"
done
python3 - "$T/cs" <<'EOF2' || bad "landing sweep: design loads against sweep.csv"
import csv, sys
d = sys.argv[1]
cases = list(csv.DictReader(open(d + "/sweep.csv")))
design = {r["load"]: r for r in csv.DictReader(open(d + "/design_loads.csv"))}
points = list(csv.DictReader(open(d + "/loads.csv")))
for load, col in (("vertical", "max_N"), ("spin-up drag (rearward)", "spinup_drag"),
                  ("spring-back drag (forward)", "springback_drag"), ("side", "max_abs_Fy")):
    top = max(float(c[col]) for c in cases)
    named = cases[int(design[load]["case"])]  # the first case within 1e-6 of the largest
    assert float(design[load]["value_N"]) == float(named[col]), load
    assert float(named[col]) >= top * (1 - 1e-6), load
    assert all(float(c[col]) < top * (1 - 1e-6) for c in cases[:int(named["case"])]), load
assert len(points) == 3 * len(cases)
corners = [p for p in points if p["envelope"] == "1"]
assert 3 <= len(corners) <= len(points), len(corners)
# every point inside or on the envelope: the largest |drag| is a corner
far = max(points, key=lambda p: abs(float(p["drag_N"])))
assert far["envelope"] == "1"
EOF2

echo "cli_sweep: $passes passed, $fails failed"
[ $fails -eq 0 ]
