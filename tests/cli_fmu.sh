#!/bin/bash
# shimmy fmu end to end: the FMU's files and names, the same bytes from the same input, a
# parameter override in its configuration, and bad input -> exit 2 (or 1 for an unwritable
# place) with no FMU and no temporary file left.
# usage: cli_fmu.sh PATH_TO_shimmy SOURCE_DIR
set -u
BIN=$1
SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail=0
pass=0
ok() { pass=$((pass + 1)); }
bad() { echo "FAIL: $*" >&2; fail=$((fail + 1)); }
expect() { # expect STATUS PATTERN ARGS...: the exit status and a message matching PATTERN
    local want=$1 pat=$2
    shift 2
    "$BIN" fmu "$@" >"$TMP/out" 2>"$TMP/err"
    local got=$?
    if [ "$got" -eq "$want" ] && grep -qE -- "$pat" "$TMP/err"; then ok; else
        bad "shimmy fmu $*: exit $got (want $want), stderr: $(head -3 "$TMP/err")"; fi
}

cd "$TMP"
if "$BIN" fmu "$SRC/examples/rg1.ini" >out 2>err; then ok; else bad "rg1: $(cat err)"; fi
if [ -s rg1.fmu ]; then ok; else bad "no rg1.fmu (the default name from the config)"; fi
list=$(unzip -Z1 rg1.fmu 2>/dev/null | sort | tr '\n' ' ')
want="binaries/linux64/rg1.so documentation/index.html modelDescription.xml resources/config.ini resources/fmu.ini "
if [ "$list" = "$want" ]; then ok; else bad "rg1.fmu holds: $list"; fi
unzip -p rg1.fmu modelDescription.xml >md.xml
if grep -q 'modelIdentifier="rg1"' md.xml && grep -q 'fmiVersion="2.0"' md.xml; then ok; else
    bad "modelDescription.xml: no modelIdentifier rg1 / fmiVersion 2.0"; fi
# the binary needs libc and libm only, and exports the FMI functions only
unzip -p rg1.fmu binaries/linux64/rg1.so >rg1.so
# (a sanitized build's binary needs the sanitizers' runtimes too)
needed=$(readelf -d rg1.so | awk '/NEEDED/ {gsub(/[\[\]]/, "", $5); print $5}' |
         grep -vE '^lib(asan|ubsan)\.so' | sort | tr '\n' ' ')
if [ "$needed" = "libc.so.6 libm.so.6 " ]; then ok; else bad "the binary needs: $needed"; fi
others=$(nm -D --defined-only rg1.so | awk '{print $3}' | grep -vE '^fmi[23]' | tr '\n' ' ')
if [ -z "$others" ]; then ok; else bad "the binary exports more than fmi2* and fmi3*: $others"; fi
# the same input gives the same bytes; an override changes the configuration and the GUID
"$BIN" fmu "$SRC/examples/rg1.ini" --out again.fmu >/dev/null 2>&1
if cmp -s rg1.fmu again.fmu; then ok; else bad "two exports of one configuration differ"; fi
"$BIN" fmu "$SRC/examples/rg1.ini" --set contact.f1=0.8 --name gear_f08 --out f08.fmu >/dev/null 2>err ||
    bad "override: $(cat err)"
if unzip -p f08.fmu resources/config.ini | grep -qx 'f1 = 0.8'; then ok; else bad "f1 = 0.8 not in the resources"; fi
g1=$(grep -o 'guid="[^"]*"' md.xml)
g2=$(unzip -p f08.fmu modelDescription.xml | grep -o 'guid="[^"]*"')
if [ -n "$g1" ] && [ "$g1" != "$g2" ]; then ok; else bad "the GUID did not change with the model: $g1 $g2"; fi
if unzip -Z1 f08.fmu | grep -qx binaries/linux64/gear_f08.so; then ok; else bad "--name: no gear_f08.so"; fi
# a landing: the airframe inputs by default, the sprung mass inside on request
"$BIN" fmu "$SRC/examples/rg1_landing.ini" --out l.fmu >/dev/null 2>&1
"$BIN" fmu "$SRC/examples/rg1_landing.ini" --airframe internal --out li.fmu >/dev/null 2>&1
if unzip -p l.fmu modelDescription.xml | grep -q 'name="attachment_z"' &&
   ! unzip -p li.fmu modelDescription.xml | grep -q 'name="attachment_z"'; then ok; else
    bad "attachment inputs: expected in l.fmu only"; fi

# FMI 3.0: its binary's place and description; the same binary as FMI 2.0's
if "$BIN" fmu "$SRC/examples/rg1.ini" --fmi 3 --out r3.fmu >/dev/null 2>err; then ok; else bad "--fmi 3: $(cat err)"; fi
list3=$(unzip -Z1 r3.fmu 2>/dev/null | sort | tr '\n' ' ')
want3="binaries/x86_64-linux/rg1.so documentation/index.html modelDescription.xml resources/config.ini resources/fmu.ini "
if [ "$list3" = "$want3" ]; then ok; else bad "r3.fmu holds: $list3"; fi
if unzip -p r3.fmu modelDescription.xml | grep -q 'fmiVersion="3.0"' &&
   unzip -p r3.fmu modelDescription.xml | grep -q '<EventIndicator valueReference='; then ok; else
    bad "r3.fmu: no FMI 3.0 description with event indicators"; fi
unzip -p r3.fmu binaries/x86_64-linux/rg1.so >rg1_3.so
if cmp -s rg1.so rg1_3.so; then ok; else bad "FMI 2.0 and 3.0 FMUs carry different binaries"; fi
n3=$(nm -D --defined-only rg1.so | awk '{print $3}' | grep -c '^fmi3')
if [ "$n3" -eq 75 ]; then ok; else bad "the binary exports $n3 fmi3 functions, expected 75"; fi
g3=$(unzip -p r3.fmu modelDescription.xml | grep -o 'instantiationToken="[^"]*"' | cut -d'"' -f2)
if [ -n "$g3" ] && ! grep -q "$g3" md.xml; then ok; else bad "the FMI 3.0 token equals the FMI 2.0 GUID"; fi

# bad input: exit 2, a message naming what was wrong, nothing written
expect 2 "expected CONFIG"
expect 2 "--airframe 'outside': expected 'inputs' or 'internal'" "$SRC/examples/rg1.ini" --airframe outside --out x.fmu
expect 2 "model identifier '1gear': expected a C identifier" "$SRC/examples/rg1.ini" --name 1gear --out x.fmu
expect 2 "f1 = '-1'" "$SRC/examples/rg1.ini" --set contact.f1=-1 --out x.fmu
expect 2 "missing section \[contact\]" "$SRC/examples/somieski.ini" --out x.fmu
expect 2 "unknown option" "$SRC/examples/rg1.ini" --bogus
expect 2 "fmi" "$SRC/examples/rg1.ini" --fmi 4 --out x.fmu
expect 1 "x.fmu" "$SRC/examples/rg1.ini" --out "$TMP/no/such/dir/x.fmu"
SHIMMY_FMU_BINARY="$TMP/none.so" expect 1 "cannot read the FMU binary" "$SRC/examples/rg1.ini" --out x.fmu
if [ ! -e x.fmu ] && [ -z "$(ls "$TMP" | grep '\.tmp$')" ]; then ok; else bad "a refused export left files: $(ls)"; fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
