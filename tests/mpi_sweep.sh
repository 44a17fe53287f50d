#!/bin/bash
# MPI sweeps: build with -DSHIMMY_MPI=ON in BUILD_DIR, run a sweep on 2 ranks and compare its
# sweep.csv with the serial run's, byte for byte; then a serial sweep killed in the middle and
# resumed on 2 ranks. Not a ctest (it needs its own build); .ci/run calls it.
# usage: bash tests/mpi_sweep.sh BUILD_DIR [SOURCE_DIR]
set -u
BUILD=${1:?usage: mpi_sweep.sh BUILD_DIR [SOURCE_DIR]}
SRC=${2:-$(cd "$(dirname "$0")/.." && pwd)}
mkdir -p "$BUILD"
cmake -S "$SRC" -B "$BUILD" -DSHIMMY_MPI=ON >"$BUILD/mpi_sweep.cmake.log" 2>&1 ||
    { cat "$BUILD/mpi_sweep.cmake.log"; echo "mpi_sweep: configure failed" >&2; exit 1; }
cmake --build "$BUILD" -j2 --target shimmy_cli >"$BUILD/mpi_sweep.build.log" 2>&1 ||
    { tail -50 "$BUILD/mpi_sweep.build.log"; echo "mpi_sweep: build failed" >&2; exit 1; }
BIN=$BUILD/shimmy
CFG=$SRC/examples/rg1.ini
T=$(mktemp -d /tmp/mpi_sweep.XXXXXX)
trap 'rm -rf "$T"' EXIT
MPIRUN=(mpirun -np 2 --oversubscribe)
[ "$(id -u)" -eq 0 ] && MPIRUN+=(--allow-run-as-root)
fails=0
passes=0
ok() { passes=$((passes + 1)); }
bad() { fails=$((fails + 1)); echo "FAIL: $*" >&2; }
jlines() { cat "$1"/journal*.csv 2>/dev/null | grep -vc '^#'; }

V=(--vary contact.rolling_h=0:12:6 --vary contact.f1=0.3:0.9:4 --no-plot)
N=24
"$BIN" sweep "$CFG" "${V[@]}" --jobs 2 --out "$T/serial" >/dev/null 2>"$T/err" ||
    bad "serial: $(cat "$T/err")"
"${MPIRUN[@]}" -x OMP_NUM_THREADS=1 "$BIN" sweep "$CFG" "${V[@]}" --jobs 1 --out "$T/mpi" \
    >"$T/out" 2>"$T/err"
rc=$?
[ $rc -eq 0 ] && ok || bad "mpirun -np 2: exit $rc: $(cat "$T/err")"
cmp -s "$T/serial/sweep.csv" "$T/mpi/sweep.csv" && ok || bad "2 ranks: sweep.csv differs from serial"
[ -e "$T/mpi/journal.1.csv" ] && [ "$(grep -vc '^#' "$T/mpi/journal.1.csv")" -gt 0 ] && ok ||
    bad "rank 1 ran no case"
[ "$(jlines "$T/mpi")" -eq $N ] && ok || bad "journals of 2 ranks: $(jlines "$T/mpi") lines, want $N"
[ "$(grep -c 'sweep:' "$T/out")" -eq 1 ] && ok || bad "one summary line (rank 0): $(cat "$T/out")"

# killed serial sweep, resumed by 2 ranks
"$BIN" sweep "$CFG" "${V[@]}" --jobs 1 --out "$T/kill" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 3000); do [ "$(jlines "$T/kill")" -ge 4 ] && break; sleep 0.01; done
kill -KILL $pid 2>/dev/null
wait $pid 2>/dev/null
k=$(jlines "$T/kill")
[ "$k" -ge 4 ] && [ "$k" -lt $N ] && ok || bad "killed in the middle: $k of $N"
"${MPIRUN[@]}" -x OMP_NUM_THREADS=1 "$BIN" sweep "$CFG" "${V[@]}" --jobs 1 --resume \
    --out "$T/kill" >/dev/null 2>"$T/err"
rc=$?
[ $rc -eq 0 ] && ok || bad "resume on 2 ranks: exit $rc: $(cat "$T/err")"
cmp -s "$T/serial/sweep.csv" "$T/kill/sweep.csv" && ok || bad "killed serial + 2-rank resume differs"
[ "$(jlines "$T/kill")" -eq $N ] && ok || bad "each case once: $(jlines "$T/kill")"

# bad input under MPI: exit 2, one message
"${MPIRUN[@]}" "$BIN" sweep "$CFG" --vary contact.f1=0.3:0.9 --out "$T/bad" >/dev/null 2>"$T/err"
rc=$?
[ $rc -eq 2 ] && ok || bad "bad --vary under mpirun: exit $rc"
[ "$(grep -c 'start:stop:count' "$T/err")" -eq 1 ] && ok || bad "one error message: $(cat "$T/err")"

echo "mpi_sweep: $passes passed, $fails failed"
[ $fails -eq 0 ]
