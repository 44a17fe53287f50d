#!/usr/bin/env bash
# CLI: shimmy stability and shimmy assess write what scripts read (eigenvalues.csv,
# stability.json, plots, the map), refuse bad input with exit status 2, leave no temporaries.
set -u
bin=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
ok() { pass=$((pass+1)); }
bad() { fail=$((fail+1)); echo "FAIL: $*" >&2; }
# json FILE EXPR: evaluate a Python expression on the parsed file (j)
json() { python3 -c "import json,sys; j=json.load(open(sys.argv[1])); sys.exit(0 if ($2) else 1)" "$1"; }

# RG-1 (the default): classically stable over 1-100 m/s, 400 speeds x 7 eigenvalues.
"$bin" stability --out "$tmp/rg1" > "$tmp/stdout" 2> "$tmp/err"; rc=$?
[ $rc -eq 0 ] && ok || { bad "RG-1: exit $rc"; cat "$tmp/err" >&2; }
for f in eigenvalues.csv stability.json root_locus.png; do
    [ -s "$tmp/rg1/$f" ] && ok || bad "RG-1: no $f"
done
head -1 "$tmp/rg1/eigenvalues.csv" | grep -qx 'speed,branch,real,imag,frequency_hz,damping_ratio,mode' && ok || bad "eigenvalues.csv header"
[ "$(wc -l < "$tmp/rg1/eigenvalues.csv")" -eq $((1 + 400 * 7)) ] && ok || bad "eigenvalues.csv rows"
# every row: real part negative (stable), mode one of the four names
awk -F, 'NR > 1 && ($3 >= 0 || $7 !~ /^(x|y|gamma|tyre)$/) { exit 1 }' "$tmp/rg1/eigenvalues.csv" && ok || bad "eigenvalues.csv values"
json "$tmp/rg1/stability.json" 'j["stable"] is True and j["max_real_part"] < 0 and j["critical_speeds"] == []' && ok || bad "RG-1 stability.json"
grep -q '^stable over 1..100 m/s' "$tmp/stdout" && ok || bad "RG-1 verdict line"

# Somieski's caster: one destabilising crossing near 11.07 m/s at about 54.8 Hz (the exact
# check against Routh-Hurwitz is in test_stability).
"$bin" stability "$src/examples/somieski.ini" --speed 1:100:200 --out "$tmp/som" --no-plot > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 0 ] && ok || { bad "Somieski: exit $rc"; cat "$tmp/err" >&2; }
json "$tmp/som/stability.json" 'j["stable"] is False and len(j["critical_speeds"]) == 1 and abs(j["critical_speeds"][0]["speed"] - 11.068) < 1e-3 and abs(j["critical_speeds"][0]["frequency_hz"] - 54.83) < 1e-2 and j["critical_speeds"][0]["direction"] == "destabilising"' && ok || { bad "Somieski stability.json"; cat "$tmp/som/stability.json" >&2; }
[ ! -e "$tmp/som/root_locus.png" ] && ok || bad "--no-plot still plotted"
# the same with --set: a stiffer torsional damper moves the critical speed up
"$bin" stability "$src/examples/somieski.ini" --set gear.k_dgamma=100 --speed 1:100:200 --out "$tmp/som2" --no-plot 2> "$tmp/err" > /dev/null
json "$tmp/som2/stability.json" 'j["critical_speeds"][0]["speed"] > 12' && ok || bad "--set k_dgamma moves the critical speed"

# A map over speed x torsional damping: grid, boundary, plot.
"$bin" stability "$src/examples/somieski.ini" --speed 1:300:60 --map gear.k_dgamma=0:400:9 --out "$tmp/map" > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 0 ] && ok || { bad "map: exit $rc"; cat "$tmp/err" >&2; }
for f in stability_map.csv stability_boundary.csv stability_map.png; do
    [ -s "$tmp/map/$f" ] && ok || bad "map: no $f"
done
[ "$(wc -l < "$tmp/map/stability_map.csv")" -eq $((1 + 9 * 60)) ] && ok || bad "stability_map.csv rows"
json "$tmp/map/stability.json" 'len(j["map"]["values"]) == 9 and j["map"]["key"] == "gear.k_dgamma" and j["map"]["values"][-1]["stable"] is True and j["map"]["values"][0]["stable"] is False' && ok || bad "map in stability.json"
"$bin" stability "$src/examples/somieski.ini" --speed 1:50:20 --map gear.k_dgamma=10,20,45 --out "$tmp/map2" --no-plot > /dev/null 2>&1 && ok || bad "map with a comma list"
[ "$(wc -l < "$tmp/map2/stability_map.csv")" -eq $((1 + 3 * 20)) ] && ok || bad "comma list map rows"

# No temporaries left behind.
[ -z "$(find "$tmp" -name '*.tmp')" ] && ok || bad "temporary files left"

# Bad input: exit 2, a message saying what was expected, nothing written.
expect2() { # WHAT PATTERN ARGS...
    local what=$1 pat=$2; shift 2
    "$bin" "$@" > /dev/null 2> "$tmp/err"; local rc=$?
    [ $rc -eq 2 ] && ok || bad "$what: exit $rc"
    grep -q -- "$pat" "$tmp/err" && ok || { bad "$what: message"; cat "$tmp/err" >&2; }
}
expect2 "bad --speed" "expected START:STOP:COUNT" stability --speed 10:1:5 --out "$tmp/bad"
expect2 "non-integer count" "expected START:STOP:COUNT" stability --speed 1:10:2.5 --out "$tmp/bad"
expect2 "bad --map spec" "expected start:stop:count" stability --map gear.c_y=1:2 --out "$tmp/bad"
expect2 "bad --map key" "unknown key 'c_z'" stability --map gear.c_z=1,2 --out "$tmp/bad"
expect2 "bad --map value" "c_y" stability --map gear.c_y=-1,2 --out "$tmp/bad"
expect2 "unknown option" "unknown option '--speeds'" stability --speeds 1:2:3
expect2 "keldysh without twist" "twist_coefficient" stability --set tyre.model=keldysh --out "$tmp/bad"
expect2 "bad locked" "locked" stability --set tyre.locked=z --out "$tmp/bad"
expect2 "assess option" "unknown option '--out'" assess --out "$tmp/bad"
[ ! -e "$tmp/bad/stability.json" ] && ok || bad "output written after bad input"
"$bin" stability "$tmp/none.ini" --out "$tmp/bad" 2> "$tmp/err"; rc=$?
[ $rc -ne 0 ] && grep -q "none.ini" "$tmp/err" && ok || bad "missing config: exit $rc"

# Keldysh runs and gives 8 eigenvalues a speed.
"$bin" stability --set tyre.model=keldysh --set tyre.twist_coefficient=3 --speed 1:100:50 --out "$tmp/kel" --no-plot > /dev/null 2> "$tmp/err" && ok || { bad "keldysh run"; cat "$tmp/err" >&2; }
[ "$(wc -l < "$tmp/kel/eigenvalues.csv")" -eq $((1 + 50 * 8)) ] && ok || bad "keldysh rows"

# assess: both verdicts for RG-1, the paper's contrast.
"$bin" assess > "$tmp/assess" 2> "$tmp/err"; rc=$?
[ $rc -eq 0 ] && ok || { bad "assess: exit $rc"; cat "$tmp/err" >&2; }
grep -q '^classical .*stable over 1..100 m/s' "$tmp/assess" && ok || { bad "assess classical line"; cat "$tmp/assess" >&2; }
grep -q '^friction touchdown .*max |n_y|' "$tmp/assess" && ok || { bad "assess friction line"; cat "$tmp/assess" >&2; }

# A line break in --out: gnuplot cannot take it, refused before anything is made or written.
"$bin" stability --speed 1:100:5 --out "$tmp/nl
dir" > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q -- "--out .*: the name holds a line break" "$tmp/err" && [ ! -e "$tmp/nl" ] &&
    ok || { bad "line break in --out: exit $rc, $(ls "$tmp")"; cat "$tmp/err" >&2; }

echo "cli_stability: $pass passed, $fail failed"
[ $fail -eq 0 ]
