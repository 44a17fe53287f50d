"""The compiled library and its errors: every call that returns a status goes through check()."""
import re
import threading
from contextlib import contextmanager

from ._lib import ffi, lib

__all__ = ["ffi", "lib", "ShimmyError", "ConfigError", "check", "new_error", "interruptible"]

STATUS_NAMES = {lib.SHIMMY_OK: "ok", lib.SHIMMY_EINVAL: "EINVAL", lib.SHIMMY_ECONFIG: "ECONFIG",
                lib.SHIMMY_EIO: "EIO", lib.SHIMMY_ENOMEM: "ENOMEM",
                lib.SHIMMY_ESOLVER: "ESOLVER", lib.SHIMMY_ELAPACK: "ELAPACK",
                lib.SHIMMY_EINTERRUPTED: "EINTERRUPTED"}


class ShimmyError(Exception):
    """A failing libshimmy call: `status` (the library's code, e.g. lib.SHIMMY_ESOLVER),
    `status_name` ("ESOLVER") and `message` (the library's text, as the CLI prints it)."""

    def __init__(self, status, message):
        super().__init__(message)
        self.status = status
        self.status_name = STATUS_NAMES.get(status, "unknown")
        self.message = message


# "FILE:LINE: [section] key ..." (a file), "override 'section.key=...': [section] key ..."
# (an override), "section.key ..." (a rule across keys): the library's message forms.
_AT = re.compile(r"^(?P<file>.+?):(?P<line>\d+): ")
_SECTION_KEY = re.compile(r"\[(?P<section>[a-z]+)\] (?:unknown key '|key ')?(?P<key>[A-Za-z0-9_]+)")
_OVERRIDE = re.compile(r"^override '(?P<section>[a-z]+)\.(?P<key>[A-Za-z0-9_]+)=")
_DOTTED = re.compile(r"^(?P<section>[a-z]+)\.(?P<key>[A-Za-z0-9_]+)\b")
_MISSING = re.compile(r"^(?P<file>.+?): missing section \[")


class ConfigError(ShimmyError, ValueError):
    """A configuration file or override is wrong. Beside the message: `file` where a file is
    at fault and `line` where a line of it is (None for an override), and `key`
    ("section.key", None when the message is about no single key, e.g. a missing section)."""

    def __init__(self, status, message):
        super().__init__(status, message)
        self.file = self.line = self.key = None
        m = _AT.match(message)
        rest = message
        missing = _MISSING.match(message)
        if missing:
            self.file = missing.group("file")
            return
        if m and not message.startswith("override '"):
            self.file, self.line = m.group("file"), int(m.group("line"))
            rest = message[m.end():]
        for pattern in (_OVERRIDE, _SECTION_KEY, _DOTTED):
            k = pattern.search(rest) if pattern is _SECTION_KEY else pattern.match(rest)
            if k and not (pattern is _SECTION_KEY and "unknown section" in rest):
                self.key = "%s.%s" % (k.group("section"), k.group("key"))
                break


def new_error():
    return ffi.new("shimmy_error *")


def error_from(status, err):
    message = ffi.string(err.message).decode("utf-8", "replace") if err is not None else ""
    if not message:
        message = ffi.string(lib.shimmy_status_string(status)).decode()
    if status == lib.SHIMMY_ECONFIG:
        return ConfigError(status, message)
    return ShimmyError(status, message)


def check(status, err):
    """Raise the library's error for a non-zero status."""
    if status != lib.SHIMMY_OK:
        raise error_from(status, err)


@contextmanager
def interruptible():
    """Ctrl-C during a long call: the library stops at its next poll; raise KeyboardInterrupt
    after it returned. Only the main thread owns the signal handler: yields whether this call
    has it (then give the library the polling callbacks, else none)."""
    main = threading.current_thread() is threading.main_thread()
    if main:
        lib.pyshimmy_interrupt_begin()
    try:
        yield main
    finally:
        interrupted = main and lib.pyshimmy_interrupt_end()
    if interrupted:
        raise KeyboardInterrupt
