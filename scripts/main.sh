#!/usr/bin/env bash
# The main job: build shimmy and simulate the touchdown of the reference gear RG-1.
# Results and plots go to ./out (timeseries.csv, summary.json, touchdown.png, accelerations.png).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j"$(nproc)" >/dev/null
./build/shimmy simulate --out out "$@"
