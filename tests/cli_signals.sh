#!/bin/bash
# Signals while shimmy writes. SIGINT, SIGTERM and SIGHUP while gnuplot draws (simulate; the
# sweep's figure with SIGHUP, and with a second SIGINT or SIGTERM: the sweep stops gracefully on
# the first) or while AUTO runs
# (bifurcation): the process dies of the signal, its gnuplot or AUTO child with it, and no
# *.tmp nor AUTO directory is left. SIGKILL leaves them (and takes the children along, Linux's
# parent-death signal): the next run into the same place removes what dead runs left there
# under its own names, and nothing else (not a FINAL.PID.tmp whose PID is alive, not another
# pattern, not a kept AUTO directory).
# gnuplot is made slow to end (a wrapper first in PATH runs the real one with 'pause 60' after
# the script) and AUTO slow to start, so that the signal comes while they run, whatever the
# machine's load.
# usage: bash cli_signals.sh PATH_TO_shimmy SOURCE_DIR
set -u
set -m # background jobs keep SIGINT (a script's asynchronous commands would ignore it)
BIN=$1
SRC=$2
T=$(mktemp -d /tmp/cli_signals.XXXXXX)
started= # processes of ours to stop at the end, whatever happened
trap 'for p in $started; do kill -KILL $p 2>/dev/null; done; rm -rf "$T"' EXIT
export TMPDIR=$T/tmpdir
mkdir -p "$TMPDIR" "$T/bin"
fails=0
passes=0
ok() { passes=$((passes + 1)); }
bad() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
check() { if eval "$1"; then ok; else bad "$2"; fi; }

real_gnuplot=$(command -v gnuplot) || { echo "no gnuplot"; exit 1; }
echo 'pause 60' >"$T/pause.gp"
printf '#!/bin/sh\nexec %s - %s\n' "$real_gnuplot" "$T/pause.gp" >"$T/bin/gnuplot"
chmod +x "$T/bin/gnuplot"
SLOW=$T/bin:$PATH
# AUTO likewise slow to start (0.3 s waiting on a FIFO nobody writes, in the process that then
# becomes AUTO: no other child), so that a signal finds it running
AUTO=$(dirname "$BIN")/shimmy-auto
if [ -x "$AUTO" ]; then
    mkfifo "$T/fifo"
    printf '#!/bin/bash\nexec 3<>%s\nread -r -t 0.3 -u 3\nexec 3>&-\nexec %s "$@"\n' "$T/fifo" \
        "$AUTO" >"$T/bin/shimmy-auto"
    chmod +x "$T/bin/shimmy-auto"
    export SHIMMY_AUTO_PROGRAM=$T/bin/shimmy-auto
fi

# wait_for GLOB: the first path matching it, within 30 s
wait_for() {
    local i f
    for i in $(seq 1 3000); do
        for f in $1; do
            [ -e "$f" ] && { echo "$f"; return 0; }
        done
        sleep 0.01
    done
    return 1
}
# descendants PID: its children, theirs, ...
descendants() {
    local p
    for p in $(pgrep -P "$1"); do
        echo "$p"
        descendants "$p"
    done
}
# alive PIDS...: those still running (a zombie counts as gone)
alive() {
    local p out=
    for p in "$@"; do
        [ -e /proc/$p ] && [ "$(awk '{print $3}' /proc/$p/stat 2>/dev/null)" != Z ] && out="$out $p"
    done
    echo "$out"
}
signo() { kill -l "$1"; }
# children PID: its descendants once it has one (AUTO runs one after another), within 30 s
children() {
    local kids=
    for _ in $(seq 1 3000); do
        kids=$(descendants "$1" | tr '\n' ' ')
        [ -n "$kids" ] && break
        sleep 0.01
    done
    echo "$kids"
}

# signalled SIG GLOB DIR ARGS...: run shimmy ARGS (slow gnuplot) in the background, send SIG
# once GLOB matches, check the death by SIG, the children gone, no *.tmp in DIR
signalled() {
    local sig=$1 glob=$2 dir=$3 pid rc kids left
    shift 3
    PATH=$SLOW "$BIN" "$@" >/dev/null 2>"$T/err" &
    pid=$!
    started="$started $pid"
    if ! wait_for "$glob" >/dev/null; then
        bad "$1 ... SIG$sig: $glob never appeared: $(cat "$T/err")"
        kill -KILL $pid
        wait $pid 2>/dev/null
        return
    fi
    kids=$(children $pid)
    started="$started $kids"
    kill -"$sig" $pid
    if [ "${TWICE:-}" ]; then # the sweep stops on the first and dies of the second
        sleep 0.3
        kill -"$sig" $pid
    fi
    wait $pid 2>/dev/null
    rc=$?
    check '[ $rc -eq $((128 + $(signo "$sig"))) ]' \
        "$1 with SIG$sig: exit status $rc, expected $((128 + $(signo "$sig"))) (died of it)"
    check '[ -n "$kids" ] && [ -z "$(alive $kids)" ]' \
        "$1 with SIG$sig: its children ($kids) still running:$(alive $kids)"
    kill -KILL $kids 2>/dev/null # the old behaviour: let nothing write after the check
    sleep 0.1
    left=$(find "$dir" "$TMPDIR" -name '*.tmp' -o -name 'shimmy-auto-*' 2>/dev/null | head -5)
    check '[ -z "$left" ]' "$1 with SIG$sig: left behind: $left"
}

t0=$SECONDS
# ---- SIGINT, SIGTERM, SIGHUP while gnuplot draws the touchdown's figures ----------------------
for sig in INT TERM HUP; do
    signalled $sig "$T/sim_$sig/*.png.*.tmp" "$T/sim_$sig" simulate --set run.output_step=0.02 \
        --out "$T/sim_$sig"
done
# the sweep's figure: SIGHUP (SIGINT and SIGTERM the sweep takes itself: cases stop, journalled)
signalled HUP "$T/sweep_hup/sweep.png.*.tmp" "$T/sweep_hup" sweep "$SRC/examples/rg1.ini" \
    --vary run.speed=40,90 --set run.output_step=0.02 --jobs 1 --out "$T/sweep_hup"
# and the second SIGINT or SIGTERM, which kills the sweep, cleans up as well
for sig in INT TERM; do
    TWICE=1 signalled $sig "$T/sweep2_$sig/sweep.png.*.tmp" "$T/sweep2_$sig" sweep \
        "$SRC/examples/rg1.ini" --vary run.speed=40,90 --set run.output_step=0.02 --jobs 1 \
        --out "$T/sweep2_$sig"
done
# ---- SIGTERM and SIGINT while AUTO runs: its directory gone ----------------------------------
signalled TERM "$TMPDIR/shimmy-auto-*/eq" "$T/bif_term" bifurcation "$SRC/examples/nosegear.ini" \
    --param nosegear.speed=0.5:100 --out "$T/bif_term"
signalled INT "$TMPDIR/shimmy-auto-*/eq" "$T/bif_int" bifurcation "$SRC/examples/nosegear.ini" \
    --param nosegear.speed=0.5:100 --out "$T/bif_int"

# ---- SIGKILL: the temporaries stay; the next run removes them, and only them ------------------
sleep 300 &
live=$!
started="$started $live"
d=$T/killed
PATH=$SLOW "$BIN" simulate --set run.output_step=0.02 --out "$d" >/dev/null 2>"$T/err" &
pid=$!
started="$started $pid"
wait_for "$d/accelerations.png.*.tmp" >/dev/null || bad "SIGKILL: no temporary PNG appeared"
kids=$(children $pid)
started="$started $kids"
kill -KILL $pid
wait $pid 2>/dev/null
sleep 0.2
check '[ -n "$kids" ] && [ -z "$(alive $kids)" ]' "SIGKILL: gnuplot ($kids) outlived shimmy:$(alive $kids)"
kill -KILL $kids 2>/dev/null
check '[ -e "$d/touchdown.png.$pid.tmp" ] && [ -e "$d/accelerations.png.$pid.tmp" ]' \
    "SIGKILL: the killed run's temporaries are not there to test with: $(ls "$d")"
dead=99999999 # above any pid_max: no such process
gone="touchdown.png.$pid.tmp accelerations.png.$pid.tmp touchdown.png.$dead.tmp
      timeseries.csv.$pid.tmp summary.json.$dead.tmp"
kept="touchdown.png.$live.tmp touchdown.png.tmp touchdown.png.0$pid.tmp touchdown.png.${pid}x.tmp
      touchdown.png.$pid.tmp.old other.png.$pid.tmp xtouchdown.png.$pid.tmp touchdown.png.-$pid.tmp"
for f in $gone $kept; do echo x >>"$d/$f"; done
"$BIN" simulate --set run.output_step=0.02 --out "$d" >/dev/null 2>"$T/err"
rc=$?
check '[ $rc -eq 0 ]' "the run after SIGKILL: exit $rc: $(cat "$T/err")"
for f in $gone; do
    check '[ ! -e "$d/$f" ]' "the run after SIGKILL left the dead run's $f"
done
for f in $kept; do
    check '[ -e "$d/$f" ]' "the run after SIGKILL removed $f, which is not a dead run's"
done
for f in touchdown.png accelerations.png timeseries.csv summary.json; do
    check '[ -s "$d/$f" ]' "the run after SIGKILL: no $f"
done

# a killed sweep's figure: removed by the --resume that finishes it
d=$T/sweep_killed
PATH=$SLOW "$BIN" sweep "$SRC/examples/rg1.ini" --vary run.speed=40,90 --set run.output_step=0.02 \
    --jobs 1 --out "$d" >/dev/null 2>"$T/err" &
pid=$!
started="$started $pid"
wait_for "$d/sweep.png.*.tmp" >/dev/null || bad "sweep SIGKILL: no temporary PNG appeared"
kids=$(children $pid)
started="$started $kids"
kill -KILL $pid
wait $pid 2>/dev/null
kill -KILL $kids 2>/dev/null
sleep 0.2
check '[ -e "$d/sweep.png.$pid.tmp" ]' "sweep SIGKILL: no temporary left to test with: $(ls "$d")"
"$BIN" sweep "$SRC/examples/rg1.ini" --vary run.speed=40,90 --set run.output_step=0.02 \
    --jobs 1 --resume --out "$d" >/dev/null 2>"$T/err"
rc=$?
check '[ $rc -eq 0 ] && [ -s "$d/sweep.png" ]' "sweep --resume after SIGKILL: exit $rc: $(cat "$T/err")"
check '[ -z "$(find "$d" -name "*.tmp")" ]' "sweep --resume left: $(find "$d" -name '*.tmp')"

# a killed analysis's AUTO directory: removed by the next analysis, unlike the others'
NOSE="$SRC/examples/nosegear.ini --param nosegear.speed=0.5:100"
# shellcheck disable=SC2086 # NOSE is words
"$BIN" bifurcation $NOSE --out "$T/bif_killed" >/dev/null 2>"$T/err" &
pid=$!
started="$started $pid"
auto_dir=$(wait_for "$TMPDIR/shimmy-auto-*/eq") || bad "bifurcation SIGKILL: no AUTO directory appeared"
kids=$(children $pid)
started="$started $kids"
kill -KILL $pid
wait $pid 2>/dev/null
sleep 0.2
check '[ -n "$kids" ] && [ -z "$(alive $kids)" ]' "bifurcation SIGKILL: AUTO ($kids) outlived shimmy:$(alive $kids)"
kill -KILL $kids 2>/dev/null
auto_dir=$(dirname "${auto_dir:-x/x}")
check '[ -d "$auto_dir" ]' "bifurcation SIGKILL: its directory is not there to test with"
mkdir -p "$TMPDIR/shimmy-auto-$dead-Ab12Cd/run" "$TMPDIR/shimmy-auto-$live-Ab12Cd" \
    "$TMPDIR/shimmy-auto-Ab12Cd" "$TMPDIR/shimmy-auto-$dead-Ab12Cd.x"
echo x >"$TMPDIR/shimmy-auto-$dead-Ab12Cd/run/fort.7"
echo x >"$TMPDIR/shimmy-auto-$dead-Ab12Cd/fort.2"
# shellcheck disable=SC2086
"$BIN" bifurcation $NOSE --no-plot --out "$T/bif_after" >/dev/null 2>"$T/err"
rc=$?
check '[ $rc -eq 0 ]' "the analysis after SIGKILL: exit $rc: $(cat "$T/err")"
check '[ ! -e "$auto_dir" ] && [ ! -e "$TMPDIR/shimmy-auto-$dead-Ab12Cd" ]' \
    "the analysis after SIGKILL left dead runs' directories: $(ls "$TMPDIR")"
check '[ -d "$TMPDIR/shimmy-auto-$live-Ab12Cd" ] && [ -d "$TMPDIR/shimmy-auto-Ab12Cd" ] &&
       [ -d "$TMPDIR/shimmy-auto-$dead-Ab12Cd.x" ]' \
    "the analysis after SIGKILL removed directories not of dead runs: $(ls "$TMPDIR")"
kill $live 2>/dev/null
wait $live 2>/dev/null
echo "$((SECONDS - t0)) s"

echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
