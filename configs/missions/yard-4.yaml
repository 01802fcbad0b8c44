# Mission: 4 robots cover the default yard (configs/maps/yard.txt, the map compiled into `dodge`).
# Every robot reads this same file: dodge-agent --mission configs/missions/yard-4.yaml --id K [--domain D]
# Robots whose missions differ (map, starts, policy bytes or any option below; not comments or
# layout) refuse each other. Every key is checked and unknown keys are rejected; the keys are
# documented in lib/config/include/dodge/config/mission.hpp.

# The map: exactly one of
#   file: a ROS map_server .yaml (with its PGM) or a text map (.txt), relative to this file's folder
#   terrain: {rows, cols, seed}, a generated outdoor terrain with 10% obstacles (see terrain-8.yaml)
map:
  file: ../maps/yard.txt

# 1 to 20 robots, ids 0..19 and distinct. A start is exactly one of
#   cell: [row, col]   (row 0 is the map's top row)
#   pose: [x, y]       (world metres; the cell holding the point is used)
# The starts here are the ones the yard map marks with 0-3; a text map's marks are otherwise
# ignored: the mission's starts always win.
robots:
  - id: 0
    start: {cell: [1, 1]}
  - id: 1
    start: {cell: [3, 27]}   # the same as {pose: [27.5, 16.5]}: yard cells are 1 m, origin (0, 0) at the bottom left
  - id: 2
    start: {cell: [15, 2]}
  - id: 3
    start: {cell: [16, 23]}

# The trained policy, relative to this file's folder. Optional: left out or empty, it is
# $DODGE_POLICY if set, else configs/policy/dodge.policy of the source tree.
policy: ../policy/dodge.policy

# Every key below is optional; the values shown are the defaults.
planning:
  # lookahead: 5      # a fixed f of heuristic guidance, eq. (10): an integer in 0..10; absent:
                      # the policy file's (the shipped one takes f from the map: its longer
                      # side / 4, on the grid it plans on)
  gamma: 0.2          # gamma of eq. (10): a number in [0, 1] (absent: the policy file's)
  greedy: true        # true: greedy decoding; false: sample actions, seeded by `seed`
  seed: 1             # a non-negative integer
  keep_overlap: false # false: a cell claimed twice is kept in one subarea where the others
                      # stay connected without it; true: subareas as the policy chose them
  balance: true       # true: border cells move from larger to smaller neighbouring subareas
                      # until the sizes are even; false: the sizes the policy chose
  block: auto         # the policy plans on blocks of N x N cells (auto: the smallest N with at
                      # most 400 blocks; 1: cell level); the plan is then projected onto cells

timing:
  heartbeat_period_ms: 100   # an integer in 10..10000
  dead_after_ms: 1000        # an integer in 1..600000, above 2 x heartbeat_period_ms: a peer silent this long is dead
  start_timeout_s: 30        # an integer in 1..3600: how long to wait for every robot at start-up

execution:
  speed_cells_per_s: 20      # a positive number: mini-cells per second of simulated driving

replan:
  participants: neighbours   # who re-plans when a robot dies: neighbours (of the dead robot) or all (every survivor)
