"""pyshimmy.Spot.limit: where a wrench stands against the limit surface W (src/contact_limit.c).
Round trips against Spot.resultants of unit slip directions without regularisation, a closed
form on the boundary, and bad input refused by name."""
import math

import numpy as np
import pytest

import pyshimmy as ps

RNG = np.random.default_rng(20261217)
RG1 = dict(a=0.08, b=0.06, f1=0.6, f2=0.5, N=1e4, h=5.0)


@pytest.mark.parametrize("method", ["table", "exact"])
def test_round_trip(method):
    """The wrench s Phi(u) of a unit slip direction u = (v1, v2, a omega): gauge s, direction
    u (the C test measures ~1e-13 and ~1e-12; asserted here with margin)."""
    spot = ps.Spot(**RG1, delta=0.02)          # W is the unregularised law's: delta is ignored
    sharp = spot.replace(delta=0.0)
    a = spot.a
    d = RNG.normal(size=(3, 60))
    d /= np.linalg.norm(d, axis=0)
    r = sharp.resultants(d[0], d[1], d[2] / a, method=method)
    for i in range(d.shape[1]):
        s = RNG.uniform(0.2, 1.5)
        rho, (v1, v2, omega) = spot.limit(s * r.F1[i], s * r.F2[i], s * r.Mz[i], method=method)
        assert abs(rho - s) <= 1e-10
        assert np.max(np.abs(np.array([v1, v2, a * omega]) - d[:, i])) <= 1e-9
        assert abs(v1 * v1 + v2 * v2 + (a * omega) ** 2 - 1.0) <= 1e-14
        # bit for bit the same from the spot without regularisation
        rho0, u0 = sharp.limit(s * r.F1[i], s * r.F2[i], s * r.Mz[i], method=method)
        assert rho0 == rho and u0 == (v1, v2, omega)


def test_inside_outside_and_zero():
    spot = ps.Spot(**RG1)
    F1, F2, Mz, _, _ = spot.resultants(0.3, -0.8, 4.0, method="table")
    inside, _ = spot.limit(0.5 * F1, 0.5 * F2, 0.5 * Mz)
    outside, _ = spot.limit(2.0 * F1, 2.0 * F2, 2.0 * Mz)
    assert abs(inside - 0.5) <= 1e-10 and abs(outside - 2.0) <= 1e-10
    rho, (v1, v2, omega) = spot.limit(0.0, 0.0, 0.0)
    assert rho == 0.0 and math.isclose(v1 * v1 + v2 * v2 + (spot.a * omega) ** 2, 1.0)


def test_pure_spin_closed_form():
    """Hertz circle, isotropic, h = 0: pure torque M is on W at (3 pi/16) f N a, and its slip
    is pure spin against it (docs/model.md §2)."""
    spot = ps.Spot(a=0.08, b=0.08, f1=0.6, N=1e4)
    M = 150.0
    rho, (v1, v2, omega) = spot.limit(0.0, 0.0, M, method="exact")
    assert math.isclose(rho, M / (3 * math.pi / 16 * 0.6 * 1e4 * 0.08), rel_tol=1e-12)
    assert abs(v1) <= 1e-14 and abs(v2) <= 1e-14 and math.isclose(omega, -1 / 0.08)


def test_bad_input_is_refused():
    spot = ps.Spot(**RG1)
    for bad in ((math.nan, 0.0, 0.0), (0.0, math.inf, 0.0), (1.0, 2.0, -math.inf)):
        with pytest.raises(ps.ShimmyError) as e:
            spot.limit(*bad)
        assert e.value.status_name == "EINVAL"
        assert "wrench" in e.value.message and "finite" in e.value.message
    with pytest.raises(ps.ShimmyError, match="N = 0") as e:
        spot.replace(N=0.0).limit(100.0, 0.0, 0.0)
    assert e.value.status_name == "EINVAL"
    with pytest.raises(ValueError, match="method 'fast'"):
        spot.limit(100.0, 0.0, 0.0, method="fast")
    with pytest.raises(TypeError):
        spot.limit(None, 0.0, 0.0)


def test_setvalued_touchdown_and_simulation():
    """stick = setvalued through the package: the summary counts the stick phases, the
    Simulation tells its mode, both agree with each other to the bit, and the regularised
    default has none."""
    res = ps.simulate(contact_stick="setvalued", run_t_end=1.0)
    assert res.summary["stick_phases"] >= 3 and 0 < res.summary["stick_time"] < 0.3
    assert res.summary["energy_error"] < 1e-6
    reg = ps.simulate(run_t_end=1.0)
    assert reg.summary["stick_phases"] == 0 and reg.summary["stick_time"] == 0
    sim = ps.Simulation(ps.Model(contact_stick="setvalued", run_t_end=1.0))
    seen = set()
    while sim.t < 1.0:
        sim.step(1.0)
        seen.add(sim.sticks)
    assert seen == {False, True}
    phases, stuck = sim.stick_phases
    assert phases == res.summary["stick_phases"] and stuck > 0
    with pytest.raises(ps.ShimmyError, match="setvalued"):
        sim.rates()
