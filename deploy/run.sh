#!/usr/bin/env bash
# Sets up, builds and runs the main job: a 4-robot mission on this machine over DDS (loopback
# only) on the yard map embedded in dodge (configs/missions/yard-4.yaml): four dodge-agent
# daemons plan their subareas together with the trained policy and drive their routes while
# dodge-monitor shows the fleet live; out/fleet/ gets the logs, routes and report.
# Extra arguments go to deploy/launch-local.sh (e.g. --speed 100; or 8 robots: run
# deploy/launch-local.sh 8 after this has built everything).
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
exec bash deploy/launch-local.sh 4 "$@"
