"""pyshimmy.Simulation: the stepping object against simulate, inputs, save and restore."""
import numpy as np
import pytest

import pyshimmy as ps


@pytest.fixture(scope="module")
def model():
    return ps.Model(run_t_end=0.9)


def test_advance_rebuilds_simulate(model):
    """Samples of one advance are the driver's rows (interpolated, trajectory untouched)."""
    r = ps.simulate(model.config)
    sim = ps.Simulation(model)
    first = sim.outputs()
    rows = sim.advance(0.9, sample_step=model.config["run.output_step"])
    assert np.array_equal(rows, r.data[1:])
    assert list(first.values()) == r.data[0].tolist()
    assert sim.t == 0.9 and sim.spinup_time == r.spinup_time


def test_stepwise_advance_is_deterministic(model):
    a, b = ps.Simulation(model), ps.Simulation(model)
    for t in np.arange(1, 101) * 1e-3:
        a.advance(t)
    b.advance(0.05)
    b.advance(0.1)
    # stopping at other times changes the steps, not the physics: close, and each repeatable
    assert np.allclose(a.state, b.state, rtol=2e-3, atol=1e-6)
    c = ps.Simulation(model)
    for t in np.arange(1, 101) * 1e-3:
        c.advance(t)
    assert np.array_equal(a.state, c.state) and a.counters == c.counters


def test_save_restore_is_bit_identical(model):
    a = ps.Simulation(model)
    a.advance(0.2)
    a.N = 12000.0                       # an input change restarts the integrator
    a.advance(0.3)
    saved = a.save()
    a.advance(0.6)
    b = ps.Simulation(model)
    b.restore(saved)
    assert b.t == 0.3 and b.N == 12000.0
    b.advance(0.6)
    assert np.array_equal(a.state, b.state) and a.outputs() == b.outputs()
    a.restore(saved)                    # into itself
    a.advance(0.6)
    assert np.array_equal(a.state, b.state)
    with pytest.raises(ps.ShimmyError):
        b.restore(saved[:-3])
    with pytest.raises(ps.ShimmyError):
        b.restore(b"not a state")


def test_inputs_equal_the_configuration(model):
    """A load set at touchdown equals the configuration's constant load, to the bit."""
    a = ps.Simulation(model)
    a.N = 15000.0
    a.V = 50.0
    a.advance(0.4)
    b = ps.Simulation(model.config, {"contact.normal_load": 15000, "run.speed": 50})
    b.advance(0.4)
    assert np.array_equal(a.state, b.state)
    a.N = None                          # back to the load law
    assert a.N == model.config["contact.normal_load"]
    for bad in (-1.0, float("nan"), float("inf")):
        with pytest.raises((ps.ShimmyError, ValueError)):
            a.N = bad
    with pytest.raises(ps.ShimmyError):
        a.V = 0.0


def test_state_outputs_and_reset(model):
    sim = ps.Simulation(model)
    sim.advance(0.05)
    st = sim.state
    assert st.shape == (8,) and sim.output("x") == st[0] and sim.output("t") == 0.05
    assert set(sim.outputs()) == set(sim.columns) == set(ps.COLUMNS[:25])
    assert sim.state_names == ps.STATE[:8]
    with pytest.raises(ps.ShimmyError):
        sim.output("nope")
    other = ps.Simulation(model)
    other.reset_state(0.05, st)
    assert np.array_equal(other.state, st) and other.t == 0.05
    with pytest.raises(ValueError):
        other.reset_state(0.0, st[:7])
    sim.reset()
    assert sim.t == 0.0 and sim.counters["steps"] == 0
    with pytest.raises(ps.ShimmyError):
        sim.advance(-1.0)               # backwards
    with pytest.raises(ValueError):
        sim.advance(1.0, sample_step=0.0)


def test_overrides_belong_to_the_model(model):
    with pytest.raises(TypeError):
        ps.Simulation(model, f1=0.8)


def test_step(model):
    sim = ps.Simulation(model)
    sim.step(1e-3)
    assert 0.0 < sim.t <= 1e-3 and sim.counters["steps"] == 1


def test_coupled_loop(model):
    """A caller's load every 1 ms (examples/step_loop.c in Python): the ramp of the config."""
    ramp = {"contact.load": "ramp", "contact.load_initial": 0.0, "contact.load_rise_time": 0.1}
    sim = ps.Simulation(model)
    while sim.t < 0.3 - 1e-12:
        sim.N = min(sim.t / 0.1, 1.0) * 1e4
        sim.advance(round(sim.t + 1e-3, 12))
    r = ps.simulate(model.config, ramp, run_t_end=0.3)
    assert sim.output("n_x") == pytest.approx(r.n_x[-1], rel=0.05, abs=0.05)
