# Mission: 8 robots cover a generated 20 x 20-cell outdoor terrain (the paper's section V-A setting:
# 10% obstacles at random, free space kept in one piece). The seed fixes the terrain on every
# machine, so the robots need no map file. Keys: lib/config/include/dodge/config/mission.hpp.
#
# The terrain of seed 7 ('#' obstacle, digits the starts below):
#      col 0         1
#          01234567890123456789
#   row  0 .......#........#...
#        1 .0.............#..1.
#        2 #..........#........
#        3 #..........#....#...
#        4 ...............#....
#        5 .#..#.##..........#.
#        6 .##..........#...#.#
#        7 .#.......2......#...
#        8 ........###.........
#        9 .#...........#......
#       10 ..3.#............4..
#       11 ...............#....
#       12 ...............#....
#       13 .....#.....#........
#       14 ..#.......7.........
#       15 .##.#...............
#       16 ...........#........
#       17 .#...............#..
#       18 .5............#...6.
#       19 ...................#

map:
  terrain:
    rows: 20     # cells, 1..4096
    cols: 20
    seed: 7      # a non-negative integer

# A generated terrain has 1 m mini-cells (2 m cells) with its origin at the bottom-left corner,
# so a pose [x, y] lies in cell (19 - floor(y / 2), floor(x / 2)).
robots:
  - {id: 0, start: {cell: [1, 1]}}
  - {id: 1, start: {cell: [1, 18]}}
  - {id: 2, start: {cell: [7, 9]}}
  - {id: 3, start: {cell: [10, 2]}}
  - {id: 4, start: {cell: [10, 17]}}
  - {id: 5, start: {cell: [18, 1]}}
  - {id: 6, start: {pose: [37.0, 3.0]}}   # the centre of cell (18, 18)
  - {id: 7, start: {cell: [14, 10]}}

# No policy key: the default policy ($DODGE_POLICY if set, else configs/policy/dodge.policy).

planning:
  greedy: true
  seed: 7
# timing and execution are left out: a heartbeat every 100 ms, a peer dead after 1000 ms of
# silence, 30 s to gather at start-up, 20 mini-cells per second.
replan:
  participants: all   # every survivor re-plans when a robot dies (default: neighbours)
