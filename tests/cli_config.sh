#!/usr/bin/env bash
# CLI: bad configurations give exit status 2 and a message with file, line and key;
# docs/config.md's key reference is exactly what `shimmy keys` prints.
set -u
bin=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
ok() { pass=$((pass+1)); }
bad() { fail=$((fail+1)); echo "FAIL: $*" >&2; }

# The reference in docs/config.md, between its markers, equals the schema.
sed -n '/<!-- keys:begin -->/,/<!-- keys:end -->/p' "$src/docs/config.md" | sed '1d;$d' > "$tmp/doc.md"
"$bin" keys > "$tmp/keys.md"
if diff -u "$tmp/keys.md" "$tmp/doc.md" > "$tmp/diff"; then ok; else bad "docs/config.md differs from 'shimmy keys'"; cat "$tmp/diff" >&2; fi

# A wrong value in the file: exit 2, message names file:line and key.
sed 's/^f1 = 0.6/f1 = zero/' "$src/examples/rg1.ini" > "$tmp/bad.ini"
line=$(grep -n '^f1 = zero' "$tmp/bad.ini" | cut -d: -f1)
"$bin" simulate "$tmp/bad.ini" --out "$tmp/out" --no-plot 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && ok || bad "bad value: exit $rc"
grep -q "bad.ini:$line: \[contact\] f1 = 'zero': expected a number" "$tmp/err" && ok || { bad "bad value message"; cat "$tmp/err" >&2; }
[ ! -e "$tmp/out/summary.json" ] && ok || bad "no output after a config error"

# A bad --set: exit 2 and the override named.
"$bin" simulate --set contact.f9=1 --out "$tmp/out" --no-plot 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && ok || bad "bad --set: exit $rc"
grep -q "contact.f9=1" "$tmp/err" && grep -q "unknown key 'f9'" "$tmp/err" && ok || { bad "bad --set message"; cat "$tmp/err" >&2; }

# A missing file: exit non-zero, file named.
"$bin" simulate "$tmp/none.ini" --no-plot --out "$tmp/out" 2> "$tmp/err"; rc=$?
[ $rc -ne 0 ] && grep -q "none.ini" "$tmp/err" && ok || bad "missing file: exit $rc"

# Unknown command: exit 2.
"$bin" frobnicate 2>/dev/null; rc=$?
[ $rc -eq 2 ] && ok || bad "unknown command: exit $rc"

# Switching the load kind by --set without its keys: exit 2, never a silent zero rise time.
"$bin" simulate --set contact.load=ramp --out "$tmp/out" --no-plot 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "load_rise_time" "$tmp/err" && ok || { bad "ramp without rise time: exit $rc"; cat "$tmp/err" >&2; }
"$bin" simulate --set contact.load=table --out "$tmp/out" --no-plot 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "load_table" "$tmp/err" && ok || { bad "table without load_table: exit $rc"; cat "$tmp/err" >&2; }
# ... and with them, in that order, it runs.
"$bin" simulate --set contact.load_rise_time=0.05 --set contact.load_initial=2000 \
    --set contact.load=ramp --set run.t_end=0.02 --out "$tmp/ramp" --no-plot > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 0 ] && ok || { bad "ramp with its keys: exit $rc"; cat "$tmp/err" >&2; }

# More output rows than a run can buffer: exit 2 with a message, not a silently empty run.
"$bin" simulate --set run.output_step=1e-300 --out "$tmp/out" --no-plot 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "output_step" "$tmp/err" && ok || { bad "tiny output_step: exit $rc"; cat "$tmp/err" >&2; }

# A line longer than inih's buffer: named, not misread as a broken value on the next line.
pairs=$(for i in $(seq 1 40); do printf '%d:0.08, ' $((1000 * i)); done)
sed "s/^semi_axis_a = .*/semi_axis_a_table = ${pairs%, }/" "$src/examples/rg1.ini" > "$tmp/long.ini"
line=$(grep -n '^semi_axis_a_table' "$tmp/long.ini" | cut -d: -f1)
"$bin" simulate "$tmp/long.ini" --out "$tmp/out" --no-plot 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "long.ini:$line: line longer than" "$tmp/err" && ok || { bad "long line: exit $rc"; cat "$tmp/err" >&2; }

# shimmy contact on a spot whose a is a table against load: a(N) at the nominal load.
sed "s/^semi_axis_a = .*/semi_axis_a_table = 5000:0.05, 20000:0.11/" "$src/examples/rg1.ini" > "$tmp/atab.ini"
printf 'v1,v2,omega\n0,0,10\n' | "$bin" contact "$tmp/atab.ini" --method exact > "$tmp/rows" 2> "$tmp/err"; rc=$?
[ $rc -eq 0 ] && ok || { bad "contact with semi_axis_a_table: exit $rc"; cat "$tmp/err" >&2; }
sed "s/^semi_axis_a = .*/semi_axis_a = 0.07/" "$src/examples/rg1.ini" > "$tmp/a07.ini"
printf 'v1,v2,omega\n0,0,10\n' | "$bin" contact "$tmp/a07.ini" --method exact > "$tmp/rows07" 2>/dev/null
# a(10 kN) = 0.05 + 0.06 * 5/15 = 0.07 m: the same resultants as a = 0.07 given as a scalar
[ -s "$tmp/rows" ] && cmp -s "$tmp/rows" "$tmp/rows07" && ok || bad "contact a(N) at the nominal load: $(cat "$tmp/rows" "$tmp/rows07")"

echo "cli_config: $pass passed, $fail failed"
[ $fail -eq 0 ]
