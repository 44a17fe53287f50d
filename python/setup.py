"""pyshimmy: the extension pyshimmy._lib is built by cffi against the installed libshimmy
(pkg-config shimmy); its version is the library's."""
import re
import subprocess

from setuptools import setup


def library_version():
    out = subprocess.run(["pkg-config", "--modversion", "shimmy"], check=True, text=True,
                         capture_output=True).stdout.strip()
    if not re.fullmatch(r"\d+\.\d+\.\d+", out):
        raise SystemExit("pyshimmy: pkg-config shimmy gave version %r" % out)
    return out


setup(version=library_version(), cffi_modules=["pyshimmy/_build.py:ffibuilder"])
