"""The FMU export and the co-simulation face from Python: the same FMU as `shimmy fmu` byte for
byte, samples one call at a time equal to a sampled advance, the view of an outside integrator,
the attachment driven by a Python airframe."""
import os
import zipfile

import numpy as np
import pytest

import pyshimmy as ps


def test_export_equals_the_cli(cli, tmp_path, examples):
    cfg = os.path.join(examples, "rg1_landing.ini")
    rc, _, err = cli("fmu", cfg, "--out", tmp_path / "cli.fmu", "--name", "gear")
    assert rc == 0, err
    ps.export_fmu(cfg, str(tmp_path / "py.fmu"), identifier="gear")
    assert (tmp_path / "cli.fmu").read_bytes() == (tmp_path / "py.fmu").read_bytes()
    with zipfile.ZipFile(tmp_path / "py.fmu") as z:
        names = z.namelist()
    assert "binaries/linux64/gear.so" in names and "modelDescription.xml" in names
    rc, _, err = cli("fmu", cfg, "--fmi", "3", "--out", tmp_path / "cli3.fmu", "--name", "gear")
    assert rc == 0, err
    ps.export_fmu(cfg, str(tmp_path / "py3.fmu"), identifier="gear", fmi_version=3)
    assert (tmp_path / "cli3.fmu").read_bytes() == (tmp_path / "py3.fmu").read_bytes()
    with zipfile.ZipFile(tmp_path / "py3.fmu") as z:
        assert "binaries/x86_64-linux/gear.so" in z.namelist()
    with pytest.raises(ValueError, match="expected 2 or 3"):
        ps.export_fmu(cfg, str(tmp_path / "bad.fmu"), fmi_version=4)
    with pytest.raises(ps.ShimmyError, match="C identifier"):
        ps.export_fmu(cfg, str(tmp_path / "bad.fmu"), identifier="1gear")
    assert not (tmp_path / "bad.fmu").exists()


def test_samples_are_the_advance(examples):
    model = ps.Model(os.path.join(examples, "rg1.ini"))
    a, b = ps.Simulation(model), ps.Simulation(model)
    rows = a.advance(0.3, sample_step=1e-3)
    got = np.array([list(b.sample_at(k * 1e-3, 0.3).values()) for k in range(1, 301)])
    assert np.array_equal(got, rows)


def test_view_and_rates(examples):
    sim = ps.Simulation(ps.Model(os.path.join(examples, "rg1_landing.ini")))
    x = sim.ode_state
    assert sim.ode_names[:8] == ["x", "y", "gamma", "beta", "x_dot", "y_dot", "gamma_dot",
                                 "beta_dot"] and len(x) == 17
    sim.set_view(0.0, x)
    r = sim.rates()
    assert r[0] == x[4] and r[11] == x[13]  # der(x) = x_dot, der(delta) = delta_dot
    g = sim.event_indicators()
    assert len(g) == 3 and g[0] > 0  # sliding at touchdown
    assert not sim.event_update()


def test_python_airframe(examples):
    """The airframe in Python closing the loop through the strut force: within 0.5 % of the
    two-mass model's peak tyre load at 2.5e-4 s steps."""
    path = os.path.join(examples, "rg1_landing.ini")
    cfg = ps.Config(path)
    ref = ps.Simulation(ps.Model(cfg)).advance(0.3, sample_step=1e-4)
    N_ref = ref[:, ps.COLUMNS.index("N")].max()
    sim = ps.Simulation(ps.Model(cfg))
    ms, m_u, g = cfg["landing.landing_mass"], cfg["gear.mass"], 9.80665
    lift = cfg["landing.lift_ratio"] * (ms + m_u) * g
    z, vz, h, N = 0.0, -cfg["landing.landing_sink_speed"], 2.5e-4, 0.0
    for k in range(1200):
        sim.set_attachment(z, vz)
        out = sim.sample_at((k + 1) * h)
        vz += h * (lift - ms * g + out["strut_force"]) / ms
        z += h * vz
        N = max(N, out["N"])
    assert sim.driven and abs(N / N_ref - 1) < 5e-3
    sim.set_attachment(None, None)
    assert not sim.driven
