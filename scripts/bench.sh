#!/usr/bin/env bash
# Builds the package (scripts/setup.sh), runs sht_bench once on two groups of sequences: dev, the
# seven shared OTB sequences (Bird2, Boy, Dog, DragonBaby, Girl, Jogging-1, MountainBike), and
# val, every folder of the shared validation set (Biker, Bird1, DTB-MountainBike6,
# DTB-Surfing06, Singer2, Subway, Suv, Toy, UAV-building5, UAV-car16_1, UAV-person12_1), and
# drone, val's drone sequences (UAV-building5, UAV-car16_1, UAV-person12_1, DTB-MountainBike6,
# DTB-Surfing06: sht_bench --subgroup, so they stay in val too). Entries: SHT, its seeds 2-5
# (config/seeds; summarised as "SHT over seeds 1-5" per group with the ratio to CSRT's AUC),
# SHT without the translation filter (SHT-noTF, config/ablation_notf.yaml, seeds 1-3), the filter
# over its whole window, without its colour merge and each of its uses switched off
# (SHT-TF-window, -nocolour, -noweight, -nocentre, -nocheck), SHT-paper (config/paper.yaml: the paper's
# stages and updates alone), SHT-noscale, L2-RLS alone and OpenCV's CSRT, KCF and MOSSE. ALL_ENTRIES=1 adds the NSGS/NSM/NLRS ablations, L2-RLS +
# global search, the seeds 2 and 3 of L2-RLS and of L2-RLS + global search, and OpenCV's
# KCF-noloss, MIL and MedianFlow. Also the cost of 2 and 4 targets in one MultiTracker against
# one alone (sht_bench --multi-target on Jogging, Boy, Toy, DTB-Surfing06, UAV-building5;
# MULTI=0 leaves it out). Writes everything to ${OUT:-out/bench} and copies the report,
# the plots and the CSV files into docs/ (docs/BENCHMARK.md, docs/benchmark/). Every tracker runs
# ${REPEAT:-1} times on every sequence (sht_bench --repeat: times from the fastest run, boxes
# checked identical; REPEAT=3 for the timing figures). Extra arguments go to sht_bench, e.g.
# --params NAME=FILE.yaml or --jobs 2 (sht_bench runs in the repository root, so relative paths
# there are relative to it). DATA (required) is the dev folder, VAL_DATA (required) the val folder, OUT the
# output folder, BUILD_DIR the build folder, SKIP_SETUP=1 skips the set-up and build step.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$(realpath -m "${BUILD_DIR:-$here/build}")"
out_dir="$(realpath -m "${OUT:-$here/out/bench}")"
[ -n "${DATA:-}" ] && [ -n "${VAL_DATA:-}" ] ||
  { echo "bench: set DATA (the dev OTB folders) and VAL_DATA (the val folder)"; exit 2; }
data="$(realpath -m "$DATA")"
val_data="$(realpath -m "$VAL_DATA")"

# SKIP_SETUP=1: use the build as it is (no package check, no rebuild).
[ "${SKIP_SETUP:-0}" = 1 ] || BUILD_DIR="$build_dir" "$here/scripts/setup.sh"

bench=""
for candidate in "$build_dir/devel/lib/sht_tracker/sht_bench" "$build_dir/bin/sht_bench"; do
  if [ -x "$candidate" ]; then bench="$candidate"; break; fi
done
[ -n "$bench" ] || { echo "bench: sht_bench not found under $build_dir"; exit 1; }

dev=()
for name in Bird2 Boy Dog DragonBaby Girl Jogging:1 MountainBike; do
  dir="${name%%:*}"
  [ -d "$data/$dir" ] || { echo "bench: sequence folder $data/$dir not found (set DATA=...)"; exit 1; }
  dev+=("$data/$name")
done
# Every sequence folder of the val set (one with img/), in name order.
val=()
[ -d "$val_data" ] || { echo "bench: val folder $val_data not found (set VAL_DATA=...)"; exit 1; }
for dir in "$val_data"/*/; do
  [ -d "$dir/img" ] && val+=("${dir%/}")
done
[ "${#val[@]}" -gt 0 ] || { echo "bench: no sequence folders in $val_data"; exit 1; }
# val's drone video (UAV123, DTB70), scored as a group of its own as well.
drone=()
for name in UAV-building5 UAV-car16_1 UAV-person12_1 DTB-MountainBike6 DTB-Surfing06; do
  [ -d "$val_data/$name/img" ] && drone+=("$name")
done
subgroup=()
[ "${#drone[@]}" -gt 0 ] && subgroup=(--subgroup "drone=$(IFS=,; echo "${drone[*]}")")
# The cost of 2 and 4 targets in one MultiTracker: Jogging's two runners, and one target
# duplicated on frames of 352x288 to 1280x720 (MULTI=0 leaves it out).
multi=()
if [ "${MULTI:-1}" = 1 ]; then
  for dir in "$data/Jogging" "$data/Boy" "$val_data/Toy" "$val_data/DTB-Surfing06" \
             "$val_data/UAV-building5"; do
    [ -d "$dir" ] && multi+=(--multi-target "$dir")
  done
fi

entries=(
  --params "SHT-seed2=config/seeds/sht_seed2.yaml"
  --params "SHT-seed3=config/seeds/sht_seed3.yaml"
  --params "SHT-seed4=config/seeds/sht_seed4.yaml"
  --params "SHT-seed5=config/seeds/sht_seed5.yaml"
  --params "SHT-paper=config/paper.yaml"
  --params "SHT-noscale=config/ablation_noscale.yaml"
  --params "L2-RLS=config/l2rls_only.yaml"
  --seed-group "SHT=SHT,SHT-seed2,SHT-seed3,SHT-seed4,SHT-seed5"
  --params "SHT-noTF=config/ablation_notf.yaml"
  --params "SHT-noTF-seed2=config/seeds/notf_seed2.yaml"
  --params "SHT-noTF-seed3=config/seeds/notf_seed3.yaml"
  --seed-group "SHT-noTF=SHT-noTF,SHT-noTF-seed2,SHT-noTF-seed3"
  --params "SHT-TF-window=config/ablation_tf_window.yaml"
  --params "SHT-TF-nocolour=config/ablation_tf_nocolour.yaml"
  --params "SHT-TF-noweight=config/ablation_tf_noweight.yaml"
  --params "SHT-TF-nocentre=config/ablation_tf_nocentre.yaml"
  --params "SHT-TF-nocheck=config/ablation_tf_nocheck.yaml"
)
trackers="SHT,CSRT,KCF,MOSSE"
if [ "${ALL_ENTRIES:-0}" = 1 ]; then
  entries+=(
    --params "SHT-NSGS=config/ablation_nsgs.yaml"
    --params "SHT-NSM=config/ablation_nsm.yaml"
    --params "SHT-NLRS=config/ablation_nlrs.yaml"
    --params "SHT-global-only=config/global_search_only.yaml"
    --params "L2-RLS-seed2=config/seeds/l2rls_seed2.yaml"
    --params "L2-RLS-seed3=config/seeds/l2rls_seed3.yaml"
    --params "SHT-global-only-seed2=config/seeds/global_only_seed2.yaml"
    --params "SHT-global-only-seed3=config/seeds/global_only_seed3.yaml"
    --seed-group "L2-RLS=L2-RLS,L2-RLS-seed2,L2-RLS-seed3"
    --seed-group "SHT-global-only=SHT-global-only,SHT-global-only-seed2,SHT-global-only-seed3"
  )
  trackers="SHT,CSRT,KCF,KCF-noloss,MIL,MOSSE,MedianFlow"
fi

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
"$bench" --output "$out_dir" --trackers "$trackers" "${entries[@]}" \
  --repeat "${REPEAT:-1}" --note "$note" "${multi[@]}" "$@" \
  --group dev "${dev[@]}" --group val "${val[@]}" "${subgroup[@]}"
echo "bench: sht_bench took $(( $(date +%s) - start )) s"

mkdir -p "$here/docs/benchmark"
cp "$out_dir/BENCHMARK.md" "$here/docs/BENCHMARK.md"
cp "$out_dir"/benchmark/*.png "$out_dir"/benchmark/*.csv "$here/docs/benchmark/"
echo "bench: report in $here/docs/BENCHMARK.md (raw per-frame results in $out_dir/raw)"
