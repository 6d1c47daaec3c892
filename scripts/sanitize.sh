#!/usr/bin/env bash
# CI's sanitizer job (run by scripts/test.sh after the main suite): a second
# build directory with AddressSanitizer + UndefinedBehaviorSanitizer
# (-DSNOWFX_SANITIZE=ON) that compiles only what it runs, then
#   - the parser, mesh I/O, plugin ABI, CLI, cache and reliability tests,
#   - the fuzz targets (scene JSON, PLY, OBJ) for SNOWFX_FUZZ_SECONDS each
#     with the deterministic mutation driver (tests/fuzz/),
# all under ASan/UBSan, halting at the first report.
# Usage: scripts/sanitize.sh [extra ctest args]
#   SNOWFX_ASAN_BUILD_DIR (default build-asan), SNOWFX_FUZZ_SECONDS (default 60).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SNOWFX_ASAN_BUILD_DIR:-$root/build-asan}"
fuzz_seconds="${SNOWFX_FUZZ_SECONDS:-60}"
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
launcher=()
command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}"
if [ ! -f "$build/CMakeCache.txt" ]; then
  # -O1 keeps the sanitized tests fast enough; -g for readable reports.
  cmake -S "$root" -B "$build" "${generator[@]}" "${launcher[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" \
        -DSNOWFX_SANITIZE=ON -DSNOWFX_BUILD_BENCH=OFF >/dev/null
fi
cmake -S "$root" -B "$build" -DSNOWFX_FUZZ_SECONDS="$fuzz_seconds" >/dev/null
targets=(snowfx snowfx_snow plugin_c_host test_scene test_plugin_abi test_cli test_cache test_reliability
         fuzz_scene fuzz_ply fuzz_obj)
start=$(date +%s)
cmake --build "$build" -j"$(nproc)" --target "${targets[@]}"
echo "sanitize: built ${#targets[@]} targets in $(( $(date +%s) - start )) s"
# Leak checks are off: OpenVDB, OCIO and TBB keep process-lifetime singletons.
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=0:strict_string_checks=1:check_initialization_order=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
cd "$build"
ctest --output-on-failure -j"$(nproc)" -L '^(scene|plugin_abi|cli|cache|reliability|fuzz)$' "$@"
