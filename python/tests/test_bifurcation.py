"""pyshimmy.bifurcation: `shimmy bifurcation`'s numbers to the last digit and its files to the
byte; the closed forms of the Hopf normal form; the library's errors."""
import csv
import glob
import json
import math
import os
import tempfile

import numpy as np
import pytest

import pyshimmy as ps

NORMAL_FORM = "[normal_form]\nmu = -1\nomega = 2\n"


def points(r, kind, type_):
    return [k for k in range(len(r)) if r.kind[k] == kind and r.type[k] == type_]


def same(text, value):
    """A number of the CSV (written to read back exactly) is the array's, sign of zero too."""
    x, v = float(text), float(value)
    if math.isnan(x) or math.isnan(v):
        return math.isnan(x) and math.isnan(v)
    return x == v and math.copysign(1, x) == math.copysign(1, v)


def close(a, b):
    """Equal structures, numbers to 1e-15: cJSON prints a double with 15 digits when they read
    back within DBL_EPSILON of it (not always to the bit), 17 otherwise."""
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(close(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(map(close, a, b))
    if isinstance(a, (int, float)) and not isinstance(a, bool):
        return isinstance(b, (int, float)) and not isinstance(b, bool) and \
            math.isclose(a, b, rel_tol=1e-15, abs_tol=0)
    return a == b


def assert_csv_is(path, r):
    """Every column of bifurcation.csv against the result's arrays."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    assert len(body) == len(r) > 0
    p2 = r.parameters[1] if len(r.parameters) > 1 else "p2"
    assert header[:8] == ["branch", "kind", "type", "stable", r.parameters[0], p2, "period", "norm"]
    col = {name: [row[j] for row in body] for j, name in enumerate(header)}
    assert [int(t) for t in col["branch"]] == r.branch.tolist()
    assert [int(t) for t in col["stable"]] == r.stable.tolist()
    assert col["kind"] == r.kind and col["type"] == r.type
    arrays = {r.parameters[0]: r.p1, p2: r.p2, "period": r.period, "norm": r.norm}
    for i, s in enumerate(r.states):
        arrays[s], arrays["amplitude_" + s] = r.state[:, i], r.amplitude[:, i]
        arrays["re_%d" % i] = r.multipliers[:, i].real
        arrays["im_%d" % i] = r.multipliers[:, i].imag
    assert sorted(arrays) == sorted(header[4:])
    for name, values in arrays.items():
        bad = [k for k, (t, v) in enumerate(zip(col[name], values)) if not same(t, v)]
        assert not bad, "%s differs at rows %s" % (name, bad[:5])


def test_normal_form_closed_forms():
    """r' = mu r - r^3, theta' = 2: the Hopf point at mu = 0, the cycle of radius sqrt(mu)
    and period pi, stable, with the Floquet multipliers 1 and exp(-2 mu pi)."""
    before = set(glob.glob(os.path.join(tempfile.gettempdir(), "pyshimmy-bifurcation-*")))
    cfg = ps.Config.from_string(NORMAL_FORM)
    r = ps.bifurcation(cfg, ("normal_form.mu", -1, 1), at=[0.25])
    assert r.model == "normal_form" and r.parameters == ["normal_form.mu"]
    assert r.states == ["x", "y"]
    assert [b["kind"] for b in r.branches] == ["equilibria", "cycles"]
    assert all(b["ended"] and b["message"] == "" for b in r.branches)
    hb = points(r, "equilibria", "HB")
    assert len(hb) == 1
    # AUTO locates special points to its EPSS (default 1e-7 of the step): 2.8e-9 here
    assert abs(r.p1[hb[0]]) < 1e-8
    assert abs(r.period[hb[0]] - math.pi) < 1e-9
    assert r.branches[1]["from_point"] == hb[0]
    uz = points(r, "cycles", "UZ")
    assert len(uz) == 1
    k = uz[0]
    assert abs(r.p1[k] - 0.25) < 1e-8 and r.stable[k] == 1
    assert np.all(np.abs(r.amplitude[k] - 0.5) < 1e-5 * 0.5)
    assert abs(r.period[k] - math.pi) < 1e-5 * math.pi
    m = sorted(r.multipliers[k].real)
    assert abs(m[1] - 1) < 1e-4 and abs(m[0] - math.exp(-2 * 0.25 * math.pi)) < 2e-4
    # the steady states: eigenvalues mu +- 2i, stable below mu = 0
    eq = [j for j in range(len(r)) if r.kind[j] == "equilibria"]
    assert np.all(np.abs(r.multipliers[eq, 0].real - r.p1[eq]) < 1e-9)
    assert np.all(np.abs(np.abs(r.multipliers[eq, 0].imag) - 2) < 1e-9)
    assert all(r.stable[j] == (r.p1[j] < 0) for j in eq if abs(r.p1[j]) > 1e-6)
    # the configuration text went to a temporary file, removed after
    assert set(glob.glob(os.path.join(tempfile.gettempdir(), "pyshimmy-bifurcation-*"))) == before
    # a tighter EPSS reaches AUTO: the Hopf point moves onto mu = 0
    tight = ps.bifurcation(cfg, "normal_form.mu=-1:1", at=[0.25], auto={"EPSS": 1e-9})
    hb = points(tight, "equilibria", "HB")
    assert len(hb) == 1 and abs(tight.p1[hb[0]]) < 1e-9
    assert tight.p1[hb[0]] != r.p1[points(r, "equilibria", "HB")[0]]


def test_nosegear_equals_the_cli(cli, tmp_path, examples):
    ini = os.path.join(examples, "nosegear.ini")
    rc, out, err = cli("bifurcation", ini, "--param", "nosegear.speed=0.5:100", "--out",
                       tmp_path / "cli", "--no-plot")
    assert rc == 0, err
    r = ps.bifurcation(ini, "nosegear.speed=0.5:100", out=tmp_path / "py", plots=False)
    assert r.model == "nosegear" and r.grid is None and r.auto_seconds > 0
    assert_csv_is(tmp_path / "cli" / "bifurcation.csv", r)
    assert (tmp_path / "py" / "bifurcation.csv").read_bytes() == \
        (tmp_path / "cli" / "bifurcation.csv").read_bytes()
    assert not (tmp_path / "py" / "bifurcation.png").exists()
    with open(tmp_path / "cli" / "bifurcation.json") as f:
        want = json.load(f)
    with open(tmp_path / "py" / "bifurcation.json") as f:
        got = json.load(f)
    assert got["special_points"] == want["special_points"]
    assert len(want["special_points"]) == 5 and close(r.special_points(), want["special_points"])
    assert got["branches"] == want["branches"]
    assert [{"kind": b["kind"], "from_point": b["from_point"], "points": b["count"],
             "ended": b["ended"], "message": b["message"]} for b in r.branches] == want["branches"]
    assert want["states"] == r.states and want["model"] == r.model
    assert got["run"]["config"] == ini and "command" not in got["run"]
    # the two Hopf points the CLI prints, and the cycles between them
    hb = points(r, "equilibria", "HB")
    assert len(hb) == 2
    for k in hb:
        assert "HB on the equilibria at nosegear.speed = %.9g," % r.p1[k] in out
    assert [b["kind"] for b in r.branches] == ["equilibria", "cycles", "cycles"]
    cyc = [k for k in range(len(r)) if r.kind[k] == "cycles"]
    assert np.all(r.amplitude[cyc] >= 0) and np.all(np.isfinite(r.period[cyc]))
    assert abs(r.amplitude[cyc, 0].max() - 0.1172) < 1e-4   # the largest: 6.72 deg of torsion


def test_two_parameters_equal_the_cli(cli, tmp_path, examples):
    """With p2 (given HI first: the CLI's order LO:HI is taken either way): the curves and
    the stability grid, the CLI's to the bit."""
    ini = os.path.join(examples, "nosegear.ini")
    rc, _, err = cli("bifurcation", ini, "--param", "nosegear.speed=0.5:100", "--param2",
                     "nosegear.vertical_load=10000:120000", "--no-cycles", "--out",
                     tmp_path / "cli", "--no-plot")
    assert rc == 0, err
    r = ps.bifurcation(ini, ("nosegear.speed", 0.5, 100),
                       ("nosegear.vertical_load", 120000, 10000), cycles=False,
                       out=tmp_path / "py", plots=False)
    assert r.parameters == ["nosegear.speed", "nosegear.vertical_load"]
    assert "cycles" not in r.kind and "hopf_curve" in r.kind
    assert_csv_is(tmp_path / "cli" / "bifurcation.csv", r)
    for name in ("bifurcation.csv", "bifurcation_grid.csv"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    g = r.grid
    assert g["max_real"].shape == (len(g["p1"]), len(g["p2"])) == (81, 61)
    with open(tmp_path / "cli" / "bifurcation_grid.csv") as f:
        rows = [line.strip().split(",") for line in f][1:]
    assert len(rows) == g["max_real"].size
    for row, (i, j) in zip(rows, np.ndindex(*g["max_real"].shape)):
        assert same(row[0], g["p1"][i]) and same(row[1], g["p2"][j])
        assert same(row[2], g["max_real"][i, j])


def test_errors_are_the_librarys(cli, examples):
    ini = os.path.join(examples, "nosegear.ini")
    cases = [  # (CLI arguments, the same in Python, a piece of the message)
        ([ini, "--param", "nosegear.foo=1:2"], dict(config=ini, param="nosegear.foo=1:2"),
         "[nosegear] has no key 'foo'"),
        ([ini, "--param", "nosegear.speed=0.5:100", "--auto", "NTST=1"],
         dict(config=ini, param="nosegear.speed=0.5:100", auto=["NTST=1"]),
         "AUTO constant NTST = '1': expected a whole number in 2..10000"),
        (["--param", "run.speed=1:100"], dict(param=("run.speed", 1, 100)),
         "the gear has both [tyre] and [contact]: expected --model classical"),
    ]
    for args, kw, piece in cases:
        with pytest.raises(ps.ShimmyError) as e:
            ps.bifurcation(**kw)
        assert piece in e.value.message and e.value.status_name == "EINVAL"
        rc, _, err = cli("bifurcation", *args, "--out", os.devnull)
        assert rc == 2 and err.strip() == "shimmy bifurcation: " + e.value.message
    with pytest.raises(ps.ConfigError) as e:
        ps.bifurcation(ini, "nosegear.speed=0.5:100", overrides={"nosegear.foo": 1})
    assert "unknown key 'foo'" in e.value.message and e.value.key == "nosegear.foo"
    with pytest.raises(ps.ShimmyError) as e:
        ps.bifurcation(ini, "nosegear.speed=0.5:100", model="bogus")
    assert "model 'bogus'" in e.value.message
    with pytest.raises(ValueError):
        ps.bifurcation(ini, "nosegear.speed=0.5")
    with pytest.raises(ValueError):
        ps.bifurcation(ini, "nosegear.speed=0.5:100", at=range(9))
    with pytest.raises(TypeError):
        ps.bifurcation(ini)


def test_overrides_and_the_stability_analysis(examples):
    """Somieski's caster with a saturating tyre: the Hopf point is the classical analysis's
    critical speed (the same linearisation), and the override reaches AUTO's program."""
    ini = os.path.join(examples, "somieski.ini")
    over = {"tyre.side_force_limit": 44000}
    r = ps.bifurcation(ini, "run.speed=1:100", model="classical", overrides=over, at=[20])
    st = ps.stability(ini, overrides=over)
    hb = points(r, "equilibria", "HB")
    crossings = [c for c in st.critical if c["destabilising"]]
    assert len(hb) == 1 and len(crossings) == 1
    v, want = r.p1[hb[0]], crossings[0]["speed"]
    assert abs(v - want) < 1e-6 * want, (v, want)
    f = crossings[0]["frequency_hz"]
    assert abs(1 / r.period[hb[0]] - f) < 1e-6 * f
    # the saturation sizes the cycles (without it the model is linear, and the branch of
    # cycles runs out of steps): 0.515 rad of torsion at 20 m/s (docs/bifurcation.md)
    assert r.states[0] == "gamma" and r.branches[1]["ended"]
    uz = points(r, "cycles", "UZ")
    assert len(uz) == 1 and r.stable[uz[0]] == 1 and abs(r.amplitude[uz[0], 0] - 0.515) < 1e-3
    cfg = ps.Config(ini)
    cfg.update(over)
    again = ps.bifurcation(cfg, "run.speed=1:100", model="classical", at=[20])
    assert np.array_equal(again.amplitude, r.amplitude) and np.array_equal(again.p1, r.p1)
