"""pyshimmy's array call against the C loop: RG-1's friction resultants on the same random
kinematics, with the same libshimmy, in the same run (markdown table on stdout).

usage: .venv/bin/python bench/bench_python.py [FRICTION_LOOP]   (default build-python/friction_loop)

n = 10^6 unit directions in (v1, v2, a omega) space (fixed seed), at a few speeds; exact on
the first 2*10^4 only. The C loop (bench/friction_loop.c) times a plain loop of
shimmy_friction_eval and one shimmy_friction_eval_array call, best of 7; Python times
Spot.resultants(v1, v2, omega, method=...) best of 7 (its output array allocated by each
call, as a user gets it). Python's resultants must equal the C loop's to the bit. Then the
cost of a call on 100 rows, for the overhead of a call. One thread.
Goal (table): >= 10^7 evaluations/s, and <= 1.5 times the C loop's cost per evaluation.
"""
import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ[_v] = "1"  # one thread, here and in friction_loop

import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

import pyshimmy  # noqa: E402

SEED = 20261215
N = 10**6
N_EXACT = 2 * 10**4
REPEATS = 7
N_SMALL, CALLS_SMALL = 100, 2000
SPEEDS = (1.0, 1.0, 1e-3, 0.1, 10.0)  # m/s: mostly unit vectors, some scaled
GOAL_RATE, GOAL_RATIO = 1e7, 1.5


def machine():
    model = "?"
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    return "machine: %d cores (nproc), %s" % (len(os.sched_getaffinity(0)), model)


def kinematics(a, n, rng):
    d = rng.standard_normal((n, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    d *= rng.choice(SPEEDS, n)[:, None]
    return np.ascontiguousarray(d[:, 0]), np.ascontiguousarray(d[:, 1]), d[:, 2] / a


def libshimmy_of(pid_maps="/proc/self/maps"):
    with open(pid_maps) as f:
        for line in f:
            if "libshimmy.so" in line:
                return os.path.realpath(line.split()[-1])
    return None


def run_c(loop, rows, method, repeats, tmp):
    """friction_loop on rows (n, 3): its key=value line as a dict, and its resultants (n, 5)."""
    src, out = os.path.join(tmp, "rows.bin"), os.path.join(tmp, "out.bin")
    rows.astype("<f8").tofile(src)
    p = subprocess.run([loop, src, method, str(repeats), out], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("bench_python: friction_loop %s failed (%d): %s" % (method, p.returncode,
                                                                    p.stderr.strip()))
    res = dict(kv.split("=", 1) for kv in p.stdout.split())
    return res, np.fromfile(out, dtype="<f8").reshape(-1, 5)


def best_time(f, repeats):
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t0)
    return best


def same_bits(x, y):
    return x.shape == y.shape and np.array_equal(x.view(np.uint64), y.view(np.uint64))


def main():
    loop = sys.argv[1] if len(sys.argv) > 1 else "build-python/friction_loop"
    if not os.access(loop, os.X_OK):
        sys.exit("bench_python: %s: no such program (cmake --build build-python --target "
                 "friction_loop)" % loop)
    print(machine())
    spot = pyshimmy.Spot.from_config()
    v1, v2, omega = kinematics(spot.a, N, np.random.default_rng(SEED))
    rows = np.column_stack((v1, v2, omega))
    spot.resultants(v1[:1], v2[:1], omega[:1], "table")  # loads the library
    ldd = subprocess.run(["ldd", loop], capture_output=True, text=True).stdout
    c_lib = next((os.path.realpath(x.split("=>")[1].split()[0]) for x in ldd.splitlines()
                  if "libshimmy.so" in x and "=>" in x), None)
    py_lib = libshimmy_of()
    with open(c_lib, "rb") as f1, open(py_lib, "rb") as f2:
        same_lib = f1.read() == f2.read()
    print("libshimmy: C %s, Python %s (%s)" % (c_lib, py_lib,
                                               "same bytes" if same_lib else "DIFFERENT files"))
    print("spot: RG-1 at nominal load, %r" % (spot,))
    print()
    print("Friction resultants of %d random kinematics (exact: the first %d), one thread, "
          "best of %d; Python = Spot.resultants(v1, v2, omega, method)" % (N, N_EXACT, REPEATS))
    print()
    print("| method | C loop ns/eval | C array call ns/eval | Python ns/eval | Python evals/s "
          "| Python / C loop |")
    print("|---|---|---|---|---|---|")
    ok, goals, reused = True, {}, []
    with tempfile.TemporaryDirectory(prefix="bench_python.") as tmp:
        for method in ("table", "pade", "ellipsoid", "exact"):
            n = N_EXACT if method == "exact" else N
            a, b, c = v1[:n], v2[:n], omega[:n]
            res, c_out = run_c(loop, rows[:n], method, REPEATS, tmp)
            spot.law(method)  # prepared outside the timing, as the C loop's
            r = spot.resultants(a, b, c, method)
            if not same_bits(r.array, c_out):
                print("bench_python: %s: Python's resultants differ from the C loop's" % method,
                      file=sys.stderr)
                ok = False
            t = best_time(lambda: spot.resultants(a, b, c, method), REPEATS)
            py_ns, loop_ns = 1e9 * t / n, float(res["loop_ns"])
            print("| %s | %.1f | %.1f | %.1f | %.3g | %.2f |"
                  % (method, loop_ns, float(res["array_ns"]), py_ns, 1e9 / py_ns,
                     py_ns / loop_ns))
            goals[method] = (1e9 / py_ns, py_ns / loop_ns)
            out = np.empty((n, 5))
            spot.resultants(a, b, c, method, out=out)
            t_out = best_time(lambda: spot.resultants(a, b, c, method, out=out), REPEATS)
            reused.append("%s %.1f" % (method, 1e9 * t_out / n))
            if method == "table":
                goals["table out"] = (n / t_out, 1e9 * t_out / n / loop_ns)
            ok = ok and same_bits(out, c_out)

        print()
        print("Spot.resultants(..., out=buf) into an output array made once, ns/eval: %s. "
              "The rest of the Python figure above is the fresh (n, 5) array each call "
              "returns." % ", ".join(reused))

        # the cost of a call: 100 rows, each call timed alone, best of many
        n = N_SMALL
        a, b, c = v1[:n], v2[:n], omega[:n]
        res, _ = run_c(loop, rows[:n], "table", CALLS_SMALL, tmp)
        t = best_time(lambda: spot.resultants(a, b, c, "table"), CALLS_SMALL)
        c_us = float(res["array_ns"]) * n * 1e-3
        print()
        print("Small arrays, table, %d rows a call, best of %d calls: C array call %.2f us, "
              "Python %.2f us a call (%.1f us of it the Python side)"
              % (n, CALLS_SMALL, c_us, 1e6 * t, 1e6 * t - c_us))
    for what in ("table", "table out"):
        rate, ratio = goals[what]
        print("%s: Python %.3g evaluations/s (goal >= %.0e): %s; Python / C loop %.2f "
              "(goal <= %.1f): %s" % ("table, a new array" if what == "table" else
                                      "table, out=", rate, GOAL_RATE,
                                      "met" if rate >= GOAL_RATE else "NOT met", ratio,
                                      GOAL_RATIO, "met" if ratio <= GOAL_RATIO else "NOT met"))
    print("Python's resultants equal the C loop's to the bit: %s" % ("yes" if ok else "NO"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
