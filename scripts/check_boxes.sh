#!/usr/bin/env bash
# Runs sht_track with the defaults on every sequence (every ground-truth file) of the given
# dataset folders and writes one box file per target into OUT_DIR, so that two builds can be
# compared with `diff -r` (the refactoring and speed changes promise byte-identical boxes): the
# boxes (NAME.txt) and the per-frame log without its timing column (NAME.log: status,
# confidence, search case, filter response, at sht_track's printed precision).
# usage: scripts/check_boxes.sh SHT_TRACK_BIN OUT_DIR DATASET_DIR... [-- extra sht_track args]
set -euo pipefail
if [[ $# -lt 3 ]]; then
  echo "usage: $0 SHT_TRACK_BIN OUT_DIR DATASET_DIR... [-- sht_track args]" >&2
  exit 2
fi
bin=$1; out=$2; shift 2
dirs=(); extra=()
while [[ $# -gt 0 ]]; do
  if [[ $1 == -- ]]; then shift; extra=("$@"); break; fi
  dirs+=("$1"); shift
done
mkdir -p "$out"
for data in "${dirs[@]}"; do
  for seq in "$data"/*/; do
    seq=${seq%/}; name=$(basename "$seq")
    for gt in "$seq"/groundtruth_rect*.txt; do
      [[ -f $gt ]] || continue
      tag=$(basename "$gt" .txt); tag=${tag#groundtruth_rect}
      "$bin" --sequence "$seq" --groundtruth "$gt" --output "$out/$name$tag.txt" --quiet \
        --log "$out/$name$tag.csv" "${extra[@]}" >/dev/null \
        || { echo "sht_track failed on $seq ($gt)" >&2; exit 1; }
      # Drop the wall-clock column (ms_total), which differs from run to run.
      awk -F, -v OFS=, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "ms_total") c = i }
                        { if (c) { for (i = c; i < NF; ++i) $i = $(i + 1); NF-- } print }' \
        "$out/$name$tag.csv" >"$out/$name$tag.log"
      rm "$out/$name$tag.csv"
    done
  done
done
echo "boxes and logs written to $out ($(ls "$out"/*.txt | wc -l) targets)"
