#!/usr/bin/env bash
# The main job on a scenario (default: scenarios/layout-a-3x6.yaml): validate
# it, then derive and draw its operation graph G' into out/<name>/. Grows into
# simulate → train → render as those land.
#
#   tools/main_job.sh [SCENARIO] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
scenario=${1:-scenarios/layout-a-3x6.yaml}
name=$(basename "$scenario" .yaml)
out=${2:-out/$name}
wire=${WIRE:-build/wire}

"$wire" validate "$scenario"
"$wire" graph "$scenario" --out "$out"
echo "main job done: $out"
