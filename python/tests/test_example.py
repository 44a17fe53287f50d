"""examples/rg1_figures.py runs and writes whole figures of the numbers simulate gives."""
import os
import subprocess
import sys

import pytest

import pyshimmy as ps

from conftest import REPO


def test_rg1_figures(tmp_path):
    pytest.importorskip("matplotlib")
    p = subprocess.run([sys.executable, os.path.join(REPO, "examples", "rg1_figures.py"),
                        str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    r = ps.simulate()
    assert "spin-up time              %.6f s" % r.spinup_time in p.stdout
    assert "max |n_y|                 %.4f g" % r.summary["max_abs_ny_g"] in p.stdout
    names = ("touchdown.png", "accelerations.png", "f1_effect.png", "limit_surface.png",
             "contact_curves.png", "root_locus.png")
    for name in names:
        data = (tmp_path / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[-12:-4] == b"\0\0\0\0IEND", name
        assert str(tmp_path / name) in p.stdout
