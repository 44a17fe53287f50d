#!/usr/bin/env bash
# Build in release mode and run every benchmark in bench/, one after the other.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake -S . -B build-release -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_FLAGS_RELEASE="-O3 -march=native -DNDEBUG" >/dev/null
cmake --build build-release -j"$(nproc)" >/dev/null
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
for b in build-release/bench_*; do
  [ -x "$b" ] || continue
  echo; echo "== $(basename "$b")"
  "$b"
done
# the main job's own binary: the build of scripts/main.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j"$(nproc)" --target shimmy_cli >/dev/null
echo; echo "== main job (bench/main_job.sh, the build of scripts/main.sh)"
bash bench/main_job.sh build
# the Python package against the C loop: its own -O3 build (build-python), installed into .venv
bash scripts/python.sh
cmake --build build-python --target friction_loop >/dev/null
echo; echo "== bench_python (bench/bench_python.py, pyshimmy against the C loop, build-python)"
.venv/bin/python bench/bench_python.py build-python/friction_loop
