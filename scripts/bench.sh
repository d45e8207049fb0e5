#!/usr/bin/env bash
# Builds the package (scripts/setup.sh), runs sht_bench on the seven shared OTB sequences (Bird2,
# Boy, Dog, DragonBaby, Girl, Jogging-1, MountainBike) with SHT, its NSGS/NSM/NLRS ablations,
# SHT without the scale filter (SHT-noscale), L2-RLS alone, L2-RLS + global
# search, seeds 2 and 3 of SHT, L2-RLS and L2-RLS + global search (config/seeds) and OpenCV's
# trackers, writes everything to ${OUT:-out/bench} and copies the report, the plots and
# results.csv into docs/ (docs/BENCHMARK.md, docs/benchmark/). Every tracker runs ${REPEAT:-3}
# times on every sequence (sht_bench --repeat: times from the fastest run, boxes checked
# identical), about 5.5 min per repeat. Extra arguments go to sht_bench,
# e.g. --params NAME=FILE.yaml or --jobs 2 (sht_bench runs in the repository
# root, so relative paths there are relative to it). DATA overrides the sequence folder, OUT the
# output folder, BUILD_DIR the build folder.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$(realpath -m "${BUILD_DIR:-$here/build}")"
out_dir="$(realpath -m "${OUT:-$here/out/bench}")"
data="$(realpath -m "${DATA:-$here/../shared/datasets/otb}")"

BUILD_DIR="$build_dir" "$here/scripts/setup.sh"

bench=""
for candidate in "$build_dir/devel/lib/sht_tracker/sht_bench" "$build_dir/bin/sht_bench"; do
  if [ -x "$candidate" ]; then bench="$candidate"; break; fi
done
[ -n "$bench" ] || { echo "bench: sht_bench not found under $build_dir"; exit 1; }

sequences=()
for name in Bird2 Boy Dog DragonBaby Girl Jogging:1 MountainBike; do
  dir="${name%%:*}"
  [ -d "$data/$dir" ] || { echo "bench: sequence folder $data/$dir not found (set DATA=...)"; exit 1; }
  sequences+=("$data/$name")
done

# COMMIT names the source of a tree without .git (e.g. one exported with git archive).
note="run by scripts/bench.sh"
if [ -n "${COMMIT:-}" ]; then
  note="$note from an export of commit $COMMIT"
elif commit="$(git -C "$here" rev-parse --short HEAD 2>/dev/null)"; then
  note="$note at commit $commit"
  if [ -n "$(git -C "$here" status --porcelain --untracked-files=no 2>/dev/null)" ]; then
    note="$note (working tree had uncommitted changes)"
  fi
fi

rm -rf "$out_dir"
start=$(date +%s)
cd "$here"  # the report names the parameter files relative to the repository
"$bench" --output "$out_dir" \
  --params "SHT-NSGS=config/ablation_nsgs.yaml" \
  --params "SHT-NSM=config/ablation_nsm.yaml" \
  --params "SHT-NLRS=config/ablation_nlrs.yaml" \
  --params "SHT-noscale=config/ablation_noscale.yaml" \
  --params "L2-RLS=config/l2rls_only.yaml" \
  --params "SHT-global-only=config/global_search_only.yaml" \
  --params "SHT-seed2=config/seeds/sht_seed2.yaml" \
  --params "SHT-seed3=config/seeds/sht_seed3.yaml" \
  --params "L2-RLS-seed2=config/seeds/l2rls_seed2.yaml" \
  --params "L2-RLS-seed3=config/seeds/l2rls_seed3.yaml" \
  --params "SHT-global-only-seed2=config/seeds/global_only_seed2.yaml" \
  --params "SHT-global-only-seed3=config/seeds/global_only_seed3.yaml" \
  --repeat "${REPEAT:-3}" --note "$note" "$@" "${sequences[@]}"
echo "bench: sht_bench took $(( $(date +%s) - start )) s"

mkdir -p "$here/docs/benchmark"
cp "$out_dir/BENCHMARK.md" "$here/docs/BENCHMARK.md"
cp "$out_dir/benchmark/success.png" "$out_dir/benchmark/precision.png" \
   "$out_dir/benchmark/results.csv" "$here/docs/benchmark/"
echo "bench: report in $here/docs/BENCHMARK.md (raw per-frame results in $out_dir/raw)"
