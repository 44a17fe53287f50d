#!/bin/bash
# Install this build into a temporary prefix (cmake --install) and use it as an outsider would:
# the files in their places, then tests/external/consumer.c built against the prefix with
# pkg-config (shared, and static with --static) and with find_package(shimmy) (shimmy::shimmy
# and shimmy::shimmy_static). Every build of the consumer must print the spin-up time that the
# installed `shimmy simulate --no-plot` writes to summary.json (to its 15 digits; the four builds
# agree to the bit), and refuse a header of another version than its library. Last, a SUNDIALS
# of another major version is refused at configure time and by src/sundials_check.h.
# SANITIZE_FLAGS: the build's -fsanitize flags (SHIMMY_SANITIZE=ON); the consumer is built with
# them, since an instrumented libshimmy needs the sanitizer runtime in the program using it.
# usage: bash cli_install.sh BUILD_DIR SOURCE_DIR [SANITIZE_FLAGS]
set -u
BUILD=$1
SRC=$2
SAN=${3:-}
CC=${CC:-cc}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fails=0
passes=0
ok() { passes=$((passes + 1)); }
bad() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
check() { if eval "$1"; then ok; else bad "$2"; fi; }
finish() { echo "$passes passed, $fails failed"; [ "$fails" -eq 0 ]; exit; }

P=$TMP/prefix
if ! cmake --install "$BUILD" --prefix "$P" >"$TMP/install.log" 2>&1; then
    cat "$TMP/install.log" >&2
    bad "cmake --install $BUILD --prefix $P failed"
    finish
fi
LIBDIR=$(sed -n 's/^CMAKE_INSTALL_LIBDIR:[A-Z]*=//p' "$BUILD/CMakeCache.txt")
LIBDIR=${LIBDIR:-lib}
HDR_VERSION=$(awk '/^#define SHIMMY_VERSION_(MAJOR|MINOR|PATCH) /{v = v sep $3; sep = "."} END {print v}' \
    "$SRC/include/shimmy.h")
MAJOR=${HDR_VERSION%%.*}

# ---- the files, where GNUInstallDirs puts them
for f in include/shimmy.h "$LIBDIR/libshimmy.a" "$LIBDIR/libshimmy.so.$HDR_VERSION" \
    "$LIBDIR/pkgconfig/shimmy.pc" "$LIBDIR/cmake/shimmy/shimmyConfig.cmake" \
    "$LIBDIR/cmake/shimmy/shimmyConfigVersion.cmake" "$LIBDIR/cmake/shimmy/shimmyTargets.cmake" \
    bin/shimmy share/man/man1/shimmy.1 share/shimmy/examples/rg1.ini \
    "$LIBDIR/shimmy/fmi2/shimmy_fmi2.so" \
    share/shimmy/examples/somieski.ini share/doc/shimmy/model.md share/doc/shimmy/LICENSE \
    share/doc/shimmy/CHANGELOG.md; do
    check '[ -s "$P/$f" ]' "not installed: $f"
done
check '[ "$(readlink "$P/$LIBDIR/libshimmy.so.$MAJOR")" = "libshimmy.so.$HDR_VERSION" ]' \
    "libshimmy.so.$MAJOR is not a link to libshimmy.so.$HDR_VERSION"
check '[ "$(readlink "$P/$LIBDIR/libshimmy.so")" = "libshimmy.so.$MAJOR" ]' \
    "libshimmy.so is not a link to libshimmy.so.$MAJOR"
check 'cmp -s "$SRC/include/shimmy.h" "$P/include/shimmy.h"' "installed shimmy.h differs from the source's"
check 'cmp -s "$SRC/examples/rg1.ini" "$P/share/shimmy/examples/rg1.ini"' "installed rg1.ini differs"
for f in "$SRC"/docs/*.md; do
    check 'cmp -s "$f" "$P/share/doc/shimmy/$(basename "$f")"' "docs/$(basename "$f") not installed as is"
done
# the man page formats without a warning and names every subcommand
if command -v groff >/dev/null; then
    groff -man -Tutf8 -ww -z "$P/share/man/man1/shimmy.1" 2>"$TMP/groff.err"
    check '[ ! -s "$TMP/groff.err" ]' "groff warnings in shimmy.1: $(head -5 "$TMP/groff.err")"
fi
for c in simulate contact sweep stability assess bifurcation fmu keys version; do
    check 'grep -q "^\.SS $c\b" "$P/share/man/man1/shimmy.1"' "shimmy.1 has no section for '$c'"
done

# ---- the installed binary: its version, and the reference run
"$P/bin/shimmy" --version >"$TMP/version.txt" 2>&1
check '[ "$(cat "$TMP/version.txt")" = "shimmy $HDR_VERSION" ]' "shimmy --version: $(cat "$TMP/version.txt")"
check '[ "$("$P/bin/shimmy" version)" = "shimmy $HDR_VERSION" ]' "shimmy version differs from --version"
if ! "$P/bin/shimmy" simulate --no-plot --out "$TMP/sim" >/dev/null 2>"$TMP/sim.err"; then
    bad "installed shimmy simulate failed: $(cat "$TMP/sim.err")"
    finish
fi
# the installed `shimmy fmu` packs the installed FMU binary (found from the program's place)
if "$P/bin/shimmy" fmu "$P/share/shimmy/examples/rg1.ini" --out "$TMP/rg1.fmu" >/dev/null 2>"$TMP/fmu.err"; then
    unzip -p "$TMP/rg1.fmu" binaries/linux64/rg1.so >"$TMP/rg1.so" 2>/dev/null
    check 'cmp -s "$TMP/rg1.so" "$P/$LIBDIR/shimmy/fmi2/shimmy_fmi2.so"' \
        "the installed shimmy fmu did not pack the installed FMU binary"
else
    bad "installed shimmy fmu failed: $(cat "$TMP/fmu.err")"
fi
# the installed `shimmy bifurcation` runs the installed AUTO program, LIBDIR/shimmy/shimmy-auto,
# found from the program's place (no SHIMMY_AUTO_PROGRAM): the Hopf normal form's Hopf point
AUTO_PROG=$P/$LIBDIR/shimmy/shimmy-auto
check '[ -f "$AUTO_PROG" ] && [ -x "$AUTO_PROG" ]' "not installed or not executable: $LIBDIR/shimmy/shimmy-auto"
printf '[normal_form]\nmu = -1\n' >"$TMP/normal_form.ini"
bif_hb() { # OUT: run the installed shimmy bifurcation on the normal form into OUT
    (unset SHIMMY_AUTO_PROGRAM SHIMMY_AUTO_KEEP; "$P/bin/shimmy" bifurcation "$TMP/normal_form.ini" \
        --param normal_form.mu=-1:1 --no-plot --out "$1" >/dev/null 2>"$1.err")
}
if bif_hb "$TMP/bif"; then
    check 'python3 -c "import json, sys; sp = json.load(open(sys.argv[1]))[\"special_points\"]; sys.exit(0 if any(p[\"type\"] == \"HB\" and abs(p[\"normal_form.mu\"]) < 1e-6 for p in sp) else 1)" "$TMP/bif/bifurcation.json"' \
        "installed shimmy bifurcation: no HB at mu = 0 in bifurcation.json"
    # and it was the installed program that ran: without it, none is found (unless the build's
    # own install path holds one, which would then be found instead)
    BUILD_AUTO=$(sed -n 's/^CMAKE_INSTALL_PREFIX:[A-Z]*=//p' "$BUILD/CMakeCache.txt")/$LIBDIR/shimmy/shimmy-auto
    if [ ! -e "$BUILD_AUTO" ] && mv "$AUTO_PROG" "$AUTO_PROG.away"; then
        bif_hb "$TMP/bif_none"
        rc=$?
        mv "$AUTO_PROG.away" "$AUTO_PROG"
        check '[ $rc -ne 0 ] && grep -q "shimmy-auto.*not found" "$TMP/bif_none.err"' \
            "installed shimmy bifurcation without the installed shimmy-auto: exit $rc, $(cat "$TMP/bif_none.err")"
    fi
else
    bad "installed shimmy bifurcation failed: $(cat "$TMP/bif.err")"
fi
# summary.json holds 15 significant digits where they read back within an ulp (cJSON): compare
# there; the consumers' %.17g values must agree with each other to the bit.
g15() { python3 -c 'import json, sys; print("%.15g" % float(json.load(open(sys.argv[1]))["spinup_time"]))' "$1" 2>/dev/null; }
REF=$(g15 "$TMP/sim/summary.json")
check '[ -n "$REF" ] && [ "$REF" != nan ]' "no spin-up time in summary.json"
# the installed example is RG-1 as compiled in
"$P/bin/shimmy" simulate "$P/share/shimmy/examples/rg1.ini" --no-plot --out "$TMP/sim_ini" \
    >/dev/null 2>&1
check '[ "$(g15 "$TMP/sim_ini/summary.json")" = "$REF" ]' "installed rg1.ini gives another spin-up time"

# prints "version V / spinup_time T / rows N"; compares T with summary.json's as doubles
run_consumer() { # NAME EXE [env...]
    local name=$1 exe=$2
    shift 2
    env "$@" "$exe" >"$TMP/$name.out" 2>"$TMP/$name.err"
    local rc=$?
    if [ $rc -ne 0 ]; then
        bad "$name: exit status $rc: $(cat "$TMP/$name.err")"
        return
    fi
    check 'grep -qx "version $HDR_VERSION" "$TMP/$name.out"' "$name: version line: $(head -1 "$TMP/$name.out")"
    local t
    t=$(sed -n 's/^spinup_time //p' "$TMP/$name.out")
    check '[ "$(python3 -c "print(\"%.15g\" % float(\"$t\"))" 2>/dev/null)" = "$REF" ]' \
        "$name: spin-up time $t, the installed shimmy simulate gave $REF"
    echo "$t" >>"$TMP/spinup_times"
}
needs_libshimmy() { readelf -d "$1" | grep -q 'NEEDED.*\[libshimmy\.so\.'"$MAJOR"'\]'; }

# ---- pkg-config
export PKG_CONFIG_PATH=$P/$LIBDIR/pkgconfig
PC_VERSION=$(pkg-config --modversion shimmy 2>"$TMP/pc.err")
check '[ "$PC_VERSION" = "$HDR_VERSION" ]' "pkg-config --modversion shimmy: '$PC_VERSION' $(cat "$TMP/pc.err")"
PC_LIBDIR=$(pkg-config --variable=libdir shimmy)
check '[ "$(cd "$PC_LIBDIR" 2>/dev/null && pwd -P)" = "$(cd "$P/$LIBDIR" && pwd -P)" ]' \
    "pkg-config libdir $PC_LIBDIR is not the prefix's (relocation)"
WARN=(-std=c17 -Wall -Wextra -Wpedantic -Werror)
# shared: -Wl,-rpath so that the prefix's library is the one loaded (not the build tree's)
# shellcheck disable=SC2086,SC2046
if $CC "${WARN[@]}" $SAN "$SRC/tests/external/consumer.c" -o "$TMP/consumer_pc" \
    $(pkg-config --cflags --libs shimmy) -Wl,-rpath,"$PC_LIBDIR" 2>"$TMP/cc.err"; then
    ok
    check 'needs_libshimmy "$TMP/consumer_pc"' "pkg-config consumer does not need libshimmy.so.$MAJOR"
    check '[ "$(ldd "$TMP/consumer_pc" | sed -n "s/.*libshimmy[^ ]* => \([^ ]*\) .*/\1/p")" -ef "$P/$LIBDIR/libshimmy.so.$MAJOR" ]' \
        "pkg-config consumer loads another libshimmy: $(ldd "$TMP/consumer_pc" | grep libshimmy)"
    run_consumer pkg-config "$TMP/consumer_pc"
else
    bad "cc \$(pkg-config --cflags --libs shimmy) failed: $(head -20 "$TMP/cc.err")"
fi
# static: libshimmy.a in place of -lshimmy (the linker would take the .so), then what
# --static adds (Libs.private, Requires.private) must be all it needs
STATIC_LIBS=$(pkg-config --static --libs shimmy | sed "s#-lshimmy\b#$PC_LIBDIR/libshimmy.a#")
# shellcheck disable=SC2086,SC2046
if $CC "${WARN[@]}" $SAN "$SRC/tests/external/consumer.c" -o "$TMP/consumer_pc_static" \
    $(pkg-config --cflags shimmy) $STATIC_LIBS 2>"$TMP/cc.err"; then
    ok
    check '! needs_libshimmy "$TMP/consumer_pc_static"' "static consumer needs libshimmy.so"
    run_consumer pkg-config-static "$TMP/consumer_pc_static"
else
    bad "cc with pkg-config --static ($STATIC_LIBS) failed: $(head -20 "$TMP/cc.err")"
fi
# skew: a header of another version than the library is caught at run time
mkdir -p "$TMP/skew"
sed 's/^#define SHIMMY_VERSION_PATCH [0-9]*$/#define SHIMMY_VERSION_PATCH 99/' "$P/include/shimmy.h" \
    >"$TMP/skew/shimmy.h"
# shellcheck disable=SC2086,SC2046
if $CC "${WARN[@]}" $SAN -I"$TMP/skew" "$SRC/tests/external/consumer.c" -o "$TMP/consumer_skew" \
    $(pkg-config --libs shimmy) -Wl,-rpath,"$PC_LIBDIR" 2>"$TMP/cc.err"; then
    "$TMP/consumer_skew" >/dev/null 2>"$TMP/skew.err"
    rc=$?
    check '[ $rc -eq 3 ]' "skewed header: exit status $rc, expected 3"
    check 'grep -q "built against shimmy $MAJOR\.[0-9]*\.99 .*running with shimmy $HDR_VERSION" "$TMP/skew.err"' \
        "skewed header: message $(cat "$TMP/skew.err")"
else
    bad "skewed consumer did not build: $(head -20 "$TMP/cc.err")"
fi

# ---- CMake: find_package(shimmy VERSION) with CMAKE_PREFIX_PATH
unset PKG_CONFIG_PATH
EXT=$TMP/ext
if cmake -S "$SRC/tests/external" -B "$EXT" -DCMAKE_PREFIX_PATH="$P" -DSHIMMY_WANT="$HDR_VERSION" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER="$CC" -DCMAKE_C_FLAGS="$SAN" \
    >"$TMP/ext.log" 2>&1 && cmake --build "$EXT" -j2 >>"$TMP/ext.log" 2>&1; then
    ok
    check 'grep -q "^shimmy_DIR:PATH=$P/" "$EXT/CMakeCache.txt"' \
        "find_package found another shimmy: $(grep '^shimmy_DIR' "$EXT/CMakeCache.txt")"
    check 'needs_libshimmy "$EXT/consumer"' "shimmy::shimmy consumer does not need libshimmy.so.$MAJOR"
    check '! needs_libshimmy "$EXT/consumer_static"' "shimmy::shimmy_static consumer needs libshimmy.so"
    run_consumer cmake "$EXT/consumer"
    run_consumer cmake-static "$EXT/consumer_static"
else
    bad "consumer with find_package(shimmy $HDR_VERSION): $(tail -30 "$TMP/ext.log")"
fi
# another major version is refused
if cmake -S "$SRC/tests/external" -B "$TMP/ext_major" -DCMAKE_PREFIX_PATH="$P" \
    -DSHIMMY_WANT="$((MAJOR + 1)).0" >"$TMP/ext_major.log" 2>&1; then
    bad "find_package(shimmy $((MAJOR + 1)).0) accepted version $HDR_VERSION"
else
    check 'grep -q "shimmyConfig.cmake, version: $HDR_VERSION" "$TMP/ext_major.log"' \
        "find_package(shimmy $((MAJOR + 1)).0) failed for another reason: $(tail -15 "$TMP/ext_major.log")"
fi

# ---- SUNDIALS of another major version: refused at configure time, and by src/sundials_check.h
SUNCFG=$(echo '#include <sundials/sundials_config.h>' | $CC -E -H -x c - 2>&1 >/dev/null |
    sed -n 's/^\. *//p' | grep 'sundials/sundials_config\.h$' | head -1)
if [ -n "$SUNCFG" ]; then
    mkdir -p "$TMP/sun7/sundials" "$TMP/sun7/cvode"
    sed 's/^#define SUNDIALS_VERSION_MAJOR .*/#define SUNDIALS_VERSION_MAJOR 7/;
         s/^#define SUNDIALS_VERSION_MINOR .*/#define SUNDIALS_VERSION_MINOR 1/' "$SUNCFG" \
        >"$TMP/sun7/sundials/sundials_config.h"
    : >"$TMP/sun7/cvode/cvode.h"
    if cmake -S "$SRC" -B "$TMP/sun7/build" -DSHIMMY_SUNDIALS_INCLUDE_DIR="$TMP/sun7" \
        -DSHIMMY_CVODE_INCLUDE_DIR="$TMP/sun7" >"$TMP/sun7.log" 2>&1; then
        bad "configuring against a SUNDIALS 7 sundials_config.h succeeded"
    else
        check 'tr -s " \n" "  " <"$TMP/sun7.log" | grep -q "shimmy needs the SUNDIALS 6 API (Debian 12: libsundials-dev 6.4.1); found 7\.1\.[0-9]* in $TMP/sun7/sundials/sundials_config.h"' \
            "configure against SUNDIALS 7: $(grep -A3 'CMake Error' "$TMP/sun7.log" | head -6)"
    fi
    printf '#include "sundials_check.h"\nint shimmy_probe;\n' >"$TMP/probe.c"
    : >"$TMP/probe.err"
    check '$CC -c -I"$SRC/src" "$TMP/probe.c" -o "$TMP/probe.o" 2>"$TMP/probe.err"' \
        "sundials_check.h refuses the installed SUNDIALS: $(cat "$TMP/probe.err")"
    check '! $CC -c -I"$TMP/sun7" -I"$SRC/src" "$TMP/probe.c" -o "$TMP/probe7.o" 2>"$TMP/probe7.err" &&
        grep -q "shimmy needs the SUNDIALS 6 API" "$TMP/probe7.err"' "sundials_check.h let SUNDIALS 7 through"
else
    bad "no sundials/sundials_config.h on the compiler's include path"
fi

# the four builds of the consumer ran the same code: the same double
check '[ "$(wc -l <"$TMP/spinup_times" 2>/dev/null)" -eq 4 ] && [ "$(sort -u "$TMP/spinup_times" | wc -l)" -eq 1 ]' \
    "consumers disagree or some did not run: $(tr '\n' ' ' 2>/dev/null <"$TMP/spinup_times")"

finish
