#!/bin/bash
# Outputs on a full disk: each command that writes files (simulate, contact --curves, sweep,
# stability, bifurcation, a landing, fmu) run with the file size limited (ulimit -f, SIGXFSZ
# ignored so that a write past it fails with EFBIG, for shimmy and for its gnuplot child) at
# limits that cut each of its files in turn, and on a small tmpfs (unshare -rm, where allowed)
# full at points that cut each file in the order they are written. The promise: exit 0 with
# every output whole, or exit 1 with a message on stderr; a file under its final name is the
# unconstrained reference run's, byte for byte (gnuplot's PNGs are deterministic here; JSON
# less its *_seconds timings; the sweep's journal, append-only by design, a prefix of the
# reference's lines but for its timings); never a *.tmp left behind. And durable: in the
# reference runs (strace, where allowed) each renamed file synced before, its directory after.
# usage: bash cli_outputs.sh PATH_TO_shimmy SOURCE_DIR
set -u
BIN=$1
SRC=$2
T=$(mktemp -d /tmp/cli_outputs.XXXXXX)
trap 'rm -rf "$T"' EXIT
export TMPDIR=$T/tmpdir # AUTO's private directories: outside any limit's tmpfs
mkdir -p "$TMPDIR"
fails=0
passes=0
ok() { passes=$((passes + 1)); }
bad() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

cat >"$T/oracle.py" <<'EOF'
"""plan T NAME...: per command the ulimit -f values (KiB) that cut each of its files and the
tmpfs sizes (bytes) full in each file in the order written; check T NAME...: the promise kept
by every run, or what broke it; durable T NAME...: in the reference runs' traces, each file
renamed was synced before and its directory after."""
import json, os, re, sys

def files(d):
    out = {}
    for root, _, names in os.walk(d):
        for n in names:
            p = os.path.join(root, n)
            out[os.path.relpath(p, d)] = p
    return out

def ordinary(rel):  # compared byte for byte; the journal and the lock are the sweep's own
    base = os.path.basename(rel)
    return not (base.startswith("journal") or base == ".sweep.lock")

def timings_dropped(x):
    if isinstance(x, dict):
        return {k: timings_dropped(v) for k, v in x.items() if not re.search(r"(^|_)seconds$", k)}
    if isinstance(x, list):
        return [timings_dropped(v) for v in x]
    return x

def same(a, b):
    da, db = open(a, "rb").read(), open(b, "rb").read()
    if da == db:
        return True
    if a.endswith(".json"):
        try:
            return timings_dropped(json.loads(da)) == timings_dropped(json.loads(db))
        except ValueError:
            return False
    return False

def journal_ok(run, ref):  # whole lines of the reference (timing and checksum aside), in order
    strip = lambda l: l.rsplit(",", 2)[0].split(" ", 1)[-1] if not l.startswith("#") else l
    a = open(run).read().split("\n")
    b = [strip(l) for l in open(ref).read().split("\n")]
    whole = a[:-1] if a and a[-1] != "" else a  # a torn last line is the journal's way
    return all(strip(l) in b for l in whole if l)

def whole(p):  # a file that is complete in itself (the analysis may differ from the reference)
    data = open(p, "rb").read()
    if p.endswith(".json"):
        try:
            json.loads(data)
            return True
        except ValueError:
            return False
    if p.endswith(".csv"):
        return data.endswith(b"\n")
    if p.endswith(".png"):
        return data[:8] == b"\x89PNG\r\n\x1a\n" and data[-12:] == b"\0\0\0\0IEND\xaeB`\x82"
    return False

def plan(ref):
    order = sorted(files(ref).items(), key=lambda kv: os.stat(kv[1]).st_mtime_ns)
    # a limit just under each file larger than every one written before it (a smaller one
    # cannot be cut alone), 1 KiB, and one above them all
    lim, most = {1}, 0
    for k, p in order:
        n = os.path.getsize(p)
        if ordinary(k) and n > most:
            lim.add(max(1, (n - 1) // 1024))
            most = n
    lim.add((most + 1023) // 1024)
    used, fill = 0, set()
    for k, p in order:  # the journal takes room too, but is not cut on purpose
        n = (os.path.getsize(p) + 4095) // 4096 * 4096
        if n and ordinary(k):
            fill.add(max(4096, (used + n // 2) // 4096 * 4096))
        used += n
    fill.add(used + 256 * 1024)
    return sorted(lim), sorted(fill)

def check(run, ref, rc, err, only_whole):
    reff = {k: v for k, v in files(ref).items() if ordinary(k)}
    problems = []
    runf = files(run)
    left = [k for k in runf if k.endswith(".tmp")]
    if left:
        problems.append("temporaries left: %s" % left)
    for k, p in runf.items():
        if k.endswith(".tmp"):
            continue
        if not ordinary(k):
            r = os.path.join(ref, k)
            if k.startswith("journal") and os.path.exists(r) and not journal_ok(p, r):
                problems.append("%s: lines not the reference's" % k)
        elif k not in reff:
            problems.append("%s: not in the reference run" % k)
        elif not (whole(p) if only_whole else same(p, reff[k])):
            problems.append("%s: partial or different (%d bytes, reference %d)"
                            % (k, os.path.getsize(p), os.path.getsize(reff[k])))
    if rc == 0 and not only_whole:
        missing = [k for k in reff if k not in runf]
        if missing:
            problems.append("exit 0 without %s" % missing)
    elif rc == 1:
        if not open(err).read().strip():
            problems.append("exit 1 without a message")
    elif rc != 0:
        problems.append("exit status %d (expected 0 or 1)" % rc)
    return problems

def durable(trace):  # every rename: its file synced before, its directory after (strace -f)
    fds, synced, problems, pending, waiting = {}, set(), [], {}, {}
    for line in open(trace):
        tid, _, call = line.strip().partition(" ")
        call = call.strip()
        if call.endswith("<unfinished ...>"):
            pending[tid] = call[: -len("<unfinished ...>")]
            continue
        m = re.match(r"<\.\.\. \w+ resumed>(.*)", call)
        if m:
            call = pending.pop(tid, "") + m.group(1)
        m = re.match(r'open(?:at)?\((?:AT_FDCWD, )?"([^"]*)".*\)\s*=\s*(\d+)$', call)
        if m:
            fds[(tid, m.group(2))] = os.path.normpath(m.group(1))
            continue
        m = re.match(r"f(?:data)?sync\((\d+)\)\s*=\s*0", call)
        if m and (tid, m.group(1)) in fds:
            path = fds[(tid, m.group(1))]
            synced.add(path)
            waiting.pop(path, None)  # a directory synced after its renames
            continue
        m = re.match(r'rename(?:at2?)?\((?:AT_FDCWD, )?"([^"]*)", (?:AT_FDCWD, )?"([^"]*)".*\)\s*=\s*0', call)
        if m:
            tmp, final = os.path.normpath(m.group(1)), os.path.normpath(m.group(2))
            if tmp not in synced:
                problems.append("%s renamed onto %s unsynced" % (tmp, final))
            waiting.setdefault(os.path.dirname(final) or ".", []).append(final)
    for d, finals in waiting.items():
        problems += ["%s: its directory %s not synced after the rename" % (f, d) for f in finals]
    return problems

if sys.argv[1] == "durable":  # durable T NAME...: the reference runs' traces
    passed = failed = 0
    for name in sys.argv[3:]:
        problems = durable(os.path.join(sys.argv[2], name, "ref.trace"))
        if problems:
            failed += 1
            print("FAIL: %s: %s" % (name, "; ".join(problems[:4])), file=sys.stderr)
        else:
            passed += 1
    print(passed, failed)
elif sys.argv[1] == "plan":  # plan T NAME...: "NAME LIMITS... / SIZES..." per command
    for name in sys.argv[3:]:
        lim, fill = plan(os.path.join(sys.argv[2], name, "ref"))
        print(name, " ".join(map(str, lim)), "/", " ".join(map(str, fill)))
else:  # check T NAME...: every run of every command; "P F" on the last line
    passed = failed = 0
    for name in sys.argv[3:]:
        base = os.path.join(sys.argv[2], name)
        for label in sorted(os.listdir(base)):
            run = os.path.join(base, label)
            if label == "ref" or not os.path.isdir(run) or not os.path.exists(run + ".rc"):
                continue
            rc = int(open(run + ".rc").read().strip() or 99)
            only_whole = os.path.exists(os.path.join(base, "whole")) and label.startswith("f")
            problems = check(run, os.path.join(base, "ref"), rc, run + ".err", only_whole)
            if problems:
                failed += 1
                print("FAIL: %s (%s): %s; stderr: %s" % (name, label, "; ".join(problems),
                      open(run + ".err").read()[:300]), file=sys.stderr)
            else:
                passed += 1
    print(passed, failed)
EOF

# run_ref NAME ARGS...: the unconstrained reference, in $T/NAME/ref (the command writes to out)
run_ref() {
    local name=$1
    shift
    mkdir -p "$T/$name/ref/out"
    (cd "$T/$name/ref" && $TRACE "$T/$name/ref.trace" "$BIN" "$@") >/dev/null 2>"$T/$name/ref.err"
    local rc=$?
    if [ $rc -ne 0 ]; then
        bad "$name reference run: exit $rc: $(cat "$T/$name/ref.err")"
        return 1
    fi
    names="$names $name"
    ok
}

# limited NAME K ARGS...: the command with files of at most K KiB, in $T/NAME/fK
limited() {
    local name=$1 k=$2 d=$T/$1/f$2
    shift 2
    mkdir -p "$d/out"
    (cd "$d" && trap '' XFSZ && ulimit -f "$k" && exec "$BIN" "$@") >/dev/null 2>"$d.err"
    echo $? >"$d.rc"
    echo "  $name: ulimit -f $k: exit $(cat "$d.rc") $(head -1 "$d.err")"
}

# on_tmpfs NAME SIZE ARGS...: the command on a tmpfs of SIZE bytes, copied out to $T/NAME/tSIZE
TMPFS=0
if unshare -rm sh -c 'mount -t tmpfs -o size=64k tmpfs "$1"' sh "$T" 2>"$T/unshare.err"; then
    TMPFS=1
else
    echo "SKIP: the tmpfs variant (unshare -rm and mount -t tmpfs refused: $(head -1 "$T/unshare.err"))"
fi
on_tmpfs() {
    local name=$1 size=$2 d=$T/$1/t$2
    shift 2
    mkdir -p "$d" "$T/$name/mnt$size"
    # inside the namespace: mount, run, keep the exit status, copy what is there out
    unshare -rm sh -c 'mnt=$1 dest=$2 size=$3; shift 3
        mount -t tmpfs -o size=$size tmpfs "$mnt" || exit 99
        cd "$mnt" && mkdir out && "$@"
        echo $? >"$dest.rc"; cp -a "$mnt/." "$dest/"' \
        sh "$T/$name/mnt$size" "$d" "$size" "$BIN" "$@" >/dev/null 2>"$d.err"
    [ -s "$d.rc" ] || echo 99 >"$d.rc"
    echo "  $name: tmpfs $size bytes: exit $(cat "$d.rc") $(head -1 "$d.err")"
}

# the reference runs traced where strace may (their renames checked for syncs before, after)
TRACE=
if strace -f -qq -o /dev/null true 2>/dev/null; then
    # (LeakSanitizer cannot run under ptrace: off in these runs of a sanitized build only)
    TRACE="env ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 strace -f -qq -e"
    TRACE="$TRACE trace=open,openat,fsync,fdatasync,rename,renameat,renameat2 -o"
else
    echo "SKIP: the durability check (strace cannot trace here)"
fi
start=$SECONDS
printf '[normal_form]\nmu = -1\n' >"$T/normal_form.ini"
names=
declare -A args
args[simulate]="simulate --set run.output_step=0.02 --out out"
args[landing]="simulate $SRC/examples/rg1_landing.ini --set run.t_end=0.6 --set run.output_step=0.005 --out out"
args[contact]="contact $SRC/examples/rg1.ini --curves out"
args[sweep]="sweep $SRC/examples/rg1.ini --vary run.speed=40,90 --set run.output_step=0.02 --jobs 1 --out out"
args[stability]="stability --speed 1:100:100 --out out"
# the Hopf normal form: quick; its files are those of any analysis
args[bifurcation]="bifurcation $T/normal_form.ini --param normal_form.mu=-1:1 --out out"
args[fmu]="fmu $SRC/examples/rg1.ini --out out/gear.fmu"
order="simulate landing contact sweep stability bifurcation fmu"
for name in $order; do
    # shellcheck disable=SC2086 # the arguments are words (no blanks in the paths)
    run_ref "$name" ${args[$name]}
done
# AUTO's files (in TMPDIR) are limited by ulimit -f as well: that analysis ends early, so its
# files differ from the reference's; whole they must be
mkdir -p "$T/bifurcation" && touch "$T/bifurcation/whole"
# shellcheck disable=SC2086
python3 "$T/oracle.py" plan "$T" $names >"$T/plan" || bad "the plan: $(cat "$T/plan")"
while read -r name rest; do
    for k in ${rest%%/*}; do
        # shellcheck disable=SC2086
        limited "$name" "$k" ${args[$name]}
    done
    [ $TMPFS -eq 1 ] || continue
    for size in ${rest#*/}; do
        # shellcheck disable=SC2086
        on_tmpfs "$name" "$size" ${args[$name]}
    done
done <"$T/plan"
# shellcheck disable=SC2086
read -r p f < <(python3 "$T/oracle.py" check "$T" $names | tail -1)
passes=$((passes + ${p:-0}))
fails=$((fails + ${f:-1}))
if [ -n "$TRACE" ]; then
    # shellcheck disable=SC2086
    read -r p f < <(python3 "$T/oracle.py" durable "$T" $names | tail -1)
    passes=$((passes + ${p:-0}))
    fails=$((fails + ${f:-1}))
fi
left=$(find "$TMPDIR" -mindepth 1 -maxdepth 1 | head -3)
[ -z "$left" ] && ok || bad "AUTO's directories left in TMPDIR: $left"
echo "$((SECONDS - start)) s"

echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
