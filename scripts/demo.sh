#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs the tracker on the bundled real sequence,
# prints the scores and writes the results into ${OUT_DIR:-out/demo}.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${BUILD_DIR:-$here/build}"
out_dir="${OUT_DIR:-$here/out/demo}"
"$here/scripts/setup.sh"
mkdir -p "$out_dir"
seq_dir="$here/test/data/sequences/Bird2"
"$build_dir/devel/lib/sht_tracker/sht_track" --sequence "$seq_dir" \
  --output "$out_dir/track.txt" --video-out "$out_dir/track.avi" --quiet | tee "$out_dir/scores.txt"
echo "demo: boxes in $out_dir/track.txt, annotated video in $out_dir/track.avi"
