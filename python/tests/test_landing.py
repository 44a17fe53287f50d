"""The landing impact from Python: the CLI's files and numbers to the last digit, the strut and
tyre columns and states, the loads of a sweep."""
import csv
import json
import math
import os

import numpy as np
import pytest

import pyshimmy as ps

from conftest import read_csv_floats


@pytest.fixture(scope="module")
def landing(examples):
    return os.path.join(examples, "rg1_landing.ini")


def test_equals_the_cli(cli, tmp_path, landing):
    out = tmp_path / "cli"
    rc, stdout, err = cli("simulate", landing, "--set", "run.t_end=0.5", "--out", out)
    assert rc == 0, err
    assert "spin-up drag" in stdout and "spring-back drag" in stdout
    for png in ("touchdown.png", "accelerations.png", "loads.png", "strut.png"):
        with open(out / png, "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n", png
    header, rows = read_csv_floats(out / "timeseries.csv")
    r = ps.simulate(landing, {"run.t_end": 0.5})
    assert tuple(header) == r.columns == ps.COLUMNS
    assert np.array_equal(r.data, np.array(rows))
    with open(out / "summary.json") as f:
        summary = json.load(f)
    for k in ps.SUMMARY_KEYS:
        if k != "wall_seconds":
            want = summary[k]
            assert (want is None and math.isnan(r.summary[k])) or want == r.summary[k], k
    assert r.summary["liftoffs"] == 1 and r.summary["bottomings"] == 0
    mine = tmp_path / "py"
    r.write(mine)
    for name in ("timeseries.csv", "loads.png", "strut.png"):
        with open(out / name, "rb") as a, open(mine / name, "rb") as b:
            assert a.read() == b.read(), name
    # the columns say what the summary says
    assert r.stroke.max() == pytest.approx(r.summary["max_stroke"], rel=1e-3)
    assert r.N.max() == pytest.approx(r.summary["max_N"], rel=1e-4)


def test_simulation_states_and_inputs(landing):
    sim = ps.Simulation(landing)
    assert sim.state_names == ps.STATE and len(sim.state) == 12
    assert set(sim.columns) == set(ps.COLUMNS)
    sim.advance(0.05)
    st = sim.state
    assert st[8] > 0 and st[9] > 0  # the tyre deflected, the strut compressing
    assert sim.N == sim.output("N") > 0
    with pytest.raises(ps.ShimmyError):
        sim.N = 1e4
    rows = sim.advance(0.06, sample_step=1e-3)
    assert rows.shape == (10, len(ps.COLUMNS))
    other = ps.Simulation(landing)
    other.reset_state(0.05, st)
    assert np.array_equal(other.state, st)
    with pytest.raises(ValueError):
        other.reset_state(0.0, st[:8])
    saved = sim.save()
    sim.advance(0.3)
    other.restore(saved)
    other.advance(0.3)
    assert np.array_equal(other.state, sim.state)


def test_landing_sweep_loads(tmp_path, landing):
    d = tmp_path / "cs"
    ps.sweep(landing, {"landing.weight": "landing,takeoff", "contact.f1": "0.4,0.8"},
             out=d, overrides={"run.t_end": 0.4}, plots=True, progress=False)
    with open(d / "design_loads.csv") as f:
        design = list(csv.DictReader(f))
    assert [row["load"] for row in design][:3] == [
        "vertical", "spin-up drag (rearward)", "spring-back drag (forward)"]
    with open(d / "sweep.csv") as f:
        cases = list(csv.DictReader(f))
    top = max(float(c["spinup_drag"]) for c in cases)
    spin = design[1]
    named = cases[int(spin["case"])]
    assert float(spin["value_N"]) == float(named["spinup_drag"]) >= top * (1 - 1e-6)
    assert spin["contact.f1"] == "0.8"
    assert os.path.getsize(d / "loads_envelope.png") > 1000
