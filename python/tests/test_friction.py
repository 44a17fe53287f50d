"""pyshimmy.Spot: resultants for arrays equal the CLI's and element calls to the bit,
broadcast like NumPy, refuse bad input by name; the physics of docs/model.md §2."""
import os

import numpy as np
import pytest

import pyshimmy as ps

from conftest import read_csv_floats

RNG = np.random.default_rng(20261215)


@pytest.fixture(scope="module")
def spot():
    return ps.Spot.from_config()


@pytest.mark.parametrize("method", ps.METHODS)
def test_equals_the_cli(cli, examples, spot, method):
    """shimmy contact on examples/kinematics.csv against the same rows from NumPy."""
    rows = open(os.path.join(examples, "kinematics.csv")).read()
    rc, out, err = cli("contact", os.path.join(examples, "rg1.ini"), "--method", method,
                       stdin=rows)
    assert rc == 0, err
    lines = out.splitlines()
    assert lines[0] == "v1,v2,omega,F1,F2,Mz,N,My"
    want = np.array([[float(x) for x in l.split(",")] for l in lines[1:]])
    got = spot.resultants(want[:, 0], want[:, 1], want[:, 2], method=method)
    assert np.array_equal(got.array, want[:, 3:])


@pytest.mark.parametrize("method", ps.METHODS)
def test_array_equals_element_calls(spot, method):
    n = 200 if method == "exact" else 2000
    v = RNG.normal(size=(3, n)) * np.array([[3.0], [1.0], [40.0]])
    whole = spot.resultants(v[0], v[1], v[2], method=method).array
    one = np.array([spot.resultants(v[0, i], v[1, i], v[2, i], method=method).array
                    for i in range(n)])
    assert np.array_equal(whole, one)


def test_broadcasting_and_layouts(spot):
    v1 = RNG.normal(size=(4, 1, 3))
    v2 = RNG.normal(size=(5, 1))
    w = 7.0
    r = spot.resultants(v1, v2, w)
    assert r.shape == (4, 5, 3) and r.F1.shape == (4, 5, 3) and r.array.shape == (4, 5, 3, 5)
    b1, b2 = np.broadcast_arrays(v1, v2)
    for idx in [(0, 0, 0), (3, 4, 2), (2, 1, 1)]:
        e = spot.resultants(b1[idx], b2[idx], w)
        assert np.array_equal(e.array, r.array[idx])
    # strided, Fortran-ordered and integer inputs give the same numbers as contiguous floats
    big = RNG.normal(size=(6, 8))
    strided = big[::2, ::3]
    assert np.array_equal(spot.resultants(strided, 0.5, 1.0).array,
                          spot.resultants(np.ascontiguousarray(strided), 0.5, 1.0).array)
    f = np.asfortranarray(big)
    assert np.array_equal(spot.resultants(f, f, f).array, spot.resultants(big, big, big).array)
    assert np.array_equal(spot.resultants(np.arange(5), 1, 2).array,
                          spot.resultants(np.arange(5.0), 1.0, 2.0).array)
    F1, F2, Mz, N, My = spot.resultants(1.0, 0.0, 0.0)
    assert F1.shape == () and N == spot.N
    assert spot.resultants(np.empty((0, 3)), 1.0, 1.0).array.shape == (0, 3, 5)


def test_out_array(spot):
    v = RNG.normal(size=(3, 50))
    buf = np.empty((50, 5))
    r = spot.resultants(*v, out=buf)
    assert r.array is buf and np.array_equal(buf, spot.resultants(*v).array)
    for bad in (np.empty((50, 4)), np.empty((5, 50)).T, np.empty((50, 5), dtype=np.float32)):
        with pytest.raises(ValueError, match="out"):
            spot.resultants(*v, out=bad)


def test_bad_input_is_refused(spot):
    v = np.ones(10)
    v[7] = np.nan
    with pytest.raises(ps.ShimmyError) as e:
        spot.resultants(v, 0.0, 0.0)
    assert e.value.status_name == "EINVAL" and "kinematics 7:" in e.value.message
    with pytest.raises(ps.ShimmyError, match="kinematics 0"):
        spot.resultants(np.inf, 0.0, 0.0)
    with pytest.raises(ValueError):
        spot.resultants(np.ones(3), np.ones(4), 0.0)   # shapes that do not broadcast
    with pytest.raises(TypeError):
        spot.resultants(np.ones(3) + 1j, 0.0, 0.0)
    with pytest.raises(TypeError):
        spot.resultants(["a"], 0.0, 0.0)
    with pytest.raises(ValueError, match="method 'fast'"):
        spot.resultants(1.0, 0.0, 0.0, method="fast")
    with pytest.raises(ps.ShimmyError, match="a = -1"):
        ps.Spot(a=-1, b=0.1, f1=0.5)
    with pytest.raises(ps.ShimmyError, match=r"\|h\| a"):
        ps.Spot(a=0.1, b=0.1, f1=0.5, h=20.0)
    with pytest.raises(ValueError):
        ps.Spot(a=0.1, b=0.1, f1=0.5, pressure="power")


def test_sliding_closed_form():
    """Pure sliding without spin or rolling friction: F = -N f v / |v| component by
    component of the friction tensor (f1, f2), Mz = 0 (docs/model.md §2)."""
    s = ps.Spot(a=0.08, b=0.06, f1=0.6, f2=0.4, N=1e4, h=0.0)
    ang = np.linspace(-np.pi, np.pi, 37)
    r = s.resultants(3 * np.cos(ang), 3 * np.sin(ang), 0.0, method="exact")
    assert np.allclose(r.F1, -1e4 * 0.6 * np.cos(ang), rtol=0, atol=1e-9 * 6e3)
    assert np.allclose(r.F2, -1e4 * 0.4 * np.sin(ang), rtol=0, atol=1e-9 * 6e3)
    assert np.max(np.abs(r.Mz)) < 1e-9 * 6e3 * 0.08


def test_power_and_homogeneity(spot):
    """Friction never does positive work, and the law is homogeneous of degree 0 in the
    kinematics (without regularisation)."""
    sharp = ps.Spot(a=spot.a, b=spot.b, f1=spot.f1, f2=spot.f2, N=spot.N, h=spot.h)
    v = RNG.normal(size=(3, 5000)) * np.array([[2.0], [2.0], [30.0]])
    for method in ps.METHODS[1:]:
        r = sharp.resultants(v[0], v[1], v[2], method=method)
        assert np.all(r.F1 * v[0] + r.F2 * v[1] + r.Mz * v[2] <= 1e-9 * spot.N)
    e1 = sharp.resultants(v[0][:300], v[1][:300], v[2][:300], method="exact").array
    e2 = sharp.resultants(4 * v[0][:300], 4 * v[1][:300], 4 * v[2][:300], method="exact").array
    assert np.allclose(e1, e2, rtol=1e-12, atol=1e-9)


def test_table_accuracy(spot):
    """The table law within 1e-4 f N of the exact one (docs/contact.md)."""
    d = RNG.normal(size=(3, 3000))
    d /= np.linalg.norm(d, axis=0)
    ex = spot.resultants(d[0], d[1], d[2] / spot.a, method="exact")
    tb = spot.resultants(d[0], d[1], d[2] / spot.a, method="table")
    f = 0.5 * (spot.f1 + spot.f2)
    assert np.max(np.abs(tb.F1 - ex.F1)) < 1e-4 * f * spot.N
    assert np.max(np.abs(tb.F2 - ex.F2)) < 1e-4 * f * spot.N
    assert np.max(np.abs(tb.Mz - ex.Mz)) < 1e-4 * f * spot.N * spot.a


def test_limit_surface(spot):
    ls = spot.limit_surface(n=17, method="exact")
    assert ls.F1.shape == (17, 34)
    # at the equator (pure sliding, no spin) the friction force is f N, anisotropy scaled out
    eq = 8
    F = np.hypot(ls.F1[eq] / spot.f1, ls.F2[eq] / spot.f2)
    assert np.allclose(F, spot.N, rtol=1e-9)
    assert np.all(ls.F1 * ls.v1 + ls.F2 * ls.v2 + ls.Mz * ls.omega <= 1e-9 * spot.N)


def test_replace(spot):
    sharp = spot.replace(delta=0.0)
    assert sharp.delta == 0.0 and sharp.a == spot.a and sharp.default_method == spot.default_method
    assert spot.delta > 0                     # the original is untouched
    uniform = spot.replace(pressure="uniform")
    assert uniform.exponent == 0.0 and uniform.pressure == "uniform"
    with pytest.raises(TypeError, match="radius"):
        spot.replace(radius=1.0)


def test_curves(tmp_path, spot):
    spot.write_curves(tmp_path)
    header, rows = read_csv_floats(tmp_path / "curves.csv")
    assert header[0] == "aw_over_u" and len(rows) > 10
    assert (tmp_path / "curves.png").stat().st_size > 1000
