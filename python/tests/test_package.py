"""The package itself: its version is the library's, every public name is documented."""
import inspect

import pyshimmy as ps


def test_version_is_the_librarys():
    assert ps.__version__ == ps.library_version()


def test_every_public_name_has_a_docstring():
    missing = []
    for name in ps.__all__:
        obj = getattr(ps, name)
        if isinstance(obj, (tuple, str, int, float)):
            continue  # constants: described in the module docstring and docs/python.md
        if not (inspect.getdoc(obj) or "").strip():
            missing.append(name)
        if inspect.isclass(obj):
            for attr, member in vars(obj).items():
                if attr.startswith("_") or not (callable(member) or isinstance(member, property)):
                    continue
                if not (inspect.getdoc(member) or "").strip():
                    missing.append("%s.%s" % (name, attr))
    assert not missing, "no docstring: " + ", ".join(missing)
