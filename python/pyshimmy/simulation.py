"""pyshimmy.simulate and pyshimmy.Simulation: the touchdown of docs/model.md §3, in one call
or step by step (docs/simulation.md)."""
import os
import threading

import numpy as np

from ._core import ShimmyError, check, ffi, interruptible, lib, new_error
from .config import Config

__all__ = ["simulate", "Result", "Model", "Simulation", "COLUMNS", "SUMMARY_KEYS"]

COLUMNS = tuple(ffi.string(lib.shimmy_column_name(i)).decode() for i in range(lib.SHIMMY_NCOL))
SUMMARY_KEYS = tuple(name for name, _ in ffi.typeof("shimmy_summary").fields)
STATE = ("x", "y", "gamma", "beta", "x_dot", "y_dot", "gamma_dot", "beta_dot",
         "delta", "stroke", "delta_dot", "stroke_dot")  # the last four: a landing model's


def as_config(config, overrides):
    """A Config from None (RG-1), a path or a Config (copied), with overrides applied."""
    cfg = config.copy() if isinstance(config, Config) else Config(config)
    if overrides:
        cfg.update(overrides)
    return cfg


def summary_dict(s):
    """A shimmy_summary as {key: value}, the keys of summary.json; NaN where undefined."""
    return {k: getattr(s, k) for k in SUMMARY_KEYS}


class Result:
    """A touchdown: `data` (rows x columns, a view of the library's rows, no copy), every
    column by name (`r["n_y"]`, `r.n_y`, `r.t`), `summary` (the dict of summary.json's
    numbers) and `config`. `to_pandas()` gives a DataFrame; `write(dir)` the CLI's files.
    A landing (load = landing) has the strut and tyre columns too (`columns` lists them)."""

    def __init__(self, config, series, summary):
        self.config = config
        self._series, self._summary = series, summary
        rows, width = series.rows, series.columns
        # the rows stay the library's: freed when the last array viewing them is gone
        owner = ffi.gc(series.data, lambda _p, ts=series: lib.shimmy_timeseries_free(ts))
        buf = ffi.buffer(owner, rows * width * 8)
        self.data = np.frombuffer(buf, dtype=np.float64).reshape(rows, width)
        self.data.flags.writeable = False
        self.summary = summary_dict(summary)
        self.columns = COLUMNS[:width]

    def __getitem__(self, name):
        try:
            return self.data[:, self.columns.index(name)]
        except ValueError:
            raise KeyError("no column %r: expected one of %s"
                           % (name, ", ".join(self.columns))) from None

    def __getattr__(self, name):
        if name in self.__dict__.get("columns", ()):
            return self[name]
        raise AttributeError(name)

    def __dir__(self):
        return list(super().__dir__()) + list(self.columns)

    @property
    def spinup_time(self):
        """When the wheel spun up, s (NaN: not within t_end)."""
        return self.summary["spinup_time"]

    def to_pandas(self):
        """The time series as a pandas DataFrame (pandas must be installed)."""
        import pandas
        return pandas.DataFrame(self.data, columns=list(self.columns))

    def write(self, directory, plots=True, command=None):
        """What `shimmy simulate --out directory` writes: timeseries.csv, summary.json and
        (plots) touchdown.png, accelerations.png, for a landing loads.png and strut.png."""
        d = os.fsencode(directory)
        err = new_error()
        check(lib.shimmy_mkdir_p(d, err), err)
        csv = os.path.join(d, b"timeseries.csv")
        check(lib.shimmy_write_timeseries_csv(csv, self._series, err), err)
        cmd = command.encode() if command is not None else ffi.NULL
        check(lib.shimmy_write_summary_json(os.path.join(d, b"summary.json"), self._summary,
                                            self.config._cfg, cmd, err), err)
        if plots:  # titled as the CLI titles them
            title = "Touchdown of %s, %s friction" % (self.config.name, self.config["contact.method"])
            check(lib.shimmy_write_touchdown_plots(d, csv, self.spinup_time, title.encode(),
                                                   err), err)
            if self._series.columns == lib.SHIMMY_NCOL:
                check(lib.shimmy_write_landing_plots(d, csv, self._summary, title.encode(), err),
                      err)

    def __repr__(self):
        return "Result(%d rows, spin-up %.6g s)" % (self.data.shape[0], self.spinup_time)


def simulate(config=None, overrides=None, **kw):
    """One touchdown: the time series and the summary of `shimmy simulate`, to the bit.

    config: None (RG-1), an INI path or a Config. Overrides as a dict {"contact.f1": 0.8} or
    keywords (contact_f1=0.8, or f1=0.8 for a key of one section), applied as one batch.
    Releases the GIL while it runs; Ctrl-C stops it (KeyboardInterrupt)."""
    cfg = as_config(config, dict(overrides or {}, **kw))
    cfg.require("contact", "gear", "run")
    series = ffi.new("shimmy_timeseries *")
    summary = ffi.new("shimmy_summary *")
    opts = ffi.new("shimmy_sim_options *")
    opts.series = series
    err = new_error()
    with interruptible() as polling:
        if polling:
            opts.progress = ffi.addressof(lib, "pyshimmy_progress_stop")
        status = lib.shimmy_simulate(cfg._cfg, opts, summary, err)
    if status != lib.SHIMMY_OK:
        lib.shimmy_timeseries_free(series)
        check(status, err)
    return Result(cfg, series, summary)


class Model:
    """The read-only part of simulations: a configuration, the gear's constants and the
    prepared friction law (made for every load an input may set). Share it among
    Simulations, also in threads."""

    def __init__(self, config=None, overrides=None, **kw):
        self.config = as_config(config, dict(overrides or {}, **kw))
        self.config.require("contact", "gear", "run")
        out = ffi.new("shimmy_model **")
        err = new_error()
        check(lib.shimmy_model_make(self.config._cfg, out, err), err)
        self._model = ffi.gc(out[0], lib.shimmy_model_delete)


class Simulation:
    """A touchdown you step: advance to a time, read the state and outputs, set the speed V
    and the normal load N between steps, save and restore. Made at the touchdown state.

        sim = Simulation("gear.ini")
        while sim.t < 1.0:
            sim.N = my_strut_load(sim.t, sim.state)   # an input from the current time on
            sim.advance(sim.t + 1e-3)
    """

    def __init__(self, model=None, overrides=None, **kw):
        if isinstance(model, Model):
            if overrides or kw:
                raise TypeError("Simulation(model, ...): a Model is read-only, give the "
                                "overrides to Model(config, ...) instead")
            self.model = model
        else:
            self.model = Model(model, overrides, **kw)
        out = ffi.new("shimmy_sim **")
        err = new_error()
        check(lib.shimmy_sim_make(self.model._model, out, err), err)
        self._sim = ffi.gc(out[0], lib.shimmy_sim_delete)
        self._err = err
        self._lock = threading.Lock()  # one call at a time: a simulation is one state

    def _call(self, fn, *args):
        with self._lock:
            check(fn(self._sim, *args, self._err), self._err)

    def reset(self):
        """Back to the touchdown state of the configuration's [run] (t = 0)."""
        self._call(lib.shimmy_sim_reset)

    @property
    def state_names(self):
        """Names of the state's values: (x, y, gamma, beta, x_dot, y_dot, gamma_dot,
        beta_dot), then (delta, stroke, delta_dot, stroke_dot) for a landing model."""
        return STATE[:lib.shimmy_sim_state_count(self._sim)]

    @property
    def columns(self):
        """Names of the outputs (the time series' columns) of this model."""
        return COLUMNS[:lib.shimmy_sim_column_count(self._sim)]

    def reset_state(self, t, state):
        """Back to a given state at time t: the values of state_names (m, rad, m/s, rad/s)."""
        s = np.ascontiguousarray(state, dtype=np.float64)
        names = self.state_names
        if s.shape != (len(names),):
            raise ValueError("state: expected %d values %s, got shape %s"
                             % (len(names), names, s.shape))
        self._call(lib.shimmy_sim_reset_state, float(t), ffi.from_buffer("double[]", s))

    def advance(self, t_stop, sample_step=None):
        """Integrate to t_stop (the integrator stops exactly there). With sample_step: returns
        the outputs (rows of COLUMNS) at every multiple of it in (t, t_stop) and at t_stop,
        interpolated (docs/simulation.md: they change the trajectory only through CVODE's
        first step after a (re)start). Ctrl-C stops a sampled advance at a sample
        (KeyboardInterrupt; the simulation is then at that sample)."""
        t_stop = float(t_stop)
        if sample_step is None:
            self._call(lib.shimmy_sim_advance, t_stop, ffi.NULL)
            return None
        step = float(sample_step)
        if not step > 0:
            raise ValueError("sample_step = %r: expected a step > 0 s" % (sample_step,))
        with self._lock:  # the time the rows are counted from is the one advanced from
            span = t_stop - lib.shimmy_sim_time(self._sim)
            if not np.isfinite(span) or span / step > 1e8:
                raise ValueError("advance to %r with samples every %r s: expected at most 1e8 "
                                 "samples" % (t_stop, step))
            rows = np.empty((max(int(span / step), 0) + 2, lib.SHIMMY_NCOL))
            samples = ffi.new("pyshimmy_samples *")
            samples.rows = ffi.cast("double *", ffi.from_buffer(rows))
            samples.max = rows.shape[0]
            sampling = ffi.new("shimmy_sampling *")
            sampling.step, sampling.user = step, samples
            sampling.sample = ffi.addressof(lib, "pyshimmy_collect")
            with interruptible() as polling:  # then each sample polls for Ctrl-C
                samples.poll = polling
                status = lib.shimmy_sim_advance(self._sim, t_stop, sampling, self._err)
            check(status, self._err)
        if samples.status != lib.SHIMMY_OK:
            raise ShimmyError(samples.status, "samples of advance: more than %d" % samples.max)
        return rows[:samples.n, :lib.shimmy_sim_column_count(self._sim)]

    def step(self, t_limit=np.inf):
        """One internal step of the integrator, not past t_limit."""
        self._call(lib.shimmy_sim_step, float(t_limit))

    @property
    def t(self):
        """Current time, s."""
        with self._lock:
            return lib.shimmy_sim_time(self._sim)

    @property
    def state(self):
        """The values of state_names now, a new array."""
        s = np.empty(lib.SHIMMY_NSTATE_LANDING)
        with self._lock:
            lib.shimmy_sim_state(self._sim, ffi.from_buffer("double[]", s))
            n = lib.shimmy_sim_state_count(self._sim)
        return s[:n].copy()

    def outputs(self):
        """Every column of this model's columns now, as {name: value}."""
        row = np.empty(lib.SHIMMY_NCOL)
        self._call(lib.shimmy_sim_outputs, ffi.from_buffer("double[]", row))
        return dict(zip(self.columns, row.tolist()))

    def output(self, name):
        """One column now by its name ("n_y", "F_x", ...)."""
        v = ffi.new("double *")
        self._call(lib.shimmy_sim_output, name.encode(), v)
        return v[0]

    @property
    def spinup_time(self):
        """When the wheel spun up, NaN if not yet."""
        with self._lock:
            return lib.shimmy_sim_spinup_time(self._sim)

    @property
    def sticks(self):
        """With stick = setvalued: True while the spot sticks."""
        with self._lock:
            return bool(lib.shimmy_sim_sticks(self._sim))

    @property
    def stick_phases(self):
        """With stick = setvalued: (stick phases begun so far, their total time in s)."""
        with self._lock:
            return (lib.shimmy_sim_stick_phases(self._sim), lib.shimmy_sim_stick_time(self._sim))

    @property
    def V(self):
        """Aircraft speed, m/s; setting it restarts the integrator at the current time."""
        with self._lock:
            return lib.shimmy_sim_input(self._sim, lib.SHIMMY_INPUT_SPEED)

    @V.setter
    def V(self, value):
        self._call(lib.shimmy_sim_set_input, lib.SHIMMY_INPUT_SPEED, float(value))

    @property
    def N(self):
        """Normal load, N (the load law's value now unless set); set None to go back to the
        load law. A landing model's tyre makes N: setting it is refused."""
        with self._lock:
            return lib.shimmy_sim_input(self._sim, lib.SHIMMY_INPUT_NORMAL_LOAD)

    @N.setter
    def N(self, value):
        v = float("nan") if value is None else float(value)
        if value is not None and not np.isfinite(v):
            raise ValueError("N = %r: expected a finite load >= 0 N, or None for the load law"
                             % (value,))
        self._call(lib.shimmy_sim_set_input, lib.SHIMMY_INPUT_NORMAL_LOAD, v)

    def set_attachment(self, z, vz):
        """Landing model: the caller's airframe moves the attachment from now on, height z (m,
        + up, 0 at touchdown) and velocity vz (m/s) held until the next call; the stroke
        follows, the strut force (output "strut_force") acts on the airframe. None, None: the
        model's own sprung mass again."""
        if (z is None) != (vz is None):
            raise ValueError("attachment: expected z and vz, or None for both")
        z, vz = (float("nan"), float("nan")) if z is None else (float(z), float(vz))
        if z != z or vz != vz or abs(z) == float("inf") or abs(vz) == float("inf"):
            if not (z != z and vz != vz):
                raise ValueError("attachment z = %r, vz = %r: expected finite numbers" % (z, vz))
        self._call(lib.shimmy_sim_set_attachment, z, vz)

    @property
    def attachment(self):
        """(z, vz) of the attachment now (NaN for a given-load model)."""
        with self._lock:
            return (lib.shimmy_sim_input(self._sim, lib.SHIMMY_INPUT_ATTACHMENT_Z),
                    lib.shimmy_sim_input(self._sim, lib.SHIMMY_INPUT_ATTACHMENT_VZ))

    @property
    def driven(self):
        """True while the caller drives the attachment."""
        with self._lock:
            return bool(lib.shimmy_sim_driven(self._sim))

    def sample_at(self, t, bound=np.inf):
        """Integrate on towards bound and show the state at t (interpolated): calls with the
        same bound give the samples of one sampled advance to it, to the bit (a
        co-simulation's communication points). Returns outputs() at t."""
        self._call(lib.shimmy_sim_sample_at, float(t), float(bound))
        return self.outputs()

    @property
    def ode_names(self):
        """Names of the entries of ode_state (the state an outside integrator holds)."""
        with self._lock:
            n = lib.shimmy_sim_ode_count(self._sim)
            return [ffi.string(lib.shimmy_sim_ode_name(self._sim, i)).decode() for i in range(n)]

    @property
    def ode_state(self):
        """The state an outside integrator holds (Model Exchange), a new array."""
        x = np.empty(32)
        with self._lock:
            lib.shimmy_sim_ode_state(self._sim, ffi.from_buffer("double[]", x))
            n = lib.shimmy_sim_ode_count(self._sim)
        return x[:n].copy()

    def set_view(self, t, x):
        """Set the view to (t, x) for rates(), outputs() and event_indicators()."""
        a = np.ascontiguousarray(x, dtype=np.float64)
        if a.shape != (len(self.ode_names),):
            raise ValueError("view: expected %d values %s" % (len(self.ode_names), self.ode_names))
        self._call(lib.shimmy_sim_set_view, float(t), ffi.from_buffer("double[]", a))

    def rates(self):
        """dx/dt of ode_state at the view."""
        out = np.empty(32)
        self._call(lib.shimmy_sim_rates, ffi.from_buffer("double[]", out))
        return out[:len(self.ode_names)].copy()

    def event_indicators(self):
        """The event indicators at the view (spin-up; tyre contact and bottom stop)."""
        with self._lock:
            n = lib.shimmy_sim_event_count(self._sim)
        g = np.empty(n)
        self._call(lib.shimmy_sim_event_indicators, ffi.from_buffer("double[]", g))
        return g

    def event_update(self):
        """At an event: take the view's spin-up, lift-off and bottoming; True if one happened."""
        changed = ffi.new("int *")
        self._call(lib.shimmy_sim_event_update, changed)
        return bool(changed[0])

    @property
    def counters(self):
        """Work since the last reset: steps, rhs, Jacobian and friction evaluations."""
        c = ffi.new("shimmy_sim_counters *")
        with self._lock:
            lib.shimmy_sim_get_counters(self._sim, c)
        return {k: getattr(c, k) for k, _ in ffi.typeof("shimmy_sim_counters").fields}

    def save(self):
        """The complete state as bytes (restore continues bit-identically)."""
        with self._lock:
            size = lib.shimmy_sim_state_size(self._sim)
            buf = ffi.new("char[]", size)
            written = ffi.new("size_t *")
            check(lib.shimmy_sim_save(self._sim, buf, size, written, self._err), self._err)
            return ffi.buffer(buf, written[0])[:]

    def restore(self, saved):
        """Go back to a state from save() (of this or an equal configuration)."""
        data = bytes(saved)
        self._call(lib.shimmy_sim_restore, ffi.from_buffer(data), len(data))

    def __repr__(self):
        return "Simulation(t=%.6g s, %s)" % (self.t, self.model.config.name)

