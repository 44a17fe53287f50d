#!/usr/bin/env bash
# The Python package pyshimmy: build libshimmy, install it and the package into a virtual
# environment that sees Debian's packages (numpy, cffi, pytest, ...), then (with --test) run
# the package's tests.
#
#   scripts/python.sh [--test] [--venv DIR]   into DIR (default .venv; also $SHIMMY_VENV)
#   scripts/python.sh --system                into /usr/local (libshimmy and pyshimmy; root)
set -euo pipefail
cd "$(dirname "$0")/.."
venv="${SHIMMY_VENV:-.venv}"; test=0; system=0
while [ $# -gt 0 ]; do
  case "$1" in
    --test) test=1 ;;
    --venv) venv="$2"; shift ;;
    --system) system=1 ;;
    *) echo "usage: scripts/python.sh [--test] [--venv DIR] | --system" >&2; exit 2 ;;
  esac
  shift
done
bash scripts/deps.sh
# an optimised build of its own (-O3): the table friction law costs about 85 ns there against
# 120 ns at the -O2 of build/ (docs/benchmarks.md)
cmake -S . -B build-python -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build-python -j"$(nproc)" --target shimmy_shared shimmy shimmy_cli >/dev/null
py=/usr/bin/python3   # Debian's Python: its numpy and cffi are the ones the package builds on
if [ "$system" = 1 ]; then
  prefix=/usr/local
  cmake --install build-python --prefix "$prefix" >/dev/null
  ldconfig 2>/dev/null || true
  rm -rf python/build
  PKG_CONFIG_PATH="$prefix/lib/pkgconfig" "$py" -m pip install --break-system-packages \
    --no-build-isolation --no-index --no-deps --force-reinstall --quiet ./python
  echo "pyshimmy: installed into the system ($prefix)" >&2
  exit 0
fi
[ -x "$venv/bin/python" ] || "$py" -m venv --system-site-packages "$venv"
prefix="$(cd "$venv" && pwd)"
cmake --install build-python --prefix "$prefix" >/dev/null   # libshimmy, shimmy.h, the shimmy CLI
# setuptools keeps the extension's object while its generated C source is unchanged, even
# when shimmy.h (the structs it compiles against) has changed: build it afresh
rm -rf python/build
PKG_CONFIG_PATH="$prefix/lib/pkgconfig" "$venv/bin/python" -m pip install --no-build-isolation \
  --no-index --no-deps --force-reinstall --quiet ./python
if [ "$test" = 1 ]; then
  # the tests compare the package with the CLI installed beside it
  PATH="$prefix/bin:$PATH" "$venv/bin/python" -m pytest -q -p no:cacheprovider python/tests
else
  echo "pyshimmy: installed into $venv (source $venv/bin/activate, then: import pyshimmy)" >&2
fi
