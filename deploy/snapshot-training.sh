#!/usr/bin/env bash
# Stops the training run cleanly (SIGINT: it checkpoints), copies what resuming needs into
# configs/policy/ (checkpoint, learning curve, the policy as the shipped dodge.policy), and
# with --restart starts the run again from that checkpoint, passing any further options to
# `dodge train` (the options the shipped run last used: configs/policy/README.md).
# usage: deploy/snapshot-training.sh [RUN_DIR] [--restart [TRAIN OPTIONS]]
set -euo pipefail
cd "$(dirname "$0")/.."
run=${1:-train-runs/main}
restart=${2:-}
shift $(($# < 2 ? $# : 2))
pid=$(pgrep -f "dodge train --out $run( |$)" || true)
if [[ -n $pid ]]; then
  kill -INT "$pid"
  while kill -0 "$pid" 2>/dev/null; do sleep 1; done
fi
mkdir -p configs/policy/training
cp "$run/checkpoint.bin" "$run/curve.csv" "$run/curve.svg" configs/policy/training/
cp "$run/policy.bin" configs/policy/dodge.policy
echo "snapshot of $run: $(tail -n 1 "$run/curve.csv" | cut -d, -f2) episodes"
if [[ $restart == --restart ]]; then
  nohup nice -n 10 build/release/cli/dodge train --out "$run" --episodes 400000 --threads 2 "$@" >>"$run.log" 2>&1 &
  echo "restarted: pid $!"
fi
