#!/usr/bin/env bash
# Build the libFuzzer harnesses of fuzz/ (clang, ASan+UBSan) and run each for a bounded time
# on its corpus: bash scripts/fuzz.sh [SECONDS_PER_TARGET] (default 12; fuzz/README.md).
# The corpus in fuzz/corpus/ is only read: new inputs go to a temporary corpus. A crash, leak,
# timeout (an input running over 10 s) or out-of-memory prints the artifact and exits 1.
# Environment: SHIMMY_FUZZ_BUILD (build directory, default build-fuzz), SHIMMY_FUZZ_TARGETS
# (a subset, space-separated), SHIMMY_FUZZ_ARTIFACTS (where findings are kept; default a new
# directory under /tmp, left only if something was found).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-12}
case "$seconds" in ''|*[!0-9]*) echo "usage: scripts/fuzz.sh [SECONDS_PER_TARGET]" >&2; exit 2;; esac
bash scripts/deps.sh

# clang and its libFuzzer runtime (Debian: the runtime is in libclang-rt-14-dev), OpenMP for it
fuzz_link_ok() {
  local t
  t=$(mktemp -d)
  printf '%s\n' '#include <stddef.h>' '#include <stdint.h>' \
    'int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n);' \
    'int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { (void)d; (void)n; return 0; }' \
    > "$t/probe.c"
  local ok=0
  clang -fsanitize=fuzzer,address,undefined -fopenmp "$t/probe.c" -o "$t/probe" 2>/dev/null || ok=1
  rm -rf "$t"
  return $ok
}
if ! command -v clang >/dev/null 2>&1 || ! fuzz_link_ok; then
  bash scripts/deps.sh clang libclang-rt-14-dev libomp-dev
  fuzz_link_ok || { echo "shimmy fuzz: clang -fsanitize=fuzzer cannot link a program" >&2; exit 1; }
fi

dir=${SHIMMY_FUZZ_BUILD:-build-fuzz}
cmake -S . -B "$dir" -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSHIMMY_FUZZ=ON >/dev/null
cmake --build "$dir" --target fuzz -j"$(nproc)" >/dev/null

targets=(${SHIMMY_FUZZ_TARGETS:-fuzz_config fuzz_contact_csv fuzz_journal fuzz_table fuzz_friction})
declare -A max_len=([fuzz_config]=8192 [fuzz_contact_csv]=8192 [fuzz_journal]=8192
                    [fuzz_table]=4608 [fuzz_friction]=96)
work=$(mktemp -d "${TMPDIR:-/tmp}/shimmy-fuzz.XXXXXX")
artifacts=${SHIMMY_FUZZ_ARTIFACTS:-$(mktemp -d "${TMPDIR:-/tmp}/shimmy-fuzz-artifacts.XXXXXX")}
mkdir -p "$artifacts"
trap 'rm -rf "$work"' EXIT
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1} UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
export OMP_NUM_THREADS=1
failed=()
for t in "${targets[@]}"; do
  mkdir -p "$work/$t/corpus" "$work/$t/tmp" "$artifacts/$t"
  dict=()
  [ -f "fuzz/$t.dict" ] && dict=(-dict="fuzz/$t.dict")
  rc=0
  # the writable corpus first: libFuzzer adds new inputs to the first directory only
  TMPDIR="$work/$t/tmp" "$dir/fuzz/$t" -max_total_time="$seconds" -max_len="${max_len[$t]:-4096}" \
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/$t/" \
    "${dict[@]}" "$work/$t/corpus" "fuzz/corpus/$t" > "$work/$t/log" 2>&1 || rc=$?
  last=$(grep -E '^#[0-9]+' "$work/$t/log" | tail -1 || true)
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/$t/log")
  cov=$(echo "$last" | grep -o 'cov: [0-9]*' || true)
  ft=$(echo "$last" | grep -o 'ft: [0-9]*' || true)
  found=$(find "$artifacts/$t" -type f | sort)
  if [ "$rc" -ne 0 ] || [ -n "$found" ]; then
    failed+=("$t")
    echo "fuzz $t: FAILED (exit $rc) after ${runs:-?} runs, $cov $ft"
    grep -E -A30 '^==[0-9]+==ERROR|runtime error|shimmy fuzz oracle|ALARM|out-of-memory|Deadly' \
      "$work/$t/log" | head -60 || tail -40 "$work/$t/log"
    for a in $found; do
      echo "  artifact: $a ($(stat -c %s "$a") bytes), reproduce: $dir/fuzz/$t $a"
      head -c 512 "$a" | od -A d -c | head -20 | sed 's/^/    /'
    done
  else
    echo "fuzz $t: ok, ${runs:-?} runs in ${seconds} s, $cov $ft"
    rmdir "$artifacts/$t" 2>/dev/null || true
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: findings in ${failed[*]}; artifacts kept in $artifacts (fuzz/README.md: reproducing)" >&2
  exit 1
fi
[ -n "${SHIMMY_FUZZ_ARTIFACTS:-}" ] || rmdir "$artifacts" 2>/dev/null || true
echo "fuzz: ${#targets[@]} targets, no findings"
