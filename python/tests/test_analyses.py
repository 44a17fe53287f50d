"""pyshimmy.sweep and pyshimmy.stability: the CLI's files and numbers, to the byte."""
import json
import os

import numpy as np
import pytest

import pyshimmy as ps


def test_sweep_equals_the_cli(cli, tmp_path, examples):
    ini = os.path.join(examples, "rg1.ini")
    vary = ["contact.f1=0.4:0.8:3", "contact.pressure=hertz,uniform"]
    sets = ["run.t_end=0.8"]
    rc, _, err = cli("sweep", ini, *[a for v in vary for a in ("--vary", v)], "--set", sets[0],
                     "--out", tmp_path / "cli", "--no-plot", "--jobs", "2")
    assert rc == 0, err
    r = ps.sweep(ini, vary, tmp_path / "py", overrides={"run.t_end": 0.8}, jobs=2)
    assert (tmp_path / "py" / "sweep.csv").read_bytes() == (tmp_path / "cli" / "sweep.csv").read_bytes()
    assert len(r) == 6 and r.report["cases"] == 6 and r.report["failed"] == 0
    assert list(r["contact.pressure"]) == ["hertz", "uniform"] * 3
    assert list(r["contact.f1"]) == [0.4, 0.4, 0.6, 0.6, 0.8, 0.8]
    assert list(r["status"]) == ["ok"] * 6
    one = ps.simulate(ini, {"run.t_end": 0.8, "contact.f1": 0.6, "contact.pressure": "uniform"})
    for k in ps.SUMMARY_KEYS:
        if k != "wall_seconds":
            assert r[k][3] == one.summary[k] or (np.isnan(r[k][3]) and np.isnan(one.summary[k])), k


def test_a_failing_case_is_a_result(cli, tmp_path):
    """a = 0.15 m and h = 12 1/m are each right on RG-1, together |h| a = 1.8 > 1: that
    case fails with its reason, the others run; the CLI writes the same file."""
    ini = tmp_path / "rg1.ini"
    ini.write_bytes(ps.Config().identity())
    vary = {"contact.semi_axis_a": [0.08, 0.15], "contact.rolling_h": [5, 12]}
    r = ps.sweep(ini, vary, tmp_path / "py", overrides={"run.t_end": 0.2})
    assert r.report["failed"] == 1 and list(r["status"][:3]) == ["ok"] * 3
    assert r["status"][3].startswith("configuration error") and "|h| a" in r["status"][3]
    assert np.isnan(r["spinup_time"][3]) and np.isnan(r["steps"][3])
    rc, _, err = cli("sweep", ini, "--vary", "contact.semi_axis_a=0.08,0.15", "--vary",
                     "contact.rolling_h=5,12", "--set", "run.t_end=0.2", "--out", tmp_path / "cli",
                     "--no-plot")
    assert rc == 0, err
    assert (tmp_path / "py" / "sweep.csv").read_bytes() == (tmp_path / "cli" / "sweep.csv").read_bytes()


def test_python_resumes_a_cli_sweep(cli, tmp_path, examples):
    """The journal's identity is the CLI's: a sweep the CLI began, Python finishes."""
    ini = os.path.join(examples, "rg1.ini")
    rc, _, err = cli("sweep", ini, "--vary", "run.speed=50,60", "--set", "run.t_end=0.3",
                     "--out", tmp_path, "--no-plot")
    assert rc == 0, err
    r = ps.sweep(ini, {"run.speed": [50, 60]}, tmp_path, overrides={"run.t_end": 0.3},
                 resume=True)
    assert r.report["journalled_before"] == 2 and r.report["run"] == 0
    with pytest.raises(ps.ConfigError):     # another base: the journal is not this sweep's
        ps.sweep(ini, {"run.speed": [50, 60]}, tmp_path, overrides={"run.t_end": 0.4},
                 resume=True)


def test_sweep_errors(tmp_path):
    with pytest.raises(ps.ConfigError) as e:
        ps.sweep(None, {"contact.f1": "0.4:0.8:x"})
    assert "0.4:0.8:x" in e.value.message
    with pytest.raises(ps.ConfigError) as e:
        ps.sweep(None, ["contact.f9=1,2"])
    assert "f9" in e.value.message
    short = ps.sweep(None, {"contact.f1": [0.5]}, overrides={"run.t_end": 0.01})
    assert short.directory is None and len(short) == 1    # a temporary directory, removed


def test_stability_equals_the_cli(cli, tmp_path):
    rc, out, err = cli("stability", "--speed", "5:80:76", "--map", "tyre.relaxation_length=0.2:0.5:4",
                       "--out", tmp_path / "cli", "--no-plot")
    assert rc == 0, err
    r = ps.stability(speed=(5, 80, 76), map="tyre.relaxation_length=0.2:0.5:4",
                     out=tmp_path / "py", plots=False)
    for name in ("eigenvalues.csv", "stability.json", "stability_map.csv", "stability_boundary.csv"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    with open(tmp_path / "cli" / "stability.json") as f:
        js = json.load(f)
    assert r.stable == js["stable"] and r.max_real_part == js["max_real_part"]
    assert r.speed_of_max == js["speed_of_max_real_part"]
    assert [m.max_real_part for m in r.map.results] == [v["max_real_part"] for v in js["map"]["values"]]
    assert r.speeds.shape == (76,) and r.re.shape == (76, r.re.shape[1])
    assert r.speeds[0] == 5.0 and r.speeds[-1] == 80.0
    assert r.map.key == "tyre.relaxation_length" and len(r.map.results) == 4
    assert list(r.map.values) == [0.2, 0.3, 0.4, 0.5]
    lines = (tmp_path / "cli" / "eigenvalues.csv").read_text().splitlines()
    assert lines[0] == "speed,branch,real,imag,frequency_hz,damping_ratio,mode"
    rows = [l.split(",") for l in lines[1:]]
    assert len(rows) == r.re.size
    for k, row in enumerate(rows):   # speed by speed, branch by branch
        i, j = divmod(k, r.re.shape[1])
        assert float(row[0]) == r.speeds[i] and int(row[1]) == j
        assert (float(row[2]), float(row[3])) == (r.re[i, j], r.im[i, j])
        assert row[6] == ps.MODES[r.mode[i, j]]


def test_eigenvalues_against_the_analysis():
    r = ps.stability(speed="10:20:11")
    e = ps.eigenvalues(V=10.0)
    assert sorted(e["re"]) == sorted(r.re[0])
    assert np.all(np.diff(e["re"]) <= 0)       # sorted by decreasing real part
    assert r.max_real_part == max(np.max(r.re), r.max_real_part)


def test_an_unstable_gear_has_its_critical_speed(examples):
    r = ps.stability(os.path.join(examples, "somieski.ini"))
    assert not r.stable and r.critical
    c = r.critical[0]
    assert c["mode"] in ps.MODES and c["speed"] > 0 and isinstance(c["destabilising"], bool)
    # just past a destabilising crossing some real part is positive
    k = int(np.searchsorted(r.speeds, c["speed"]))
    if c["destabilising"] and k + 1 < len(r.speeds):
        assert np.max(r.re[k + 1]) > 0


def test_stability_input_errors():
    with pytest.raises(ValueError):
        ps.stability(speed=(10, 5, 3))
    with pytest.raises(ValueError):
        ps.stability(speed="1:2")
    with pytest.raises(ps.ConfigError):
        ps.stability(map="tyre.nope=1:2:3")
