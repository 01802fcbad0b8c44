# Mission: 20 robots on the 49x49-cell terrain of seed 1 (the paper's Table I size), the starts of
# `dodge plan --terrain 49x49:1 --robots 20`, so a fleet plan can be checked against the
# single-process one (bench/fleet-overhead.sh). Keys: lib/config/include/dodge/config/mission.hpp.
map:
  terrain: {rows: 49, cols: 49, seed: 1}
robots:
  - {id: 0, start: {cell: [24, 9]}}
  - {id: 1, start: {cell: [3, 29]}}
  - {id: 2, start: {cell: [12, 40]}}
  - {id: 3, start: {cell: [36, 33]}}
  - {id: 4, start: {cell: [33, 41]}}
  - {id: 5, start: {cell: [20, 29]}}
  - {id: 6, start: {cell: [2, 44]}}
  - {id: 7, start: {cell: [33, 8]}}
  - {id: 8, start: {cell: [0, 11]}}
  - {id: 9, start: {cell: [16, 30]}}
  - {id: 10, start: {cell: [2, 39]}}
  - {id: 11, start: {cell: [43, 8]}}
  - {id: 12, start: {cell: [13, 47]}}
  - {id: 13, start: {cell: [32, 29]}}
  - {id: 14, start: {cell: [3, 13]}}
  - {id: 15, start: {cell: [45, 24]}}
  - {id: 16, start: {cell: [3, 36]}}
  - {id: 17, start: {cell: [30, 2]}}
  - {id: 18, start: {cell: [36, 23]}}
  - {id: 19, start: {cell: [7, 20]}}
policy: ../policy/dodge.policy
planning: {block: auto}   # 3 x 3-cell blocks at 49x49
