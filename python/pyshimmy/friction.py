"""pyshimmy.Spot: the contact spot and its multi-component dry friction (docs/model.md §2),
resultants for NumPy arrays of kinematics with every method of the library."""
import collections
import os

import numpy as np

from ._core import check, ffi, lib, new_error

__all__ = ["Spot", "Resultants", "LimitSurface", "METHODS", "PRESSURES"]

METHODS = ("exact", "table", "pade", "ellipsoid")
PRESSURES = ("uniform", "hertz", "power")
_EXPONENT = {"uniform": 0.0, "hertz": 0.5}

if ffi.sizeof("shimmy_contact_load") != 5 * 8:  # the output array is read as these structs
    raise ImportError("pyshimmy: shimmy_contact_load is not five packed doubles")


class Resultants:
    """Resultants on the wheel in the spot frame for an array of kinematics: F1, F2 (N), Mz,
    My (N m), N (N), each an array of the broadcast shape of (v1, v2, omega). They are views
    of `array`, of shape (..., 5) in that order. Unpacks as F1, F2, Mz, N, My."""

    __slots__ = ("array",)
    fields = ("F1", "F2", "Mz", "N", "My")

    def __init__(self, array):
        self.array = array

    F1 = property(lambda self: self.array[..., 0], doc="friction force along the heading, N")
    F2 = property(lambda self: self.array[..., 1], doc="friction force across the heading, N")
    Mz = property(lambda self: self.array[..., 2], doc="friction torque about the vertical, N m")
    N = property(lambda self: self.array[..., 3], doc="normal reaction, N")
    My = property(lambda self: self.array[..., 4], doc="rolling-friction torque, N m")

    @property
    def shape(self):
        """The broadcast shape of the kinematics."""
        return self.array.shape[:-1]

    def __iter__(self):
        return iter((self.F1, self.F2, self.Mz, self.N, self.My))

    def __repr__(self):
        return "Resultants(shape=%s)" % (self.shape,)


LimitSurface = collections.namedtuple("LimitSurface", "v1 v2 omega F1 F2 Mz")
LimitSurface.__doc__ = ("The limit surface: resultants (F1, F2, Mz) for sliding directions "
                        "(v1, v2, a omega) of unit length on a (theta, phi) grid of the sphere.")


def _input(x, shape, name):
    a = np.asarray(x)
    if a.dtype.kind not in "fiu":
        raise TypeError("%s: expected real numbers, got an array of %s" % (name, a.dtype))
    a = np.asarray(a, dtype=np.float64)
    if a.size == 1:
        return np.ascontiguousarray(a.reshape(1)), 0
    if a.shape != shape or not a.flags.c_contiguous:
        a = np.ascontiguousarray(np.broadcast_to(a, shape))
    return a, 1


class Spot:
    """A contact spot at one instant: semi-axes a (along the heading) and b (m), pressure
    profile, friction tensor f1, f2, rolling-friction coefficient h (1/m), normal load N (N)
    and regularisation speed delta (m/s). Immutable; the friction laws it is evaluated with
    are prepared once per method and kept.

        spot = Spot(a=0.08, b=0.06, f1=0.6, f2=0.5, N=1e4, h=5.0)
        F1, F2, Mz, N, My = spot.resultants(v1, v2, omega, method="exact")
    """

    def __init__(self, a, b, f1, f2=None, N=1.0, h=0.0, pressure="hertz", exponent=None,
                 delta=0.0):
        if pressure not in PRESSURES:
            raise ValueError("pressure %r: expected one of %s" % (pressure, ", ".join(PRESSURES)))
        if exponent is None:
            if pressure == "power":
                raise ValueError("pressure 'power' needs its exponent p (sigma0 ~ (1-s^2)^p)")
            exponent = _EXPONENT[pressure]
        s = ffi.new("shimmy_spot *")
        s.a, s.b, s.f1 = float(a), float(b), float(f1)
        s.f2 = float(f1 if f2 is None else f2)
        s.h, s.N, s.delta, s.exponent = float(h), float(N), float(delta), float(exponent)
        s.pressure = PRESSURES.index(pressure)
        err = new_error()
        check(lib.shimmy_spot_check(s, err), err)
        self._spot, self._laws = s, {}

    @classmethod
    def from_config(cls, config=None, t=None):
        """The spot of a configuration's [contact]: at its nominal load (what `shimmy contact`
        evaluates), or at time t of its load law."""
        from .config import Config
        cfg = config if isinstance(config, Config) else Config(config)
        contact = ffi.new("shimmy_contact_config *", cfg._cfg.contact)
        if t is None:
            contact.load = lib.SHIMMY_LOAD_CONSTANT
        s = ffi.new("shimmy_spot *")
        lib.shimmy_spot_at(contact, 0.0 if t is None else float(t), s)
        self = cls.__new__(cls)
        self._spot, self._laws = s, {}
        self.default_method = ffi.string(lib.shimmy_friction_method_name(contact.method)).decode()
        return self

    default_method = "table"

    a = property(lambda self: self._spot.a, doc="semi-axis along the heading, m")
    b = property(lambda self: self._spot.b, doc="semi-axis across the heading, m")
    f1 = property(lambda self: self._spot.f1, doc="friction coefficient along the heading")
    f2 = property(lambda self: self._spot.f2, doc="friction coefficient across the heading")
    h = property(lambda self: self._spot.h, doc="rolling-friction coefficient, 1/m")
    N = property(lambda self: self._spot.N, doc="normal load, N")
    delta = property(lambda self: self._spot.delta, doc="regularisation speed, m/s")
    exponent = property(lambda self: self._spot.exponent, doc="p of sigma0 ~ (1-s^2)^p")
    pressure = property(lambda self: PRESSURES[self._spot.pressure], doc="pressure profile")

    def replace(self, **fields):
        """A new Spot with some of a, b, f1, f2, N, h, pressure, exponent, delta changed
        (the others as here): Spot.from_config().replace(delta=0) is the spot without
        regularisation."""
        known = ("a", "b", "f1", "f2", "N", "h", "pressure", "exponent", "delta")
        unknown = set(fields) - set(known)
        if unknown:
            raise TypeError("replace: no field %s: expected some of %s"
                            % (", ".join(sorted(unknown)), ", ".join(known)))
        values = {k: getattr(self, k) for k in known}
        if "pressure" in fields and "exponent" not in fields:
            values["exponent"] = None
        values.update(fields)
        other = Spot(**values)
        other.default_method = self.default_method
        return other

    def law(self, method=None):
        """The prepared friction law of `method` for this spot's shape (made once, kept)."""
        method = method or self.default_method
        if method not in self._laws:
            m = ffi.new("shimmy_friction_method *")
            if lib.shimmy_friction_method_parse(method.encode(), m) != lib.SHIMMY_OK:
                raise ValueError("method %r: expected one of %s" % (method, ", ".join(METHODS)))
            out = ffi.new("shimmy_friction **")
            err = new_error()
            aspect = self._spot.b / self._spot.a
            check(lib.shimmy_friction_make(m[0], self._spot, aspect, aspect, out, err), err)
            self._laws[method] = ffi.gc(out[0], lib.shimmy_friction_delete)
        return self._laws[method]

    def resultants(self, v1, v2, omega, method=None, out=None):
        """Resultants for kinematics (v1, v2) of the contact centre (m/s, spot frame) and
        spin omega (rad/s): any array shapes that broadcast together. Method: "exact",
        "table", "pade" or "ellipsoid" (default: the configuration's, else "table").
        out: a C-contiguous float64 array of shape (broadcast shape + (5,)) to fill instead
        of a new one (saves allocating in loops). A non-finite input raises ShimmyError
        naming its (flat) index."""
        law = self.law(method)
        shape = np.broadcast_shapes(np.shape(v1), np.shape(v2), np.shape(omega))
        a, sa = _input(v1, shape, "v1")
        b, sb = _input(v2, shape, "v2")
        c, sc = _input(omega, shape, "omega")
        if out is None:
            out = np.empty(shape + (5,))
        elif not (isinstance(out, np.ndarray) and out.dtype == np.float64 and
                  out.shape == shape + (5,) and out.flags.c_contiguous and out.flags.writeable):
            raise ValueError("out: expected a writeable C-contiguous float64 array of shape %s"
                             % (shape + (5,),))
        n = out.size // 5
        if n:
            err = new_error()
            check(lib.shimmy_friction_eval_array(
                law, self._spot, n, ffi.from_buffer("double[]", a), ffi.from_buffer("double[]", b),
                ffi.from_buffer("double[]", c), [sa, sb, sc],
                ffi.cast("shimmy_contact_load *", ffi.from_buffer(out)), err), err)
        return Resultants(out)

    def limit_surface(self, n=65, method=None):
        """Resultants for unit sliding directions (v1, v2, a omega) = (sin t cos p, sin t sin
        p, cos t) on an n x 2n grid of (t, p), without regularisation: the surface to plot."""
        if int(n) < 2:
            raise ValueError("n = %r: expected at least 2" % (n,))
        t = np.linspace(0.0, np.pi, int(n))[:, None]
        p = np.linspace(-np.pi, np.pi, 2 * int(n))[None, :]
        v1, v2 = np.sin(t) * np.cos(p), np.sin(t) * np.sin(p)
        omega = np.repeat(np.cos(t) / self.a, v1.shape[1], axis=1)
        sharp = self.replace(delta=0.0)
        sharp._laws = self._laws  # the same shape: the same prepared laws
        r = sharp.resultants(v1, v2, omega, method)
        return LimitSurface(v1, v2, omega, r.F1, r.F2, r.Mz)

    def limit(self, F1, F2, Mz, method=None):
        """Where the wrench (F1, F2, Mz) (N, N, N m, on the wheel, spot frame) stands against
        the limit surface W, the wrenches the spot carries while it sticks: returns (rho,
        (v1, v2, omega)), rho <= 1 inside W and 1 on its boundary, and the unit slip direction
        (v1^2 + v2^2 + (a omega)^2 = 1) whose unregularised resultants are the wrench / rho."""
        out = ffi.new("shimmy_limit *")
        err = new_error()
        check(lib.shimmy_friction_limit(self.law(method), self._spot, float(F1), float(F2),
                                        float(Mz), out, err), err)
        return out.rho, (out.v1, out.v2, out.omega)

    def write_curves(self, directory):
        """directory/curves.csv, curves.png, curves_error.png: `shimmy contact --curves`."""
        err = new_error()
        check(lib.shimmy_write_contact_curves(os.fsencode(directory), self._spot, err), err)

    def __repr__(self):
        s = self._spot
        return ("Spot(a=%r, b=%r, f1=%r, f2=%r, N=%r, h=%r, pressure=%r, exponent=%r, delta=%r)"
                % (s.a, s.b, s.f1, s.f2, s.N, s.h, self.pressure, s.exponent, s.delta))

