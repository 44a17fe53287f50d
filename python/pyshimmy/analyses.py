"""pyshimmy.sweep and pyshimmy.stability: the parameter studies and the classical shimmy
analysis of `shimmy sweep` and `shimmy stability`, with their semantics and files."""
import csv
import os
import sys
import tempfile

import numpy as np

from ._core import check, ffi, interruptible, lib, new_error
from .simulation import as_config

__all__ = ["sweep", "SweepResult", "stability", "eigenvalues", "StabilityResult",
           "StabilityMap", "MODES"]

MODES = ("x", "y", "gamma", "tyre")


def _spec(key, values):
    """"section.key=SPEC" from a name and a SPEC text or a list of values."""
    from .config import format_value, resolve_key
    if isinstance(values, str):
        return "%s=%s" % (resolve_key(key), values)
    return "%s=%s" % (resolve_key(key), ",".join(format_value(v) for v in values))


def _specs(vary):
    if isinstance(vary, str):
        return [vary]
    if isinstance(vary, dict):
        return [_spec(k, v) for k, v in vary.items()]
    return list(vary)


class SweepResult:
    """A finished sweep: `table` ({column: array} of sweep.csv, in case order: "case", a
    column per varied key, the summary values, "status"), `report` (cases, journalled_before,
    run, failed, dropped_lines) and `directory` (None when it was a temporary one)."""

    def __init__(self, table, report, directory):
        self.table, self.report, self.directory = table, report, directory

    def __getitem__(self, column):
        return self.table[column]

    def __len__(self):
        return len(self.table["case"])

    def to_pandas(self):
        """sweep.csv as a pandas DataFrame."""
        import pandas
        return pandas.DataFrame(self.table)

    def __repr__(self):
        return "SweepResult(%d cases, %d failed)" % (self.report["cases"], self.report["failed"])


def _read_sweep_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    table = {}
    for j, name in enumerate(header):
        col = [r[j] for r in body]
        if name == "status":
            table[name] = np.array(col, dtype=object)
        elif name == "case":
            table[name] = np.array([int(v) for v in col], dtype=np.int64)
        elif name in ("rhs_evaluations", "steps", "jacobian_evaluations", "friction_evaluations"):
            values = np.array([float(v) for v in col])  # nan for a failed case
            table[name] = values.astype(np.int64) if np.all(np.isfinite(values)) else values
        else:
            try:
                table[name] = np.array([float(v) for v in col])
            except ValueError:  # a varied key of names ("hertz,uniform")
                table[name] = np.array(col, dtype=object)
    return table


class _Progress:
    """A progress line on a terminal (stderr), like the CLI's; quiet otherwise."""

    def __init__(self, enabled):
        self.enabled = enabled and sys.stderr.isatty()

    def update(self, done, total):
        if self.enabled:
            sys.stderr.write("\rsweep: %d/%d cases" % (done, total))
            sys.stderr.flush()

    def end(self):
        if self.enabled:
            sys.stderr.write("\n")


@ffi.def_extern()
def pyshimmy_sweep_progress(user, done, total, done_at_start):
    ffi.from_handle(user).update(done, total)


def sweep(config=None, vary=None, out=None, *, overrides=None, jobs=0, resume=False,
          plots=False, progress=True):
    """A parameter study over touchdowns, `shimmy sweep`: the product of the varied keys'
    values, run in parallel (jobs OpenMP threads; 0: all cores), each case journalled in
    `out` as it ends so that resume=True finishes an interrupted sweep (the CLI and Python
    resume each other's). vary: {"contact.f1": "0.3:0.9:7", "run.speed": [50, 70]} or
    ["contact.f1=0.3:0.9:7", ...]. out=None: a temporary directory, removed after.
    Returns a SweepResult; Ctrl-C stops it (finished cases stay journalled)."""
    if not vary:
        raise TypeError("sweep: vary is missing: expected {\"section.key\": SPEC, ...}")
    cfg = as_config(config, overrides)
    cfg.require("contact", "gear", "run")
    err = new_error()
    handle = ffi.new("shimmy_sweep **")
    check(lib.shimmy_sweep_create(cfg._cfg, cfg.identity(), handle, err), err)
    sw = ffi.gc(handle[0], lib.shimmy_sweep_free)
    for spec in _specs(vary):
        check(lib.shimmy_sweep_vary(sw, spec.encode(), err), err)
    tmp = tempfile.TemporaryDirectory(prefix="pyshimmy-sweep-") if out is None else None
    directory = tmp.name if tmp else os.fspath(out)
    try:
        d = os.fsencode(directory)
        check(lib.shimmy_mkdir_p(d, err), err)
        opts = ffi.new("shimmy_sweep_options *")
        opts.jobs, opts.resume, opts.plots = int(jobs), int(bool(resume)), int(bool(plots))
        bar = _Progress(progress)
        handle = ffi.new_handle(bar)  # alive until the sweep returns
        if bar.enabled:
            opts.progress, opts.progress_user = lib.pyshimmy_sweep_progress, handle
        rep = ffi.new("shimmy_sweep_report *")
        try:
            with interruptible() as polling:
                if polling:
                    opts.should_stop = ffi.addressof(lib, "pyshimmy_should_stop")
                status = lib.shimmy_sweep_run(sw, d, opts, rep, err)
        finally:
            bar.end()
        check(status, err)
        report = {k: int(getattr(rep, k)) for k, _ in ffi.typeof("shimmy_sweep_report").fields}
        table = _read_sweep_csv(os.path.join(directory, "sweep.csv"))
    finally:
        if tmp:
            tmp.cleanup()
    return SweepResult(table, report, None if tmp else directory)


class StabilityResult:
    """The classical analysis over speeds (docs/stability.md): `speeds` (n,), per speed and
    tracked branch `re`, `im` (1/s), `frequency_hz`, `damping_ratio`, `mode` (index into
    MODES), each (n, nstates); `critical`: the crossings of the imaginary axis as dicts
    (speed, frequency_hz, destabilising, mode); `stable`, `max_real_part`, `speed_of_max`."""

    def __init__(self, res):
        n, m = res.nspeeds, res.nstates
        self.speeds = np.frombuffer(ffi.buffer(res.speeds, n * 8), dtype=np.float64).copy()
        eig = [res.eigen[i] for i in range(n * m)]
        self.re = np.array([e.re for e in eig]).reshape(n, m)
        self.im = np.array([e.im for e in eig]).reshape(n, m)
        self.frequency_hz = np.array([e.frequency_hz for e in eig]).reshape(n, m)
        self.damping_ratio = np.array([e.damping_ratio for e in eig]).reshape(n, m)
        self.mode = np.array([e.mode for e in eig], dtype=np.int64).reshape(n, m)
        self.critical = [{"speed": c.speed, "frequency_hz": c.frequency_hz,
                          "destabilising": bool(c.destabilising), "mode": MODES[c.mode]}
                         for c in (res.critical[k] for k in range(res.ncritical))]
        self.stable = bool(res.stable)
        self.max_real_part, self.speed_of_max = res.max_real_part, res.speed_of_max

    def __repr__(self):
        return "StabilityResult(%s, %d speeds, %d critical)" % (
            "stable" if self.stable else "unstable", len(self.speeds), len(self.critical))


class StabilityMap:
    """The analysis repeated for each value of one key: `key`, `values`, `results` (a
    StabilityResult per value)."""

    def __init__(self, m):
        self.key = ffi.string(m.key).decode()
        self.values = np.array([m.values[i] for i in range(m.nvalues)])
        self.results = [StabilityResult(m.res[i]) for i in range(m.nvalues)]

    def __repr__(self):
        return "StabilityMap(%r, %d values)" % (self.key, len(self.values))


def _speed_range(cfg, speed):
    if speed is None:
        return cfg["tyre.speed_min"], cfg["tyre.speed_max"], cfg["tyre.speed_count"]
    if isinstance(speed, str):  # read as the CLI's --speed: the library's value-spec parser
        values = ffi.new("shimmy_values *")
        ok = lib.shimmy_values_parse(speed.encode(), values, ffi.NULL) == lib.SHIMMY_OK and \
            values.range
        parsed = (values.start, values.stop, values.count)
        lib.shimmy_values_free(values)
        if not ok:
            raise ValueError("speed %r: expected START:STOP:COUNT" % speed)
        speed = parsed
    v0, v1, n = speed
    if not (0 < float(v0) < float(v1)) or int(n) < 2 or int(n) != n:
        raise ValueError("speed %r: expected 0 < START < STOP and COUNT >= 2 (the CLI's "
                         "--speed START:STOP:COUNT)" % (speed,))
    return float(v0), float(v1), int(n)


def stability(config=None, speed=None, map=None, out=None, *, overrides=None, plots=True):
    """`shimmy stability`: the gear linearised about steady rolling with the classical tyre
    of [tyre], its eigenvalues over speed = (start, stop, count) or "A:B:N" (default: the
    [tyre] speed range) and the critical speeds; map="section.key=SPEC" (or (key, values))
    repeats it for each value of a key. out: write the CLI's files there (eigenvalues.csv,
    stability.json, the map's CSVs and, with plots, root_locus.png, stability_map.png).
    Returns a StabilityResult, with `.map` a StabilityMap or None."""
    cfg = as_config(config, overrides)
    cfg.require("gear", "tyre")
    err = new_error()
    check(lib.shimmy_stability_check(cfg._cfg, err), err)
    v0, v1, n = _speed_range(cfg, speed)
    res = ffi.new("shimmy_stability *")
    check(lib.shimmy_stability_analyse(cfg._cfg, v0, v1, n, res, err), err)
    m = ffi.new("shimmy_stability_map *")
    try:
        if map is not None:
            spec = map if isinstance(map, str) else _spec(*map)
            with interruptible() as polling:
                prog = ffi.addressof(lib, "pyshimmy_map_progress_stop") if polling else ffi.NULL
                status = lib.shimmy_stability_map_compute(cfg._cfg, spec.encode(), v0, v1, n, prog,
                                                          ffi.NULL, m, err)
            check(status, err)
        if out is not None:
            d = os.fsencode(out)
            mp = m if map is not None else ffi.NULL
            check(lib.shimmy_mkdir_p(d, err), err)
            check(lib.shimmy_write_stability_files(d, cfg._cfg, res, mp, err), err)
            if plots:
                check(lib.shimmy_write_stability_plots(d, cfg._cfg, res, mp, err), err)
        result = StabilityResult(res)
        result.map = StabilityMap(m) if map is not None else None
        result.config = cfg
    finally:
        lib.shimmy_stability_free(res)
        lib.shimmy_stability_map_free(m)
    return result


def eigenvalues(config=None, V=None, *, overrides=None):
    """Eigenvalues of the linear model at one speed V (default: [run] speed), sorted by
    decreasing real part: a dict of arrays re, im, frequency_hz, damping_ratio, mode."""
    cfg = as_config(config, overrides)
    cfg.require("gear", "tyre")
    if V is None:
        V = cfg["run.speed"]
    out = ffi.new("shimmy_eigen[]", lib.SHIMMY_STAB_MAX)
    count = ffi.new("int *")
    err = new_error()
    check(lib.shimmy_stability_check(cfg._cfg, err), err)
    check(lib.shimmy_stability_eigen(cfg._cfg, float(V), out, count, err), err)
    e = [out[i] for i in range(count[0])]
    return {"re": np.array([x.re for x in e]), "im": np.array([x.im for x in e]),
            "frequency_hz": np.array([x.frequency_hz for x in e]),
            "damping_ratio": np.array([x.damping_ratio for x in e]),
            "mode": [MODES[x.mode] for x in e]}


