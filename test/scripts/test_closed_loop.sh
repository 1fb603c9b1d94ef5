#!/usr/bin/env bash
# Short closed-loop runs of the whole stack through cheetah-run (controller, simulator, leg boards, simulated
# solver latency), judged on simulator truth: stands, trots in place, trots 0.5 m/s within a tracking error
# bound, switches gait, stands-trots-stands, Cheetah 3 trots.  The runs and their criteria are in
# config/experiments/closed_loop.yaml; scripts/experiments.py runs them two at a time on the sweep engine, one
# seed each (make experiments runs 5), and prints the lines.
set -u
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
BUILD_DIR="${CHEETAH_BUILD:-$ROOT/${BUILD:-build}}"
if [[ ! -x "$BUILD_DIR/bin/cheetah-run" ]]; then
    echo "SKIP closed_loop: needs $BUILD_DIR/bin/cheetah-run (make)"
    exit 0
fi
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
python3 scripts/experiments.py --build "$BUILD_DIR" --config config/experiments/closed_loop.yaml \
    --work "$WORK" --jobs 2 --seeds 1 --pass-lines --no-report

# Bad input: one clear line, exit 1, and a JSON that says so (not zero metrics that read like a good run).
out="$("$BUILD_DIR/bin/cheetah-run" --controller "$WORK/none.yaml" --duration 1 --json 2>"$WORK/bad.err")"; rc=$?
if [[ $rc == 1 ]] && grep -q '^{"error": ".*none.yaml' <<<"$out" && [[ $(wc -l < "$WORK/bad.err") == 1 ]]; then
    echo "PASS cheetah_run_bad_config_reported"
else
    echo "FAIL cheetah_run_bad_config_reported (rc $rc)"; sed 's/^/    /' "$WORK/bad.err"
fi

# --hit refuses an unknown leg and an impulse out of range with one line and exit 2 (bad usage).
for bad in "1:XX:1:0" "1:FR:50:0" "1:FR:1"; do
    "$BUILD_DIR/bin/cheetah-run" --hit "$bad" --duration 0.1 --json > /dev/null 2>"$WORK/hit.err"; rc=$?
    if [[ $rc == 2 ]] && head -1 "$WORK/hit.err" | grep -q -- '--hit'; then
        echo "PASS cheetah_run_hit_refuses_${bad//:/_}"
    else
        echo "FAIL cheetah_run_hit_refuses_${bad//:/_} (rc $rc)"; sed 's/^/    /' "$WORK/hit.err" | head -3
    fi
done
