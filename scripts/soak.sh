#!/usr/bin/env bash
# Soak test (docs/RELIABILITY.md; not part of CI: ~20,000 frames take 10-20 min):
# builds sht_soak into ${BUILD_DIR:-build}, then scripts/soak.py runs it on a real sequence
# looped (the tracker re-initialised at the first ground-truth box every loop), samples VmRSS
# every 100 frames and passes when the RSS at the end is within 2 % of the RSS after warm-up.
#   scripts/soak.sh                                   # Bird2 (bundled), 20,000 frames
#   SOAK_FRAMES=5000 SOAK_SEQUENCE=/path/to/OTB/Girl scripts/soak.sh
#   scripts/soak.sh --set use_global_search=false     # extra arguments go to soak.py
# Report and samples: ${SOAK_OUT:-out/soak}/report.txt, samples.csv.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${BUILD_DIR:-$here/build}"
if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  "$here/scripts/setup.sh"
fi
cmake --build "$build_dir" -j2 --target sht_soak >"$build_dir/soak_build.log" 2>&1 \
  || { grep -E "error" "$build_dir/soak_build.log" | head -30; exit 1; }
binary="$(find "$build_dir" -type f -name sht_soak -perm -u+x | head -1)"
[ -n "$binary" ] || { echo "soak: sht_soak not found under $build_dir"; exit 1; }
exec /usr/bin/python3 "$here/scripts/soak.py" --binary "$binary" \
  --sequence "${SOAK_SEQUENCE:-$here/test/data/sequences/Bird2}" \
  --frames "${SOAK_FRAMES:-20000}" --warmup "${SOAK_WARMUP:-2000}" \
  --out "${SOAK_OUT:-$here/out/soak}" "$@"
