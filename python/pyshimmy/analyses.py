"""pyshimmy.sweep, pyshimmy.stability and pyshimmy.bifurcation: the parameter studies, the
classical shimmy analysis and the continuation with AUTO-07p of `shimmy sweep`, `shimmy
stability` and `shimmy bifurcation`, with their semantics and files."""
import csv
import math
import numbers
import os
import sys
import tempfile

import numpy as np

from ._core import check, ffi, interruptible, lib, new_error
from .simulation import as_config

__all__ = ["sweep", "SweepResult", "stability", "eigenvalues", "StabilityResult",
           "StabilityMap", "MODES", "bifurcation", "BifurcationResult"]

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




def _name(p):
    return ffi.string(p).decode() if p != ffi.NULL else ""


def _json_number(v):
    """A number as bifurcation.json holds it: None (null) where it is not finite."""
    v = float(v)
    return v if math.isfinite(v) else None


def _point_dtype():
    """shimmy_bif_point as a NumPy record, its fields where the compiler put them."""
    t, m = "shimmy_bif_point", lib.SHIMMY_FIELD_MAX
    fields = [("branch", np.intc), ("label", np.intc), ("type", np.intc), ("stable", np.intc),
              ("par", (np.float64, (2,))), ("period", np.float64), ("norm", np.float64),
              ("state", (np.float64, (m,))), ("amplitude", (np.float64, (m,))),
              ("multiplier_re", (np.float64, (m,))), ("multiplier_im", (np.float64, (m,)))]
    return np.dtype({"names": [f for f, _ in fields], "formats": [x for _, x in fields],
                     "offsets": [ffi.offsetof(t, f) for f, _ in fields],
                     "itemsize": ffi.sizeof(t)})


_POINT = _point_dtype()


def _doubles(p, n):
    if n == 0:
        return np.zeros(0)
    return np.frombuffer(ffi.buffer(p, n * 8), dtype=np.float64).copy()


class BifurcationResult:
    """A continuation (docs/bifurcation.md): `model`, `parameters` (p1 and, if given, p2),
    `range` (p1's (start, stop), p2's (lo, hi)), `states` (names), `config`. Per point, in the
    order of bifurcation.csv: `branch` (index into `branches`), `kind` ("equilibria",
    "cycles", "hopf_curve", "fold_curve"), `type` ("HB", "LP", "UZ", ...; "" for a regular
    point), `stable` (1, 0; -1 on the curves), `p1`, `p2` (NaN without p2), `period` (s, NaN
    for steady states), `norm` (AUTO's L2 norm), `state` (points x states: the steady state,
    or a cycle's mean), `amplitude` ((max - min)/2 over a cycle, 0 for steady states) and
    `multipliers` (complex: the eigenvalues of the Jacobian at a steady state, 1/s, the
    Floquet multipliers of a cycle; NaN where not known). `branches`:
    dicts kind, from_point, first, count, ended, message; `special_points()`: those of
    bifurcation.json; `grid`: with p2, dict p1, p2, max_real (p1 x p2, NaN where there is no
    steady state), else None; `auto_seconds`: the wall time of AUTO's runs."""

    def __init__(self, res):
        n, count = res.n, res.npoints
        self.model = _name(lib.shimmy_field_model_name(res.model))
        self.parameters = [ffi.string(res.param[k]).decode() for k in range(2)]
        if not self.parameters[1]:
            self.parameters = self.parameters[:1]
        self.states = [ffi.string(res.state_names[i]).decode() for i in range(n)]
        self.range = tuple((res.range[k][0], res.range[k][1]) for k in range(len(self.parameters)))
        self.branches = [{"kind": _name(lib.shimmy_branch_kind_name(b.kind)),
                          "from_point": b.from_point, "first": b.first, "count": b.count,
                          "ended": bool(b.ended),
                          "message": ffi.string(b.message).decode("utf-8", "replace")}
                         for b in (res.branches[k] for k in range(res.nbranches))]
        if count:
            pts = np.frombuffer(ffi.buffer(res.points, count * _POINT.itemsize),
                                dtype=_POINT).copy()
        else:
            pts = np.zeros(0, dtype=_POINT)
        self.branch = pts["branch"].astype(np.int64)
        self.kind = [self.branches[b]["kind"] for b in self.branch]
        self._codes = pts["type"].astype(np.int64)
        names = {c: _name(lib.shimmy_point_type_name(int(c))) for c in set(self._codes.tolist())}
        self.type = [names[c] for c in self._codes.tolist()]
        self.stable = pts["stable"].astype(np.int64)
        self.p1, self.p2 = pts["par"][:, 0].copy(), pts["par"][:, 1].copy()
        self.period, self.norm = pts["period"].copy(), pts["norm"].copy()
        self.state = pts["state"][:, :n].copy()
        self.amplitude = pts["amplitude"][:, :n].copy()
        self.multipliers = np.empty((count, n), dtype=np.complex128)
        self.multipliers.real = pts["multiplier_re"][:, :n]  # apart: re + 1j im would turn
        self.multipliers.imag = pts["multiplier_im"][:, :n]  # -0.0 into 0.0 and NaN im into re
        self.grid = None
        if res.grid_n1 > 0:
            n1, n2 = res.grid_n1, res.grid_n2
            self.grid = {"p1": _doubles(res.grid_p1, n1), "p2": _doubles(res.grid_p2, n2),
                         "max_real": _doubles(res.grid_max_real, n1 * n2).reshape(n1, n2)}
        self.auto_seconds = res.auto_seconds

    def __len__(self):
        return len(self.p1)

    def _point(self, k):
        cycles = self.kind[k] == "cycles"
        period = float(self.period[k])
        d = {"type": self.type[k], "branch": int(self.branch[k]), "kind": self.kind[k],
             self.parameters[0]: _json_number(self.p1[k])}
        if len(self.parameters) > 1:
            d[self.parameters[1]] = _json_number(self.p2[k])
        d["period"] = _json_number(period)
        d["frequency_hz"] = _json_number(1 / period if period > 0 else math.nan)
        if self.stable[k] >= 0:
            d["stable"] = bool(self.stable[k])
        d["mean" if cycles else "state"] = {s: _json_number(v)
                                            for s, v in zip(self.states, self.state[k])}
        if cycles:
            d["amplitude"] = {s: _json_number(v) for s, v in zip(self.states, self.amplitude[k])}
        d["floquet_multipliers" if cycles else "eigenvalues"] = [
            [_json_number(z.real), _json_number(z.imag)] for z in self.multipliers[k]
            if not math.isnan(z.real)]
        return d

    def special_points(self):
        """The special points as bifurcation.json lists them: dicts of type, branch, kind, the
        parameters by name, period, frequency_hz, stable (not on the curves), state (steady
        states) or mean and amplitude (cycles) by state, eigenvalues or floquet_multipliers as
        [re, im] pairs; None where the file has null. A curve's first point, which repeats
        the point it starts from, is left out."""
        out = []
        for k, code in enumerate(self._codes.tolist()):
            first = k == self.branches[self.branch[k]]["first"]
            if code != lib.SHIMMY_POINT_REGULAR and not (first and code == lib.SHIMMY_POINT_EP):
                out.append(self._point(k))
        return out

    def __repr__(self):
        special = [t for t in self.type if t and t != "EP"]
        return "BifurcationResult(%s over %s: %d branches, %d points, %d special)" % (
            self.model, " and ".join(self.parameters), len(self.branches), len(self), len(special))


_KEY_MAX = dict(ffi.typeof("shimmy_bif_options").fields)["param"].type.item.length  # 64


def _range(what, spec):
    """(key, a, b) from "section.key=A:B" (the CLI's form) or (key, a, b)."""
    from .config import resolve_key
    expected = "%s %r: expected \"SECTION.KEY=START:STOP\" or (\"section.key\", start, stop)" % (
        what, spec)
    try:
        if isinstance(spec, str):
            key, eq, rest = spec.partition("=")
            a, colon, b = rest.partition(":")
            if not (eq and colon):
                raise ValueError
        else:
            key, a, b = spec
        key, a, b = resolve_key(key), float(a), float(b)
    except (TypeError, ValueError):
        raise ValueError(expected) from None
    if not key or len(key.encode()) >= _KEY_MAX:
        raise ValueError(expected)
    return key, a, b


def _config_file(cfg):
    """What shimmy_bifurcation_run loads: (path or None for RG-1, a temporary file to remove
    after). A Config from a file passes its path while the file still holds what was read; a
    Config from text (or whose file changed since) is written to a temporary file."""
    if cfg._path is not None:
        try:
            with open(cfg._path, "rb") as f:
                if f.read() == cfg._text:
                    return cfg._path, None
        except OSError:
            pass
    elif cfg._text == ffi.string(lib.shimmy_config_rg1_text()):
        return None, None
    fd, tmp = tempfile.mkstemp(prefix="pyshimmy-bifurcation-", suffix=".ini")
    with os.fdopen(fd, "wb") as f:
        f.write(cfg._text)
    return tmp, tmp


def bifurcation(config=None, param=None, param2=None, *, model=None, auto=None, at=None,
                cycles=True, max_hopf=4, max_period=1000.0, timeout=600.0, overrides=None,
                out=None, plots=True):
    """`shimmy bifurcation`: continuation with AUTO-07p (docs/bifurcation.md). The steady
    states along param = ("section.key", start, stop) or "section.key=START:STOP" from the
    one at start, with their stability and Hopf (HB), fold (LP) and branch (BP) points; with
    cycles, the periodic orbits from each of the first max_hopf Hopf points; with param2 =
    (key, lo, hi) or "key=LO:HI", the Hopf and fold points continued in both parameters and
    the steady state's stability on a grid. model: "classical", "friction", "nosegear" or
    "normal_form" (default: the one the configuration describes; RG-1 needs one). auto:
    AUTO's constants, {"NTST": 60} or ["NTST=60"]; at: up to 8 values of p1 where every branch
    gets a point (UZ); max_period (s) ends a cycle branch, timeout (s) a run of AUTO. out:
    write the CLI's files there (bifurcation.csv, bifurcation.json, bifurcation_grid.csv and,
    with plots, the PNGs). Returns a BifurcationResult; Ctrl-C stops it between AUTO's runs."""
    if param is None:
        raise TypeError("bifurcation: param is missing: expected (\"section.key\", start, stop) "
                        "or \"section.key=START:STOP\"")
    cfg = as_config(config, overrides)
    err = new_error()
    opt = ffi.new("shimmy_bif_options *")
    lib.shimmy_bif_options_default(opt)
    key, opt.start[0], opt.stop[0] = _range("param", param)
    opt.param[0] = key.encode()
    if param2 is not None:
        key, lo, hi = _range("param2", param2)
        opt.param[1] = key.encode()
        opt.start[1], opt.stop[1] = min(lo, hi), max(lo, hi)
    if model is not None:
        code = ffi.new("int *")
        check(lib.shimmy_field_model_parse(str(model).encode(), code, err), err)
        opt.model = code[0]
    if auto:
        from .config import format_value
        items = [auto] if isinstance(auto, str) else (
            ["%s=%s" % (k, format_value(v)) for k, v in auto.items()]
            if isinstance(auto, dict) else list(auto))
        for a in items:
            check(lib.shimmy_bif_options_set(opt, a.encode(), err), err)
    if at is not None:
        values = [at] if isinstance(at, numbers.Real) else list(at)
        if len(values) > 8:
            raise ValueError("at: %d values: expected up to 8 numbers" % len(values))
        opt.nat = len(values)
        for i, v in enumerate(values):
            opt.at[i] = float(v)
    opt.cycles = 1 if cycles else 0
    opt.max_hopf = int(max_hopf)
    opt.max_period, opt.timeout = float(max_period), float(timeout)
    path, tmp = _config_file(cfg)
    texts = [ffi.new("char[]", s.encode()) for s in cfg._sets]
    sets = ffi.new("const char *[]", texts) if texts else ffi.NULL
    res = ffi.new("shimmy_bifurcation *")
    try:
        with interruptible() as polling:
            if polling:
                opt.progress = ffi.addressof(lib, "pyshimmy_map_progress_stop")
            status = lib.shimmy_bifurcation_run(os.fsencode(path) if path else ffi.NULL, sets,
                                                len(texts), opt, res, err)
        check(status, err)
        if out is not None:
            d = os.fsencode(out)
            # the file the analysis is of, as the CLI names it (a Config from text: its name)
            name = cfg._path if cfg._path is not None else (None if path is None else cfg.source)
            check(lib.shimmy_mkdir_p(d, err), err)
            check(lib.shimmy_write_bifurcation_files(d, res, os.fsencode(name) if name else
                                                     ffi.NULL, ffi.NULL, err), err)
            if plots:
                check(lib.shimmy_write_bifurcation_plots(d, res, ffi.NULL, err), err)
        result = BifurcationResult(res)
        result.config = cfg
    finally:
        lib.shimmy_bifurcation_free(res)
        if tmp:
            os.unlink(tmp)
    return result
