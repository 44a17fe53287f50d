"""pyshimmy.Config: a gear configuration (an INI file of docs/config.md), every key by name."""
import numbers
import os

from ._core import ConfigError, check, ffi, lib, new_error

__all__ = ["Config", "keys", "Key"]

_NEEDS = {"contact": lib.SHIMMY_NEED_CONTACT, "gear": lib.SHIMMY_NEED_GEAR,
          "run": lib.SHIMMY_NEED_RUN, "tyre": lib.SHIMMY_NEED_TYRE}
_TYPES = {lib.SHIMMY_PARAM_REAL: "real", lib.SHIMMY_PARAM_DEGREES: "degrees",
          lib.SHIMMY_PARAM_INTEGER: "integer", lib.SHIMMY_PARAM_CHOICE: "choice",
          lib.SHIMMY_PARAM_TABLE: "table"}


def _text(p):
    return ffi.string(p).decode() if p != ffi.NULL else ""


class Key:
    """One configuration key of the library's registry: `name` ("section.key"), `section`,
    `key`, `type` ("real", "degrees", "integer", "choice", "table"), `unit`, `description`,
    `min`, `max` (with `min_excluded`, `max_excluded`), `required`, `choices`."""

    __slots__ = ("name", "section", "key", "type", "unit", "description", "min", "max",
                 "min_excluded", "max_excluded", "required", "choices")

    def __init__(self, p):
        self.name, self.section, self.key = _text(p.name), _text(p.section), _text(p.key)
        self.type = _TYPES[p.type]
        self.unit, self.description = _text(p.unit), _text(p.description)
        self.min, self.max = p.min, p.max
        self.min_excluded, self.max_excluded = bool(p.min_excluded), bool(p.max_excluded)
        self.required = bool(p.required)
        choices = []
        if p.choices != ffi.NULL:
            i = 0
            while p.choices[i] != ffi.NULL:
                choices.append(_text(p.choices[i]))
                i += 1
        self.choices = tuple(choices)

    def __repr__(self):
        return "Key(%r, %s, unit=%r)" % (self.name, self.type, self.unit)


_KEYS = tuple(Key(lib.shimmy_param_at(i)) for i in range(lib.shimmy_param_count()))
_BY_NAME = {k.name: k for k in _KEYS}


def keys():
    """Every configuration key (the registry `shimmy keys` prints), in file order."""
    return _KEYS


def resolve_key(name):
    """"section.key", "section_key" or a bare "key" found in one section only."""
    if name in _BY_NAME or "." in name:
        return name  # an unknown "section.key" gets the library's own message
    section, _, rest = name.partition("_")
    if rest and section in _NEEDS:
        return "%s.%s" % (section, rest)  # unknown: the library says so, as for --set
    found = [k.name for k in _KEYS if k.key == name]
    if len(found) == 1:
        return found[0]
    if found:
        raise ConfigError(lib.SHIMMY_ECONFIG, "key '%s' is in several sections: expected one of %s"
                          % (name, ", ".join(found)))
    raise ConfigError(lib.SHIMMY_ECONFIG, "unknown key '%s': expected SECTION.KEY (for example "
                      "contact.f1), SECTION_KEY or a key of one section" % name)


def format_value(value):
    """A Python value as the text of a file: numbers exactly (shortest round trip), tables
    as "x:y, x:y", text as given."""
    if isinstance(value, str):
        return value
    if isinstance(value, bool):
        raise TypeError("a configuration value is a number, a name or a table, not %r" % value)
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    try:
        pairs = [(float(x), float(y)) for x, y in value]
    except (TypeError, ValueError):
        raise TypeError("a configuration value is a number, a name or a table of (x, y) "
                        "pairs, not %r" % (value,)) from None
    return ", ".join("%r:%r" % p for p in pairs)


class Config:
    """A gear configuration: what one INI file describes (docs/config.md).

    Config()                     the reference gear RG-1 (examples/rg1.ini, compiled in)
    Config("gear.ini")           a file (its sections checked when a run needs them)
    Config.from_string(text)     text in memory
    cfg["contact.f1"]            a key's value: float, int, a choice's name, a table's pairs
    cfg["contact.f1"] = 0.8      set it with the CLI's checks and messages (ConfigError)
    cfg.update({...}, f1=0.8)    several at once, as one batch like the CLI's --set list
    """

    def __init__(self, path=None):
        self._cfg = ffi.new("shimmy_config *")
        self._sets = []
        err = new_error()
        if path is None:
            check(lib.shimmy_config_rg1(self._cfg, err), err)
            self._text = ffi.string(lib.shimmy_config_rg1_text())
            self._path = None
        else:
            path = os.fsdecode(path)
            check(lib.shimmy_config_load(os.fsencode(path), 0, self._cfg, err), err)
            with open(path, "rb") as f:
                self._text = f.read()
            self._path = path

    @classmethod
    def from_string(cls, text, name="<string>"):
        """A configuration from INI text; `name` stands for the file in messages."""
        self = cls.__new__(cls)
        self._cfg = ffi.new("shimmy_config *")
        self._sets = []
        err = new_error()
        check(lib.shimmy_config_load_string(text.encode(), name.encode(), 0, self._cfg, err), err)
        self._text, self._path = text.encode(), None
        return self

    @classmethod
    def rg1(cls):
        """The reference gear RG-1."""
        return cls()

    def copy(self):
        """An independent copy."""
        other = Config.__new__(Config)
        other._cfg = ffi.new("shimmy_config *", self._cfg[0])
        other._sets, other._text, other._path = list(self._sets), self._text, self._path
        return other

    @property
    def source(self):
        """The file it came from (the name messages give)."""
        return _text(self._cfg.source)

    @property
    def name(self):
        """What the CLI calls it: the path it was read from, "RG-1" for the built-in gear,
        else the name given to from_string."""
        if self._path is not None:
            return self._path
        return "RG-1" if self._text == ffi.string(lib.shimmy_config_rg1_text()) else self.source

    @property
    def sections(self):
        """The sections it has, of contact, gear, run, tyre, nosegear, normal_form."""
        c = self._cfg
        return tuple(s for s, has in (("contact", c.has_contact), ("gear", c.has_gear),
                                      ("run", c.has_run), ("tyre", c.has_tyre),
                                      ("nosegear", c.has_nosegear),
                                      ("normal_form", c.has_normal_form)) if has)

    @property
    def fingerprint(self):
        """A hash of every key's value: equal for equal configurations."""
        return int(lib.shimmy_config_fingerprint(self._cfg))

    def require(self, *sections):
        """Raise ConfigError, as the CLI does, when one of these sections is missing (the
        first in file order) or the rules across their keys fail."""
        have = self.sections
        for s in _NEEDS:
            if s in sections and s not in have:
                raise ConfigError(lib.SHIMMY_ECONFIG, "%s: missing section [%s]" % (self.source, s))
        err = new_error()
        need = 0
        for s in sections:
            need |= _NEEDS[s]
        check(lib.shimmy_config_check(self._cfg, need, err), err)

    def __getitem__(self, name):
        name = resolve_key(name)
        key = _BY_NAME.get(name)
        err = new_error()
        if key is None or key.type == "table" or key.type == "choice":
            buf = ffi.new("char[]", 8192)
            check(lib.shimmy_config_get(self._cfg, name.encode(), buf, 8192, err), err)
            text = ffi.string(buf).decode()
            if key.type == "choice":
                return text
            pairs = []
            for item in filter(None, (t.strip() for t in text.split(","))):
                x, y = item.split(":")
                pairs.append((float(x), float(y)))
            return pairs
        value = ffi.new("double *")
        check(lib.shimmy_config_get_number(self._cfg, name.encode(), value, err), err)
        return int(value[0]) if key.type == "integer" else value[0]

    def __setitem__(self, name, value):
        self.update({name: value})

    def update(self, values=None, **kw):
        """Set keys as one batch (the CLI's --set list): each value checked as it comes, the
        rules across keys once at the end; nothing changes if one is wrong. Names are
        "section.key", or keywords section_key or a key of one section (f1=0.8)."""
        items = list((values or {}).items()) + list(kw.items())
        assignments = ["%s=%s" % (resolve_key(k), format_value(v)) for k, v in items]
        self.set_all(assignments)

    def set_all(self, assignments):
        """Apply "section.key=value" texts as one batch, exactly as the CLI's --set."""
        if isinstance(assignments, str):
            assignments = [assignments]
        texts = [ffi.new("char[]", a.encode()) for a in assignments]
        arr = ffi.new("const char *[]", texts) if texts else ffi.NULL
        err = new_error()
        check(lib.shimmy_config_set_all(self._cfg, arr, len(texts), err), err)
        self._sets.extend(assignments)

    def keys(self):
        """The names of the keys of the sections it has."""
        have = self.sections
        return [k.name for k in _KEYS if k.section in have]

    def to_dict(self):
        """{"section.key": value} for every key of its sections (tables as pairs, [] if not
        given; NaN where a value is not given)."""
        return {k: self[k] for k in self.keys()}

    def identity(self):
        """What a sweep's journal is told apart by: the file's bytes and the overrides since,
        as the CLI forms them, so that the CLI and Python resume each other's sweeps."""
        return self._text + b"".join(b"\n--set " + s.encode() for s in self._sets)

    def __contains__(self, name):
        try:
            key = _BY_NAME.get(resolve_key(name))
        except ConfigError:
            return False
        return key is not None and key.section in self.sections

    def __eq__(self, other):
        return isinstance(other, Config) and self.fingerprint == other.fingerprint

    __hash__ = None

    def __repr__(self):
        return "Config(%r)" % self.source


def export_fmu(config, path, identifier="shimmy_gear", airframe_inputs=True, model_name=None,
               fmi_version=2):
    """Write config's gear as an FMI 2.0 (or fmi_version=3: 3.0) FMU, Model Exchange and
    Co-Simulation, to path, as `shimmy fmu` does (docs/fmu.md). airframe_inputs: for a landing
    model, the attachment's vertical motion is an input (else the FMU's own sprung mass)."""
    cfg = config if isinstance(config, Config) else Config(config)
    opt = ffi.new("shimmy_fmu_options *")
    ident = ffi.new("char[]", identifier.encode())
    name = ffi.new("char[]", (model_name or identifier).encode())
    opt.identifier, opt.model_name = ident, name
    opt.airframe_inputs = 1 if airframe_inputs else 0
    opt.binary = ffi.NULL
    if fmi_version not in (2, 3):
        raise ValueError("fmi_version = %r: expected 2 or 3" % (fmi_version,))
    opt.fmi_version = fmi_version
    err = ffi.new("shimmy_error *")
    check(lib.shimmy_fmu_export(cfg._cfg, opt, os.fsencode(path), err), err)
    return path
