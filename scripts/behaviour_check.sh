#!/usr/bin/env bash
# Behaviour kept across a refactor: deterministic cheetah-run runs at a forced latency (the set:
# stand, trot 1 m/s, the 13.5 N s FR-hip push, the 1 m drop, the slippery ramp at 10 ms), one JSON line each.
#   scripts/behaviour_check.sh [BIN_DIR] > after.jsonl;  diff before.jsonl after.jsonl
# Wall-clock fields (wall time, real-time factor, CPU solve times) are dropped: they are not behaviour.
set -euo pipefail
BIN=${1:-build/bin}
run() {
  local name=$1; shift
  "$BIN/cheetah-run" "$@" --rpc-latency-ms 10 --json 2>/dev/null |
    python3 -c '
import json, sys
d = json.load(sys.stdin)
drop = ("wall", "real_time", "solve_ms", "solve_time", "cpu", "rate_hz", "host")
keep = {k: v for k, v in d.items() if not any(s in k for s in drop)}
print(json.dumps({"case": sys.argv[1], **keep}, sort_keys=True))' "$name"
}
run stand          --gait stand --duration 5
run trot_1mps      --gait trot --vx 1.0 --duration 6
run push_fr_hip    --gait stand --duration 8 --scenario config/experiments/scenarios/push_hip_lateral.yaml
run drop_1m        --gait stand --duration 5 --drop 0.71
run slippery_ramp  --gait trot --vx 1.5 --duration 7 --scenario config/experiments/scenarios/slippery_ramp_drop.yaml
