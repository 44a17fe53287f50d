#!/bin/bash
# MPI sweeps: build with -DSHIMMY_MPI=ON in BUILD_DIR, run a sweep on 2 ranks and compare its
# sweep.csv with the serial run's, byte for byte; then a serial sweep killed in the middle and
# resumed on 2 ranks; then 2-rank sweeps with one rank (1, or 0) SIGKILLed at several moments
# and resumed on 2 ranks. mpirun runs under `timeout 120`: a hang fails. Not a ctest (it needs
# its own build); .ci/run calls it.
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
MPIRUN=(timeout 120 mpirun -np 2 --oversubscribe)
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

# MPI sweeps with one rank SIGKILLed mid-run, then resumed on 2 ranks: rank 1 (a worker) and
# rank 0 (the rank that gathers and writes), each kill at another moment (a threshold of the
# killed rank's journalled cases, once rank 1 has journalled one). Checked: mpirun fails (Open
# MPI aborts the job, the other rank too, about 2 s later: it exits 128+9), the killed rank had
# not finished its share, no sweep.csv (written only once every case is journalled) and no
# *.tmp; the resume exits 0 with the serial sweep.csv, takes the journalled cases from the
# journals and runs only the others. A sweep that ends before the kill is a failure, not a pass.
VK=(--vary contact.rolling_h=0:12:13 --vary contact.f1=0.3:0.9:25 --no-plot)
NK=325
SHARE=$((NK / 2)) # rank 1's share (round-robin); rank 0 has one case more
jcount() { if [ -e "$1" ]; then grep -vc '^#' "$1"; else echo 0; fi; }
ntmp() { find "$1" -name '*.tmp' | wc -l; }
# pid of the shimmy process of MPI rank $2 among the descendants of $1
rank_pid() {
    local todo=$1 rank=$2 p c
    while [ -n "$todo" ]; do
        set -- $todo
        p=$1
        shift
        todo="$*"
        if [ "$(cat /proc/$p/comm 2>/dev/null)" = shimmy ] &&
            tr '\0' '\n' </proc/$p/environ 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$rank"; then
            echo "$p"
            return
        fi
        for c in $(pgrep -P "$p"); do todo="$todo $c"; done
    done
}
kill_t0=$SECONDS
"$BIN" sweep "$CFG" "${VK[@]}" --jobs 2 --out "$T/kref" >/dev/null 2>"$T/err" ||
    bad "serial reference of $NK cases: $(cat "$T/err")"
ref_s=$((SECONDS - kill_t0))
ktrial() { # name, rank to kill, threshold of its journalled cases
    local name=$1 rk=$2 thr=$3 D=$T/$1 mp kp rc t0 own atk atall after
    own=$D/journal.$rk.csv
    [ "$rk" -eq 0 ] && own=$D/journal.csv
    local sweep=("$BIN" sweep "$CFG" "${VK[@]}" --jobs 1)
    "${MPIRUN[@]}" -x OMP_NUM_THREADS=1 "${sweep[@]}" --out "$D" >"$D.out" 2>"$D.err" &
    mp=$!
    t0=$SECONDS
    # the rank's pid as soon as it runs shimmy (found before the cases start), then the kill at
    # once at the threshold
    kp=
    while kill -0 "$mp" 2>/dev/null && [ $((SECONDS - t0)) -lt 100 ] && [ -z "$kp" ]; do
        kp=$(rank_pid "$mp" "$rk")
        [ -n "$kp" ] || sleep 0.02
    done
    while [ -n "$kp" ] && kill -0 "$kp" 2>/dev/null && [ $((SECONDS - t0)) -lt 100 ] &&
        { [ "$(jcount "$own")" -lt "$thr" ] || [ "$(jcount "$D/journal.1.csv")" -lt 1 ]; }; do
        sleep 0.01
    done
    [ -n "$kp" ] && kill -0 "$kp" 2>/dev/null && [ "$(jcount "$own")" -ge "$thr" ] &&
        [ "$(jcount "$D/journal.1.csv")" -ge 1 ] && kill -KILL "$kp" || kp=
    atk=$(jcount "$own") # final once the rank is dead
    atall=$(jlines "$D")
    if [ -z "$kp" ]; then
        kill -KILL $(rank_pid "$mp" 0) $(rank_pid "$mp" 1) 2>/dev/null
        wait "$mp"
        rc=$?
        bad "$name: no kill: rank $rk had $atk of $thr cases (not found, or gone), mpirun" \
            "exit $rc after $((SECONDS - t0)) s (sweep ended or never started): $(cat "$D.err")"
        return
    fi
    wait "$mp"
    rc=$?
    after=$(jlines "$D")
    echo "mpi_sweep: $name: SIGKILL rank $rk (pid $kp) after $atk of its cases ($atall in all);" \
        "mpirun exit $rc; $after of $NK journalled"
    [ $rc -ne 0 ] && [ $rc -ne 124 ] && ok || bad "$name: mpirun after SIGKILL of rank $rk: exit $rc"
    grep -q "rank $rk .*exited on signal 9" "$D.err" && ok ||
        bad "$name: mpirun did not report rank $rk killed: $(cat "$D.err")"
    [ "$atk" -lt $(((NK + 1 - rk) / 2)) ] && [ "$after" -lt $NK ] && ok ||
        bad "$name: killed too late: rank $rk had $atk of its cases, $after of $NK journalled"
    [ ! -e "$D/sweep.csv" ] && ok || bad "$name: sweep.csv after a kill with $after of $NK cases"
    [ "$(ntmp "$D")" -eq 0 ] && ok || bad "$name: temporaries after the kill: $(find "$D" -name '*.tmp')"
    "${MPIRUN[@]}" -x OMP_NUM_THREADS=1 "${sweep[@]}" --resume --out "$D" >"$D.rout" 2>"$D.rerr"
    rc=$?
    [ $rc -eq 0 ] && ok || bad "$name: resume on 2 ranks: exit $rc: $(cat "$D.rerr")"
    cmp -s "$T/kref/sweep.csv" "$D/sweep.csv" && ok || bad "$name: resumed sweep.csv differs from serial"
    # the journalled cases are taken, not run again: K from the journal (less any torn line),
    # rank 0 runs its round-robin half of the others, and every case is in the journals once
    local torn want k r0
    torn=$(sed -n 's/^shimmy sweep: \([0-9]*\) torn or corrupt journal line.*/\1/p' "$D.rerr")
    want=$((after - ${torn:-0}))
    read -r k r0 < <(sed -n \
        's/^sweep: [0-9]* cases (\([0-9]*\) from the journal, \([0-9]*\) run on rank 0).*/\1 \2/p' \
        "$D.rout")
    [ "${k:-x}" = "$want" ] && [ "${r0:-x}" = "$(((NK - want + 1) / 2))" ] && ok ||
        bad "$name: resume took '${k:-}' cases from the journal and ran '${r0:-}' on rank 0;" \
            "want $want and $(((NK - want + 1) / 2)): $(cat "$D.rout")"
    [ "$(jlines "$D")" -eq $NK ] &&
        [ "$(cat "$D"/journal*.csv | grep -v '^#' | cut -d' ' -f2 | cut -d, -f1 | sort -u |
            wc -l)" -eq $NK ] && ok || bad "$name: each case journalled once: $(jlines "$D") lines"
    [ "$(ntmp "$D")" -eq 0 ] && ok || bad "$name: temporaries after resume: $(find "$D" -name '*.tmp')"
}
ktrial kill1_early 1 1
ktrial kill0_early 0 $((SHARE / 6))
ktrial kill1_mid 1 $((SHARE / 3))
ktrial kill0_mid 0 $((SHARE / 2))
ktrial kill1_late 1 $((2 * SHARE / 3))
ktrial kill0_late 0 $((5 * SHARE / 6))
echo "mpi_sweep: kill/resume: serial reference of $NK cases $ref_s s, 6 trials" \
    "$((SECONDS - kill_t0 - ref_s)) s"

# bad input under MPI: exit 2, one message
"${MPIRUN[@]}" "$BIN" sweep "$CFG" --vary contact.f1=0.3:0.9 --out "$T/bad" >/dev/null 2>"$T/err"
rc=$?
[ $rc -eq 2 ] && ok || bad "bad --vary under mpirun: exit $rc"
[ "$(grep -c 'start:stop:count' "$T/err")" -eq 1 ] && ok || bad "one error message: $(cat "$T/err")"

echo "mpi_sweep: $passes passed, $fails failed"
[ $fails -eq 0 ]
