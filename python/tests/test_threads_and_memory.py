"""Threads, the GIL and memory: runs in threads equal serial runs, long calls let Python run
meanwhile, repeated calls neither leak nor crash."""
import gc
import subprocess
import sys
import threading
import time
import tracemalloc
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import pyshimmy as ps


def test_threads_give_identical_results():
    overrides = [{"contact.f1": f, "run.t_end": 0.6} for f in (0.4, 0.5, 0.6, 0.7)] * 2
    serial = [ps.simulate(None, o) for o in overrides]
    with ThreadPoolExecutor(4) as pool:
        threaded = list(pool.map(lambda o: ps.simulate(None, o), overrides))
    for a, b in zip(serial, threaded):
        assert np.array_equal(a.data, b.data)
        keys = [k for k in ps.SUMMARY_KEYS if k != "wall_seconds"]
        assert np.array_equal([a.summary[k] for k in keys], [b.summary[k] for k in keys],
                              equal_nan=True)


def test_simulations_of_one_model_in_threads():
    model = ps.Model(run_t_end=0.5)
    want = ps.Simulation(model)
    want.advance(0.5)

    def run(_):
        s = ps.Simulation(model)
        s.advance(0.5)
        return s.state
    with ThreadPoolExecutor(3) as pool:
        for st in pool.map(run, range(6)):
            assert np.array_equal(st, want.state)


def count_for(seconds, stop=None):
    """Python loop iterations in `seconds` (or until stop is set)."""
    n, end = 0, time.perf_counter() + seconds
    while time.perf_counter() < end and not (stop and stop.is_set()):
        n += 1
    return n


def test_long_calls_release_the_gil():
    """While a touchdown runs in a thread, the main thread keeps running Python at nearly its
    own pace (a held GIL would stop it for the whole call)."""
    free = count_for(0.1) / 0.1
    done = threading.Event()
    t = threading.Thread(target=lambda: (ps.simulate(run_max_step=1e-5),
                                         done.set()))
    t0 = time.perf_counter()
    t.start()
    ticks = count_for(60.0, done)
    elapsed = time.perf_counter() - t0
    t.join()
    assert elapsed > 0.05, "the call is too short to tell"
    assert ticks / elapsed > 0.3 * free, "main thread at %.0f%% of its pace" % (
        100 * ticks / elapsed / free)


def test_friction_arrays_in_threads():
    spot = ps.Spot.from_config()
    v = np.random.default_rng(5).normal(size=(3, 20000))
    want = spot.resultants(*v).array
    with ThreadPoolExecutor(4) as pool:
        for got in pool.map(lambda _: spot.resultants(*v).array, range(8)):
            assert np.array_equal(got, want)


def rss_kib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4  # resident pages of 4 KiB


def test_no_leaks():
    spot = ps.Spot.from_config()
    v = np.linspace(-1, 1, 1000)

    def once():
        ps.simulate(run_t_end=0.5).data.sum()   # 1001 rows: 176 kB a call in C
        s = ps.Simulation(run_t_end=0.05)
        s.advance(0.05, sample_step=1e-3)
        s.restore(s.save())
        ps.Spot(a=0.1, b=0.05, f1=0.5).resultants(v, v, v, method="table")
        spot.resultants(v, 0.2, 3.0)
        ps.stability(speed=(1, 50, 20))
        try:
            ps.Config().update({"contact.f1": "bad"})
        except ps.ConfigError:
            pass
    for _ in range(30):      # warm up: caches, allocator pools
        once()
    gc.collect()
    tracemalloc.start()
    r0, m0 = rss_kib(), tracemalloc.take_snapshot()
    for _ in range(300):
        once()
    gc.collect()
    m1, r1 = tracemalloc.take_snapshot(), rss_kib()
    tracemalloc.stop()
    grown = sum(s.size_diff for s in m1.compare_to(m0, "filename"))
    assert grown < 200_000, "Python objects grew by %d bytes over 300 rounds" % grown
    # each round allocates some 0.8 MB in C (a friction table of 218 kB for each model and
    # spot, the rows of 176 kB, simulations): a leak of any of them (over 50 MB) would show
    assert r1 - r0 < 8_000, "resident size grew by %d KiB over 300 rounds" % (r1 - r0)


BAD_CALLS = [
    "ps.Spot(a=float('nan'), b=0.1, f1=0.5)",
    "ps.Spot.from_config().resultants(np.full(5, np.nan), 0, 0)",
    "ps.simulate(run_t_end=-1)",
    "ps.simulate(contact_f1=1e300)",
    "ps.Simulation().reset_state(0.0, [np.nan] * 8)",
    "ps.Simulation().advance(np.nan)",
    "ps.Simulation().restore(b'\\0' * 10000)",
    "ps.stability(speed=(1, 2, 10**9))",
    "ps.sweep(None, {'contact.f1': '0:1:100000000'})",
    "ps.Config.from_string('[contact]\\n' + 'x' * 100000)",
]


@pytest.mark.parametrize("call", BAD_CALLS)
def test_bad_calls_raise_not_crash(call):
    """Each in its own interpreter: an exception, never a signal or a hang."""
    code = ("import numpy as np, pyshimmy as ps\ntry:\n    %s\nexcept (ps.ShimmyError, ValueError)"
            " as e:\n    print('raised', type(e).__name__, e)\nelse:\n    print('accepted')" % call)
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith("raised"), p.stdout


@pytest.mark.parametrize("call", ["ps.simulate(run_t_end=100.0, run_max_step=1e-5)",
                                  "ps.sweep(None, {'contact.f1': '0.3:0.9:400'}, jobs=1, "
                                  "progress=False)"])
def test_ctrl_c_stops_a_long_call(call):
    code = ("import signal, sys, time, pyshimmy as ps\nprint('go', flush=True)\n"
            "t = time.perf_counter()\ntry:\n    %s\nexcept KeyboardInterrupt:\n"
            "    print('interrupted after %%.2f s' %% (time.perf_counter() - t))\n"
            "    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler\n"
            "    # the signal was seen: the next calls run whole\n"
            "    assert ps.Simulation().advance(0.01, sample_step=1e-3).shape == (10, 25)\n"
            "    assert ps.simulate(run_t_end=0.01).data.shape == (21, 25)\n"
            "    sys.exit(3)\n" % call)
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline() == "go\n"
    time.sleep(1.0)
    p.send_signal(2)
    out, _ = p.communicate(timeout=60)
    assert p.returncode == 3 and out.startswith("interrupted"), out
