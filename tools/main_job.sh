#!/usr/bin/env bash
# The main job on a scenario (default: scenarios/layout-a-3x6.yaml): validate
# it, derive and draw its operation graph G', simulate it with the heuristic
# responder baselines, then render a picture of the layout and a video of one
# greedy episode (at twice real time); everything goes to out/<name>/. Grows
# into train as the learners land.
#
#   tools/main_job.sh [SCENARIO] [OUT_DIR]
#   EPISODES=10 VIDEO_SPEED=2 WIRE=build/wire tools/main_job.sh ...   (the defaults)
set -euo pipefail
cd "$(dirname "$0")/.."
scenario=${1:-scenarios/layout-a-3x6.yaml}
name=$(basename "$scenario" .yaml)
out=${2:-out/$name}
wire=${WIRE:-build/wire}

"$wire" validate "$scenario"
"$wire" graph "$scenario" --out "$out"
for policy in idle greedy assign; do
  "$wire" simulate "$scenario" --policy "$policy" --episodes "${EPISODES:-10}" --threads "$(nproc 2>/dev/null || echo 2)" \
    --out "$out/simulate-$policy"
done
"$wire" render "$scenario" --policy greedy --camera iso --speed "${VIDEO_SPEED:-2}" \
  --still "$out/layout.png" --out "$out/episode.mp4"
echo "main job done: $out"
