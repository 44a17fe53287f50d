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

echo "cli_config: $pass passed, $fail failed"
[ $fail -eq 0 ]
