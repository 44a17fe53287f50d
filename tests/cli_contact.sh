#!/bin/bash
# shimmy contact end to end: rows in, resultants out (checked against closed forms of
# docs/model.md), bad rows and usage -> exit 2 with the line named, --curves writes its files.
# usage: cli_contact.sh PATH_TO_shimmy SOURCE_DIR
set -u
BIN=$1
SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail=0
pass=0
ok() { pass=$((pass + 1)); }
bad() { echo "FAIL: $*" >&2; fail=$((fail + 1)); }

# A circle with uniform pressure, isotropic f, h = 0, no regularisation: docs/model.md closed forms.
cat >"$TMP/circle.ini" <<'EOF'
[contact]
semi_axis_a = 0.1
semi_axis_b = 0.1
pressure = uniform
f1 = 0.5
f2 = 0.5
rolling_h = 0
normal_load = 1000
regularisation = 0
method = exact
EOF

# rows: pure sliding, pure spin, k = 1, and all zero
printf 'v1,v2,omega\n2,0,0\n0,0,10\n0, 1 ,10\n0,0,0\n' >"$TMP/in.csv"
for m in exact table pade ellipsoid; do
    if "$BIN" contact "$TMP/circle.ini" --method $m <"$TMP/in.csv" >"$TMP/out_$m.csv" 2>"$TMP/err"; then ok; else
        bad "--method $m exit $?: $(cat "$TMP/err")"; fi
    if [ "$(head -1 "$TMP/out_$m.csv")" = "v1,v2,omega,F1,F2,Mz,N,My" ]; then ok; else bad "$m header"; fi
    if [ "$(wc -l <"$TMP/out_$m.csv")" -eq 5 ]; then ok; else bad "$m: expected 4 rows"; fi
done
# exact: F1 = -fN in pure sliding; |Mz| = 2/3 f N a in pure spin; at k = 1 (u = a omega)
# phi = 8/(3 pi), m = 8/(9 pi); zero motion gives zero friction; N and My = 0 echoed.
awk -F, -v f=0.5 -v N=1000 -v a=0.1 '
    function chk(got, want, tol, what) { if (got - want > tol || want - got > tol) { printf "%s: got %.17g want %.17g\n", what, got, want; bad++ } }
    NR == 2 { chk($4, -f*N, 1e-9, "sliding F1"); chk($5, 0, 1e-9, "sliding F2"); chk($6, 0, 1e-9, "sliding Mz") }
    NR == 3 { chk($4, 0, 1e-9, "spin F1"); chk($6, -2/3*f*N*a, 1e-9, "spin Mz") }
    NR == 4 { pi = atan2(0, -1); chk($5, -f*N*8/(3*pi), 1e-7, "k=1 F2"); chk($6, -f*N*a*8/(9*pi), 1e-7, "k=1 Mz") }
    NR == 5 { chk($4, 0, 0, "rest F1"); chk($6, 0, 0, "rest Mz") }
    NR >= 2 { chk($7, N, 0, "N"); chk($8, 0, 0, "My") }
    END { exit bad ? 1 : 0 }' "$TMP/out_exact.csv" && ok || bad "exact values off docs/model.md"
# the table agrees with exact to 1e-4 f N; pade at k = 1 is the docs/model.md law F = -fN u/(u + a w)
paste -d, "$TMP/out_exact.csv" "$TMP/out_table.csv" | awk -F, -v s=500 '
    NR > 1 { for (k = 4; k <= 6; k++) { d = $k - $(k + 8); if (d < 0) d = -d; if (d > 1e-4 * s) { print "table off by " d; bad++ } } }
    END { exit bad ? 1 : 0 }' && ok || bad "table vs exact"
awk -F, 'NR == 4 { d = $5 + 500 * 1 / (1 + 1); if (d < 0) d = -d; exit d > 1e-9 }' "$TMP/out_pade.csv" && ok ||
    bad "pade k = 1 force"
# round trip of the inputs: %.17g reads back to the same value
printf 'v1,v2,omega\n0.1,-0.30000000000000004,7.123456789012345\n' |
    "$BIN" contact "$TMP/circle.ini" | awk -F, 'NR == 2 { exit !($1 == 0.1 && $2 == -0.30000000000000004 && $3 == 7.123456789012345) }' &&
    ok || bad "inputs do not round-trip"
# default method from the file ([contact] method = exact) equals --method exact
"$BIN" contact "$TMP/circle.ini" <"$TMP/in.csv" | cmp -s - "$TMP/out_exact.csv" && ok || bad "default method"

# malformed rows: exit 2, the line named, nothing on stdout
expect_bad_row() { # input, line number
    printf "$1" | "$BIN" contact "$TMP/circle.ini" >"$TMP/o" 2>"$TMP/e"
    rc=$?
    [ $rc -eq 2 ] && ok || bad "row '$1': exit $rc, expected 2"
    grep -q "line $2" "$TMP/e" && ok || bad "row '$1': message lacks 'line $2': $(cat "$TMP/e")"
    [ ! -s "$TMP/o" ] && ok || bad "row '$1': stdout not empty"
}
expect_bad_row 'v1,v2,omega\n1,2,3\n1,2\n' 3
expect_bad_row 'v1,v2,omega\n1,2,3\n\n1,2,3,4\n' 4
expect_bad_row 'v1,v2,omega\n1,abc,3\n' 2
expect_bad_row 'v1,v2,omega\n1,2,nan\n' 2
expect_bad_row 'v1,v2,omega\n1,2,1e999\n' 2
expect_bad_row 'x,y,z\n1,2,3\n' 1
# a NUL byte is named as one, with its line and column (not as a long line)
printf 'v1,v2,omega\n1,2,3\n1,\0002,3\n' | "$BIN" contact "$TMP/circle.ini" >"$TMP/o" 2>"$TMP/e"
rc=$?
[ $rc -eq 2 ] && grep -q "stdin line 3, column 3: a NUL byte" "$TMP/e" && ! grep -q longer "$TMP/e" && ok ||
    bad "NUL byte: exit $rc, '$(cat "$TMP/e")'"
# a UTF-8 byte order mark opens a file as the INI reader takes it (only at its start)
printf '\357\273\277v1,v2,omega\r\n0,0,10\r\n' | "$BIN" contact "$TMP/circle.ini" >"$TMP/o" 2>"$TMP/e" &&
    [ "$(wc -l <"$TMP/o")" -eq 2 ] && ok || bad "byte order mark refused: '$(cat "$TMP/e")'"
expect_bad_row 'v1,v2,omega\n\357\273\2770,0,10\n' 2

# usage errors: exit 2 and a message
for args in "" "--method" "$TMP/circle.ini --method fast" "$TMP/circle.ini --bogus" \
    "$TMP/circle.ini extra" "$TMP/missing.ini" "$TMP/circle.ini --curves $TMP/c --method exact"; do
    "$BIN" contact $args </dev/null >/dev/null 2>"$TMP/e"
    rc=$?
    [ $rc -eq 2 ] && [ -s "$TMP/e" ] && ok || bad "args '$args': exit $rc, message '$(cat "$TMP/e")'"
done
# a bad [contact] value is a config error naming the key
sed 's/^f1 = 0.5/f1 = -1/' "$TMP/circle.ini" >"$TMP/badf.ini"
"$BIN" contact "$TMP/badf.ini" </dev/null >/dev/null 2>"$TMP/e"
rc=$?
[ $rc -eq 2 ] && grep -q "f1" "$TMP/e" && ok || bad "f1 = -1: exit $rc, '$(cat "$TMP/e")'"

# --curves: CSV with a header and 241 rows, two PNGs, no temporaries left behind
if "$BIN" contact "$SRC/examples/rg1.ini" --curves "$TMP/curves/sub" 2>"$TMP/e"; then ok; else
    bad "--curves exit $?: $(cat "$TMP/e")"; fi
[ "$(head -1 "$TMP/curves/sub/curves.csv" | cut -d, -f1-4)" = "aw_over_u,F1_exact,F2_exact,Mz_exact" ] && ok ||
    bad "curves.csv header"
[ "$(wc -l <"$TMP/curves/sub/curves.csv")" -eq 242 ] && ok || bad "curves.csv rows"
for png in curves.png curves_error.png; do
    head -c 8 "$TMP/curves/sub/$png" 2>/dev/null | od -An -c | grep -q "P   N   G" && ok || bad "$png is not a PNG"
done
ls "$TMP/curves/sub" | grep -q tmp && bad "temporary files left" || ok
# a line break in DIR: gnuplot cannot take it, refused before anything is made or written
"$BIN" contact "$SRC/examples/rg1.ini" --curves "$TMP/nl
dir" 2>"$TMP/e"
rc=$?
[ $rc -eq 2 ] && grep -q -- "--curves .*: the name holds a line break" "$TMP/e" && [ ! -e "$TMP/nl" ] &&
    [ ! -e "$TMP/nl
dir" ] && ok || bad "line break in --curves: exit $rc, '$(cat "$TMP/e")', $(ls "$TMP")"
# the curves' exact column reaches the pure-spin and pure-sliding limits at the ends
awk -F, 'NR == 2 { if ($2 < 0.99) exit 1 } END { }' "$TMP/curves/sub/curves.csv" && ok || bad "curves: F1 at a w/u = 0.01"

# a subnormal input is a number (strtod's underflow ERANGE is no error); overflow is refused
printf 'v1,v2,omega\n-1e-310,0,5\n' | "$BIN" contact "$TMP/circle.ini" >"$TMP/tiny.csv" 2>"$TMP/err" \
    && [ "$(wc -l <"$TMP/tiny.csv")" -eq 2 ] && ok || bad "subnormal v1 refused: $(cat "$TMP/err")"
printf 'v1,v2,omega\n1e400,0,5\n' | "$BIN" contact "$TMP/circle.ini" >/dev/null 2>"$TMP/err"
[ $? -eq 2 ] && grep -q "line 2" "$TMP/err" && ok || bad "overflowing v1 accepted"

# every finite row gives finite resultants, with every method (|v| ~ 1e155 overflowed its square)
for m in exact table pade ellipsoid; do
    printf 'v1,v2,omega\n1e155,0,0\n-1e300,1e300,1.7e308\n1e-300,0,5e-320\n' |
        "$BIN" contact "$SRC/examples/rg1.ini" --method "$m" >"$TMP/huge.csv" 2>"$TMP/err"
    [ $? -eq 0 ] && [ "$(wc -l <"$TMP/huge.csv")" -eq 4 ] && ! grep -qi 'nan\|inf' "$TMP/huge.csv" &&
        ok || bad "$m: huge or tiny rows: $(cat "$TMP/huge.csv" "$TMP/err")"
done
awk -F, 'NR == 2 && ($4 != -6000 || $5 != 0) { exit 1 }' "$TMP/huge.csv" && ok ||
    bad "v1 = 1e155 slides with F1 = -f1 N: $(sed -n 2p "$TMP/huge.csv")"
# an elongated spot: b/a = 60 costs what a round one does with the exact method (the table is
# refused, naming its range); more elongated than 1e3 is refused, naming the limit
printf 'v1,v2,omega\n1,0.5,3\n' | timeout 20 "$BIN" contact "$SRC/examples/rg1.ini" \
    --set contact.semi_axis_a=0.001 --set contact.method=exact >"$TMP/long.csv" 2>"$TMP/err" &&
    [ "$(wc -l <"$TMP/long.csv")" -eq 2 ] && ok || bad "b/a = 60 exact: $(cat "$TMP/err")"
for s in contact.semi_axis_a=1e-300 contact.semi_axis_b=1e-5; do
    printf 'v1,v2,omega\n1,0.5,3\n' | timeout 20 "$BIN" contact "$SRC/examples/rg1.ini" \
        --set "$s" --set contact.method=exact >/dev/null 2>"$TMP/err"
    rc=$?
    [ $rc -eq 2 ] && grep -q "expected 0.001 <= b/a <= 1000" "$TMP/err" && ok ||
        bad "$s: exit $rc: $(cat "$TMP/err")"
done
printf 'v1,v2,omega\n1,0.5,3\n' | timeout 20 "$BIN" contact "$SRC/examples/rg1.ini" \
    --set contact.semi_axis_a=0.001 >/dev/null 2>"$TMP/err"
rc=$?
[ $rc -eq 2 ] && grep -q "0.05 <= b/a <= 5" "$TMP/err" && ok || bad "b/a = 60 table: exit $rc: $(cat "$TMP/err")"

echo "cli_contact: $pass passed, $fail failed"
[ $fail -eq 0 ]
