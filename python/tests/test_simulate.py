"""pyshimmy.simulate: the CLI's time series and summary to the last digit."""
import json
import math
import os

import numpy as np
import pytest

import pyshimmy as ps

from conftest import read_csv_floats


def same_number(a, b):
    return (a is None and math.isnan(b)) or a == b


def run_cli(cli, tmp_path, *args):
    out = tmp_path / "cli"
    rc, _, err = cli("simulate", *args, "--no-plot", "--out", out)
    assert rc == 0, err
    with open(out / "summary.json") as f:
        summary = json.load(f)
    header, rows = read_csv_floats(out / "timeseries.csv")
    return out, summary, header, np.array(rows)


@pytest.mark.parametrize("sets", [(), ("contact.f1=0.8", "run.speed=55"),
                                  ("contact.load=ramp", "contact.load_initial=2000",
                                   "contact.load_rise_time=0.1", "contact.method=exact",
                                   "run.t_end=0.5")])
def test_equals_the_cli(cli, tmp_path, sets):
    args = [a for s in sets for a in ("--set", s)]
    out, summary, header, rows = run_cli(cli, tmp_path, *args)
    r = ps.simulate(None, dict(s.split("=") for s in sets))
    assert tuple(header) == ps.COLUMNS[:len(header)] == r.columns
    assert len(header) == 25  # a given load: no strut or tyre columns
    assert r.data.shape == rows.shape and np.array_equal(r.data, rows)
    for k in ps.SUMMARY_KEYS:
        if k != "wall_seconds":
            assert same_number(summary[k], r.summary[k]), k
    # and the files the package writes are the CLI's, byte for byte
    r.write(tmp_path / "py", plots=False)
    assert (tmp_path / "py" / "timeseries.csv").read_bytes() == (out / "timeseries.csv").read_bytes()
    with open(tmp_path / "py" / "summary.json") as f:
        mine = json.load(f)
    for d in (mine, summary):
        d.pop("wall_seconds")
        d["run"].pop("command")
    assert mine == summary


def test_rg1_figures():
    """RG-1's closed forms (docs/model.md): n_x at touchdown = f1 N / (m g)."""
    r = ps.simulate()
    c = r.config
    assert r.summary["max_abs_nx_g"] == pytest.approx(
        c["contact.f1"] * c["contact.normal_load"] / (c["gear.mass"] * 9.80665), rel=1e-9)
    assert 0.70 < r.spinup_time < 0.72
    assert r.t[0] == 0.0 and r.t[-1] == c["run.t_end"]
    # peaks are taken over every integrator step, the rows sample them
    assert 0.95 * r.summary["max_abs_ny_g"] < np.max(np.abs(r.n_y)) <= r.summary["max_abs_ny_g"]
    assert np.shares_memory(r["n_y"], r.data)   # views, no copies
    with pytest.raises(KeyError):
        r["nope"]


def test_keywords_equal_dict():
    a = ps.simulate(f1=0.7, run_t_end=0.3)
    b = ps.simulate(overrides={"contact.f1": 0.7, "run.t_end": 0.3})
    assert np.array_equal(a.data, b.data)


def test_config_objects_and_files(examples):
    c = ps.Config(os.path.join(examples, "rg1.ini"))
    c["run.t_end"] = 0.2
    a = ps.simulate(c)
    assert c["run.t_end"] == 0.2 and a.t[-1] == 0.2
    b = ps.simulate(os.path.join(examples, "rg1.ini"), {"run.t_end": 0.2})
    assert np.array_equal(a.data, b.data)


def test_data_outlives_the_result():
    col = ps.simulate(run_t_end=0.1).n_y
    import gc
    gc.collect()
    junk = [np.ones(1000) for _ in range(1000)]
    assert col.shape == (201,) and np.all(np.isfinite(col)) and col[0] == 0.0
    del junk


def test_missing_section(cli, tmp_path):
    text = ps.Config().identity().decode()
    gearless = text[:text.index("[gear]")] + text[text.index("[contact]"):]
    (tmp_path / "nogear.ini").write_text(gearless)
    with pytest.raises(ps.ConfigError) as e:
        ps.simulate(tmp_path / "nogear.ini")
    rc, _, err = cli("simulate", tmp_path / "nogear.ini", "--no-plot", "--out", tmp_path / "o")
    assert rc == 2 and err.strip() == "shimmy simulate: " + e.value.message


def test_pandas():
    pandas = pytest.importorskip("pandas")
    df = ps.simulate(run_t_end=0.05).to_pandas()
    assert isinstance(df, pandas.DataFrame) and list(df.columns) == list(r.columns)


def test_plots_are_the_clis(cli, tmp_path):
    rc, _, err = cli("simulate", "--out", tmp_path / "cli")
    assert rc == 0, err
    ps.simulate().write(tmp_path / "py")
    for png in ("touchdown.png", "accelerations.png"):
        assert (tmp_path / "py" / png).read_bytes() == (tmp_path / "cli" / png).read_bytes(), png
