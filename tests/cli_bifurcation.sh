#!/usr/bin/env bash
# CLI: shimmy bifurcation runs AUTO-07p (the shimmy-auto program) and writes what scripts read
# (bifurcation.csv, bifurcation.json, the plots, the stability grid): the nose gear's two Hopf
# points, Somieski's caster against the linear analysis, the Hopf normal form's exact cycle;
# refuses bad input with exit status 2 and writes nothing; fails cleanly without the AUTO
# program or past the time limit; runs AUTO in private directories it removes, so that two
# analyses at once agree; leaves no temporaries.
# usage: bash cli_bifurcation.sh BIN SOURCE_DIR
set -u
bin=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
ok() { pass=$((pass+1)); }
bad() { fail=$((fail+1)); echo "FAIL: $*" >&2; }
# json FILE EXPR: evaluate a Python expression on the parsed file (j; sp: its special points)
json() { python3 -c "import json,sys,math; j=json.load(open(sys.argv[1])); sp=j.get('special_points',[]); sys.exit(0 if ($2) else 1)" "$1"; }
# csvq FILE EXPR: evaluate a Python expression on the rows of a CSV file (head: the header's
# names; rows: dicts of strings; f: float, NaN for "nan")
csvq() { python3 -c "import csv,sys,math; f=float; r=list(csv.DictReader(open(sys.argv[1]))); head=list(r[0].keys()) if r else []; rows=r; sys.exit(0 if ($2) else 1)" "$1"; }
# empty DIR: true if DIR exists and has nothing in it
empty() { [ -d "$1" ] && [ -z "$(ls -A "$1")" ]; }

nose=$src/examples/nosegear.ini
# AUTO's private directories go to $TMPDIR: a fresh one, empty again after every run
export TMPDIR=$tmp/tmpdir
mkdir -p "$TMPDIR"

# ---- 1. The nose gear over speed: two Hopf points (Thota, Krauskopf and Lowenberg 2009), the
# trivial steady state unstable between them.
out=$tmp/ng
"$bin" bifurcation "$nose" --param nosegear.speed=0.5:100 --out "$out" > "$tmp/stdout" 2> "$tmp/err"; rc=$?
[ $rc -eq 0 ] && ok || { bad "nose gear: exit $rc"; cat "$tmp/err" >&2; }
for f in bifurcation.csv bifurcation.json bifurcation.png; do
    [ -s "$out/$f" ] && ok || bad "nose gear: no $f"
done
hb='[p for p in sp if p["type"] == "HB"]'
json "$out/bifurcation.json" "len($hb) == 2 and all(p['kind'] == 'equilibria' for p in $hb)" && ok || \
    { bad "nose gear: not exactly two HB on the equilibria"; cat "$out/bifurcation.json" >&2; }
json "$out/bifurcation.json" "sorted(5 < p['nosegear.speed'] < 15 for p in $hb) == [False, True] and sorted(50 < p['nosegear.speed'] < 60 for p in $hb) == [False, True]" && ok || \
    bad "nose gear: HB speeds not one in 5..15 and one in 50..60 m/s"
json "$out/bifurcation.json" "len($hb) == 2 and all(9.15 < p['frequency_hz'] < 9.55 and abs(p['frequency_hz'] * p['period'] - 1) < 1e-9 for p in $hb)" && ok || \
    bad "nose gear: HB frequencies not near 9.2-9.5 Hz"
json "$out/bifurcation.json" "j['model'] == 'nosegear' and j['parameters'] == ['nosegear.speed'] and j['states'] == ['psi', 'psi_dot', 'delta', 'delta_dot', 'lambda'] and j['auto_seconds'] > 0 and j['run']['config'].endswith('nosegear.ini') and all(b['ended'] for b in j['branches'])" && ok || \
    bad "nose gear: bifurcation.json model, parameters, states, branches or run"
# the findings printed: the two Hopf points, their speeds as in the JSON
grep -c '^ *HB on the equilibria at nosegear.speed = ' "$tmp/stdout" | grep -qx 2 && ok || \
    { bad "nose gear: stdout does not list two HB"; cat "$tmp/stdout" >&2; }
python3 - "$tmp/stdout" "$out/bifurcation.json" <<'EOF' && ok || bad "nose gear: HB speeds printed differ from the JSON's"
import json, re, sys
printed = sorted(float(m) for m in re.findall(r"HB on the equilibria at nosegear\.speed = (\S+),", open(sys.argv[1]).read()))
js = sorted(p["nosegear.speed"] for p in json.load(open(sys.argv[2]))["special_points"] if p["type"] == "HB")
sys.exit(0 if len(printed) == len(js) == 2 and all(abs(a - b) <= 1e-8 * b for a, b in zip(printed, js)) else 1)
EOF
head -1 "$out/bifurcation.csv" | grep -q '^branch,kind,type,stable,nosegear\.speed,p2,period,norm,psi,psi_dot,delta,delta_dot,lambda,amplitude_psi' && ok || \
    { bad "nose gear: bifurcation.csv header"; head -1 "$out/bifurcation.csv" >&2; }
csvq "$out/bifurcation.csv" "len([x for x in rows if x['kind'] == 'cycles']) > 0 and all(f(x['period']) > 0 for x in rows if x['kind'] == 'cycles')" && ok || \
    bad "nose gear: no cycle rows, or a cycle without a positive period"
# stable below the first HB and above the second, unstable between (each region has rows)
python3 - "$out/bifurcation.csv" <<'EOF' && ok || bad "nose gear: stability of the equilibria against the HB speeds"
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["kind"] == "equilibria"]
h = sorted(float(r["nosegear.speed"]) for r in rows if r["type"] == "HB")
if len(h) != 2:
    sys.exit(1)
n = {"below": 0, "between": 0, "above": 0}
for r in rows:
    v, s = float(r["nosegear.speed"]), int(r["stable"])
    if r["type"] == "HB" or min(abs(v - h[0]), abs(v - h[1])) <= 1e-9 * v:
        continue
    where = "below" if v < h[0] else "between" if v < h[1] else "above"
    if s != (0 if where == "between" else 1):
        print("speed %g: stable %d" % (v, s), file=sys.stderr)
        sys.exit(1)
    n[where] += 1
sys.exit(0 if min(n.values()) > 0 else 1)
EOF

# ---- 2. With a second parameter: the Hopf curves in (speed, vertical load) and the grid.
out=$tmp/ng2
"$bin" bifurcation "$nose" --param nosegear.speed=0.5:100 --param2 nosegear.vertical_load=10000:120000 \
    --out "$out" > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 0 ] && ok || { bad "two parameters: exit $rc"; cat "$tmp/err" >&2; }
for f in bifurcation_grid.csv bifurcation_2p.png; do
    [ -s "$out/$f" ] && ok || bad "two parameters: no $f"
done
csvq "$out/bifurcation.csv" "len([x for x in rows if x['kind'] == 'hopf_curve']) > 0" && ok || bad "two parameters: no hopf_curve rows"
csvq "$out/bifurcation.csv" "all(10000 * (1 - 1e-6) <= f(x['nosegear.vertical_load']) <= 120000 * (1 + 1e-6) for x in rows if x['kind'] == 'hopf_curve')" && ok || \
    bad "two parameters: a hopf_curve row with the vertical load outside 10000..120000"
head -1 "$out/bifurcation_grid.csv" | grep -qx 'nosegear\.speed,nosegear\.vertical_load,max_real_part,stable' && ok || \
    { bad "bifurcation_grid.csv header"; head -1 "$out/bifurcation_grid.csv" >&2; }
[ "$(wc -l < "$out/bifurcation_grid.csv")" -eq $((1 + 81 * 61)) ] && ok || bad "bifurcation_grid.csv rows: $(wc -l < "$out/bifurcation_grid.csv")"

# ---- 3. Somieski's caster with a saturating tyre: its Hopf point is the linear analysis's
# critical speed.
out=$tmp/som
"$bin" bifurcation "$src/examples/somieski.ini" --set tyre.side_force_limit=44000 --model classical \
    --param run.speed=1:100 --out "$out" --no-plot > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 0 ] && ok || { bad "Somieski: exit $rc"; cat "$tmp/err" >&2; }
"$bin" stability "$src/examples/somieski.ini" --out "$tmp/som_stab" --no-plot > /dev/null 2> "$tmp/err" || \
    { bad "Somieski: shimmy stability failed"; cat "$tmp/err" >&2; }
crit=$(python3 -c 'import json,sys; print(repr(json.load(open(sys.argv[1]))["critical_speeds"][0]["speed"]))' "$tmp/som_stab/stability.json" 2>/dev/null)
json "$out/bifurcation.json" "len($hb) == 1 and ${hb}[0]['kind'] == 'equilibria' and abs(${hb}[0]['run.speed'] - ${crit:-nan}) <= 1e-6 * ${crit:-nan}" && ok || \
    { bad "Somieski: not one HB at the critical speed ${crit:-?}"; cat "$out/bifurcation.json" >&2; }

# ---- 4. The Hopf normal form x' = mu x - y - x r^2, y' = x + mu y - y r^2: the Hopf point at
# mu = 0, the cycle of radius sqrt(mu) and period 2 pi.
printf '[normal_form]\nmu = -1\n' > "$tmp/normal_form.ini"
out=$tmp/nf
"$bin" bifurcation "$tmp/normal_form.ini" --param normal_form.mu=-1:1 --at 0.25 --out "$out" > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 0 ] && ok || { bad "normal form: exit $rc"; cat "$tmp/err" >&2; }
json "$out/bifurcation.json" "len($hb) == 1 and abs(${hb}[0]['normal_form.mu']) < 1e-6" && ok || \
    { bad "normal form: not one HB at mu = 0"; cat "$out/bifurcation.json" >&2; }
uz='[p for p in sp if p["type"] == "UZ" and p["kind"] == "cycles"]'
json "$out/bifurcation.json" "len($uz) == 1 and abs(${uz}[0]['normal_form.mu'] - 0.25) < 1e-6 and abs(${uz}[0]['amplitude']['x'] - 0.5) < 1e-5 and abs(${uz}[0]['period'] - 2 * math.pi) < 1e-5" && ok || \
    bad "normal form: the cycle at mu = 0.25 (UZ) has not amplitude 0.5 and period 2 pi in bifurcation.json"
csvq "$out/bifurcation.csv" "len([x for x in rows if x['kind'] == 'cycles' and x['type'] == 'UZ' and abs(f(x['normal_form.mu']) - 0.25) < 1e-6 and abs(f(x['amplitude_x']) - 0.5) < 1e-5 and abs(f(x['period']) - 2 * math.pi) < 1e-5]) == 1" && ok || \
    bad "normal form: no cycle row of type UZ at mu = 0.25 with amplitude_x 0.5 and period 2 pi"

# ---- 5. --no-plot, --no-cycles: no PNG, no cycles rows (the curves still there).
out=$tmp/flags
"$bin" bifurcation "$nose" --param nosegear.speed=0.5:100 --param2 nosegear.vertical_load=10000:120000 \
    --no-plot --no-cycles --out "$out" > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 0 ] && ok || { bad "--no-plot --no-cycles: exit $rc"; cat "$tmp/err" >&2; }
[ -s "$out/bifurcation.csv" ] && [ -z "$(find "$out" -name '*.png')" ] && ok || bad "--no-plot: a PNG written (or no CSV)"
csvq "$out/bifurcation.csv" "len([x for x in rows if x['kind'] == 'equilibria']) > 0 and not [x for x in rows if x['kind'] == 'cycles']" && ok || \
    bad "--no-cycles: cycles rows written (or no equilibria)"
csvq "$out/bifurcation.csv" "len([x for x in rows if x['kind'] == 'hopf_curve']) > 0" && ok || bad "--no-cycles: no hopf_curve rows"

empty "$TMPDIR" && ok || { bad "AUTO's directories left in TMPDIR after successful runs"; ls -A "$TMPDIR" >&2; }

# ---- 6. Bad input: exit 2, a message saying what was expected, nothing written.
n=0
expect2() { # WHAT PATTERN ARGS...
    local what=$1 pat=$2; shift 2
    n=$((n+1)); local dir=$tmp/bad$n
    "$bin" bifurcation "$@" --out "$dir" > /dev/null 2> "$tmp/err"; local rc=$?
    [ $rc -eq 2 ] && ok || bad "$what: exit $rc"
    grep -q -- "$pat" "$tmp/err" && ok || { bad "$what: message"; cat "$tmp/err" >&2; }
    [ ! -e "$dir" ] && ok || bad "$what: $dir written"
}
expect2 "missing --param" "missing --param SECTION.KEY=START:STOP" "$nose"
expect2 "--param without a range" "expected SECTION.KEY=START:STOP" "$nose" --param nosegear.speed=1
expect2 "--param empty range" "two different numbers" "$nose" --param nosegear.speed=5:5
expect2 "--param unknown key" "no key 'nothing'" "$nose" --param nosegear.nothing=1:2
expect2 "--param of another model" "gear.c_x.*does not depend on it" "$nose" --param gear.c_x=1:2
expect2 "--model bogus" "expected classical, friction, nosegear or normal_form" "$nose" --param nosegear.speed=1:2 --model bogus
expect2 "--auto NTST=1" "NTST.*expected a whole number" "$nose" --param nosegear.speed=1:2 --auto NTST=1
expect2 "--auto FOO=3" "'FOO': expected one of NTST" "$nose" --param nosegear.speed=1:2 --auto FOO=3
expect2 "--at 1,x" "expected up to 8 numbers" "$nose" --param nosegear.speed=1:2 --at 1,x
expect2 "bad --set" "inertia_z.*expected a number" "$nose" --param nosegear.speed=1:2 --set nosegear.inertia_z=-5
expect2 "RG-1 without --model" "expected --model" --param run.speed=1:100
# a line break in --out: gnuplot cannot take it, refused before AUTO runs or anything is made
"$bin" bifurcation "$nose" --param nosegear.speed=0.5:100 --out "$tmp/nl
dir" > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q -- "--out .*: the name holds a line break" "$tmp/err" && [ ! -e "$tmp/nl" ] &&
    ok || { bad "line break in --out: exit $rc"; cat "$tmp/err" >&2; }

# ---- 7. No AUTO program: a failure with a message, nothing written.
SHIMMY_AUTO_PROGRAM=/nonexistent/shimmy-auto "$bin" bifurcation "$nose" --param nosegear.speed=0.5:100 \
    --out "$tmp/noauto" > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -ne 0 ] && ok || bad "missing AUTO program: exit $rc"
grep -q "/nonexistent/shimmy-auto" "$tmp/err" && ok || { bad "missing AUTO program: message"; cat "$tmp/err" >&2; }
[ ! -e "$tmp/noauto" ] && ok || bad "missing AUTO program: output written"
empty "$TMPDIR" && ok || { bad "missing AUTO program: AUTO's directory left in TMPDIR"; ls -A "$TMPDIR" >&2; }

# ---- 8. The time limit: AUTO stopped, its directory removed; SHIMMY_AUTO_KEEP keeps it.
mkdir "$tmp/tmpdir_timeout"
TMPDIR=$tmp/tmpdir_timeout "$bin" bifurcation "$nose" --param nosegear.speed=0.5:100 --timeout 0.001 \
    --out "$tmp/timeout" > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -ne 0 ] && ok || bad "--timeout 0.001: exit $rc"
grep -q "time limit" "$tmp/err" && ok || { bad "--timeout: message"; cat "$tmp/err" >&2; }
[ ! -e "$tmp/timeout" ] && ok || bad "--timeout: output written"
empty "$tmp/tmpdir_timeout" && ok || { bad "--timeout: AUTO's directory left in TMPDIR"; ls -A "$tmp/tmpdir_timeout" >&2; }
mkdir "$tmp/tmpdir_keep"
SHIMMY_AUTO_KEEP=1 TMPDIR=$tmp/tmpdir_keep "$bin" bifurcation "$tmp/normal_form.ini" --param normal_form.mu=-1:1 \
    --no-plot --out "$tmp/keep" > /dev/null 2> "$tmp/err" || { bad "SHIMMY_AUTO_KEEP=1: run failed"; cat "$tmp/err" >&2; }
kept=$(ls -A "$tmp/tmpdir_keep")
[ "$(echo "$kept" | grep -c '^shimmy-auto-')" -eq 1 ] && [ "$(ls -A "$tmp/tmpdir_keep" | wc -l)" -eq 1 ] && \
    [ -s "$tmp/tmpdir_keep/$kept/eq/fort.7" ] && ok || { bad "SHIMMY_AUTO_KEEP=1: not one directory with eq/fort.7"; ls -AR "$tmp/tmpdir_keep" >&2; }

# ---- 9. Two analyses at once, each AUTO in its own directory: the same files.
"$bin" bifurcation "$nose" --param nosegear.speed=0.5:100 --no-plot --out "$tmp/par1" > /dev/null 2> "$tmp/err1" &
p1=$!
"$bin" bifurcation "$nose" --param nosegear.speed=0.5:100 --no-plot --out "$tmp/par2" > /dev/null 2> "$tmp/err2" &
p2=$!
wait $p1; rc1=$?
wait $p2; rc2=$?
[ $rc1 -eq 0 ] && [ $rc2 -eq 0 ] && ok || { bad "two at once: exit $rc1, $rc2"; cat "$tmp/err1" "$tmp/err2" >&2; }
[ -s "$tmp/par1/bifurcation.csv" ] && cmp -s "$tmp/par1/bifurcation.csv" "$tmp/par2/bifurcation.csv" && ok || \
    bad "two at once: the bifurcation.csv files differ (or are missing)"
cmp -s "$tmp/par1/bifurcation.csv" "$tmp/ng/bifurcation.csv" && ok || bad "two at once: bifurcation.csv differs from the run alone"
empty "$TMPDIR" && ok || { bad "two at once: AUTO's directories left in TMPDIR"; ls -A "$TMPDIR" >&2; }

# ---- 10. No temporaries left behind; --help.
[ -z "$(find "$tmp" -name '*.tmp')" ] && ok || { bad "temporary files left"; find "$tmp" -name '*.tmp' >&2; }
"$bin" bifurcation --help > "$tmp/help" 2> "$tmp/err"; rc=$?
[ $rc -eq 0 ] && ok || bad "--help: exit $rc"
grep -q '^usage: shimmy bifurcation \[CONFIG\] --param SECTION.KEY=START:STOP' "$tmp/help" && grep -q -- '--no-cycles' "$tmp/help" && ok || \
    { bad "--help: no usage"; cat "$tmp/help" >&2; }

echo "cli_bifurcation: $pass passed, $fail failed"
[ $fail -eq 0 ]
