"""pyshimmy.Config: keys by name, the CLI's checks and messages, batches of overrides."""
import math
import os

import pytest

import pyshimmy as ps


def test_rg1_is_the_example_file(examples):
    a, b = ps.Config(), ps.Config(os.path.join(examples, "rg1.ini"))
    assert a == b and a.fingerprint == b.fingerprint
    assert a.sections == ("contact", "gear", "run", "tyre")
    assert b.source.endswith("rg1.ini")


def test_values_by_name():
    c = ps.Config()
    assert c["contact.f1"] == 0.6 and c["contact_f1"] == 0.6
    assert c["gear.alpha_deg"] == 5.0          # degrees as the file writes them
    assert c["contact.method"] == "table"       # a choice by its name
    assert c["tyre.speed_count"] == 400 and isinstance(c["tyre.speed_count"], int)
    assert c["contact.load_table"] == []        # a table not given
    with pytest.raises(ps.ShimmyError) as e:
        c["contact.f9"]
    assert "has no key 'f9'" in str(e.value)


def test_every_key_reads_back_through_its_own_text():
    """Setting each key to the value it reads as leaves the configuration equal: get and
    set agree for every type (numbers exactly, degrees, choices, integers)."""
    c = ps.Config()
    before = c.fingerprint
    for name in c.keys():
        value = c[name]
        if isinstance(value, float) and math.isnan(value) or value == []:
            continue  # not given (damping given as zeta, no table): nothing to write back
        key = next(k for k in ps.keys() if k.name == name)
        if value == key.min and key.min_excluded:
            continue  # an optional key not given reads 0, outside its range (a rise time)
        if name.startswith("gear.k_d"):
            continue  # RG-1 gives damping as zeta: setting the coefficient replaces it
        if name == "contact.pressure_exponent":
            continue  # only with pressure = power (a rule of the batch)
        c.update({name: value})
        assert c.fingerprint == before, name


def test_set_and_table_round_trip():
    c = ps.Config()
    c["contact.f1"] = 0.1 + 0.2                  # not a short decimal: must stay exact
    assert c["contact.f1"] == 0.1 + 0.2
    c.update({"contact.load": "table", "contact.load_table": [(0.0, 0.0), (0.05, 1e4)]})
    assert c["contact.load_table"] == [(0.0, 0.0), (0.05, 1e4)]
    assert c["contact.load"] == "table"


def test_override_error_is_the_clis(cli):
    c = ps.Config()
    with pytest.raises(ps.ConfigError) as e:
        c.update({"contact.f1": "zero"})
    rc, _, err = cli("simulate", "--set", "contact.f1=zero", "--no-plot", "--out", "unused")
    assert rc == 2
    assert err.strip() == "shimmy simulate: " + e.value.message
    assert e.value.key == "contact.f1" and e.value.file is None and e.value.line is None
    assert e.value.status == ps.lib.SHIMMY_ECONFIG and e.value.status_name == "ECONFIG"
    assert c["contact.f1"] == 0.6                # unchanged on error


def test_file_error_carries_file_line_key(tmp_path, cli, examples):
    text = open(os.path.join(examples, "rg1.ini")).read().replace("f1 = 0.6", "f1 = -1")
    path = tmp_path / "bad.ini"
    path.write_text(text)
    line = 1 + text.splitlines().index(next(l for l in text.splitlines() if l.startswith("f1 = -1")))
    with pytest.raises(ps.ConfigError) as e:
        ps.Config(path)
    assert (e.value.file, e.value.line, e.value.key) == (str(path), line, "contact.f1")
    rc, _, err = cli("simulate", path, "--no-plot", "--out", tmp_path / "out")
    assert rc == 2 and err.strip() == "shimmy simulate: " + e.value.message
    assert isinstance(e.value, ValueError)       # a ConfigError is a ValueError too


def test_unknown_key_and_section_in_a_file():
    with pytest.raises(ps.ConfigError) as e:
        ps.Config.from_string("[contact]\npressure = hertz\nrolling_h = 0\nregularisation = 0\n"
                              "semi_axis_a = 0.1\nsemi_axis_b = 0.1\nf1 = 0.5\nf2 = 0.5\n"
                              "normal_load = 1\nfrobnicate = 1\n", "mem.ini")
    assert (e.value.file, e.value.line, e.value.key) == ("mem.ini", 10, "contact.frobnicate")
    with pytest.raises(ps.ConfigError) as e:
        ps.Config.from_string("[wheel]\nx = 1\n", "w.ini")
    # the line of its first key (the library's rule: an empty unknown section, its header)
    assert e.value.file == "w.ini" and e.value.line == 2 and e.value.key is None
    assert "unknown section [wheel]" in e.value.message


def test_batch_order_does_not_matter():
    """A ramp needs its rise time: set together, in either order, it is accepted."""
    ramp = {"contact.load": "ramp", "contact.load_rise_time": 0.05, "contact.load_initial": 0.0}
    a, b = ps.Config(), ps.Config()
    a.update(ramp)
    b.update(dict(reversed(list(ramp.items()))))
    assert a == b and a["contact.load"] == "ramp"
    c = ps.Config()
    with pytest.raises(ps.ConfigError) as e:
        c.update({"contact.load": "ramp"})
    assert e.value.key == "contact.load" and "load_rise_time" in e.value.message
    assert c["contact.load"] == "constant"


def test_keyword_names():
    c = ps.Config()
    c.update(f1=0.7, run_speed=60)
    assert c["contact.f1"] == 0.7 and c["run.speed"] == 60.0
    with pytest.raises(ps.ConfigError, match="unknown key 'nope'"):
        c.update(nope=1)
    with pytest.raises(TypeError):
        c.update({"contact.f1": object()})
    with pytest.raises(TypeError):
        c.update({"contact.f1": True})


def test_nan_and_infinity_are_refused():
    c = ps.Config()
    for bad in (float("nan"), float("inf")):
        with pytest.raises(ps.ConfigError) as e:
            c["contact.f1"] = bad
        assert e.value.key == "contact.f1"


def test_registry():
    keys = ps.keys()
    assert len(keys) == ps.lib.shimmy_param_count() and len({k.name for k in keys}) == len(keys)
    f1 = next(k for k in keys if k.name == "contact.f1")
    assert f1.type == "real" and f1.min == 0 and f1.min_excluded and f1.description
    method = next(k for k in keys if k.name == "contact.method")
    assert method.choices == ps.METHODS


def test_contains():
    som = ps.Config.from_string("[contact]\npressure = hertz\nrolling_h = 0\nregularisation = 0\n"
                                "semi_axis_a = 0.1\nsemi_axis_b = 0.1\nf1 = 0.5\nf2 = 0.5\n"
                                "normal_load = 1\n")
    assert "contact.f1" in som and "f1" in som and "contact_f1" in som
    assert "gear.mass" not in som and "contact.f9" not in som and "nope" not in som


def test_copy_is_independent():
    a = ps.Config()
    b = a.copy()
    b["contact.f1"] = 0.9
    assert a["contact.f1"] == 0.6 and b["contact.f1"] == 0.9 and a != b


def test_missing_file():
    with pytest.raises(ps.ShimmyError) as e:
        ps.Config("/nonexistent/gear.ini")
    assert e.value.status_name == "EIO" and "/nonexistent/gear.ini" in e.value.message


def test_sections_and_missing_ones(cli, tmp_path, examples):
    """A file without [contact] (a stability-only gear) loads; a touchdown of it is refused
    with the CLI's message, naming the first missing section."""
    som = ps.Config(os.path.join(examples, "somieski.ini"))
    assert "contact" not in som.sections and "tyre" in som.sections
    with pytest.raises(ps.ConfigError) as e:
        ps.simulate(som)
    rc, _, err = cli("simulate", os.path.join(examples, "somieski.ini"), "--no-plot",
                     "--out", tmp_path)
    assert rc == 2 and err.strip() == "shimmy simulate: " + e.value.message
    assert e.value.file == som.source and e.value.key is None
    ps.stability(som)  # what it is for


def test_section_key_keywords_get_the_librarys_message(cli):
    with pytest.raises(ps.ConfigError) as e:
        ps.Config().update(contact_f9=1)
    rc, _, err = cli("simulate", "--set", "contact.f9=1", "--no-plot", "--out", "unused")
    assert rc == 2 and err.strip() == "shimmy simulate: " + e.value.message
    assert e.value.key == "contact.f9"
