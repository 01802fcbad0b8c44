# Mission: 8 robots cover the synthetic depot (configs/maps/depot.yaml: 30 x 15 m at 0.05 m per
# pixel, as SLAM publishes a floor: unknown space outside, a free margin outside the walls,
# offices behind doors, one door narrower than two tool widths, a closed room, racks, free specks).
# Robots with a 0.5 m coverage tool and a 0.25 m radius: the map is inflated by the radius and
# resampled to 0.5 m mini-cells (1 m STC cells); free space no start can reach is left out and
# logged. Starts are world poses in the map's frame, spread over the loading area, the aisles
# and an office. Keys: lib/config/include/dodge/config/mission.hpp.
map:
  file: ../maps/depot.yaml
robot:
  tool_width_m: 0.5
  radius_m: 0.25
robots:
  - {id: 0, start: {pose: [3.5, 2.5]}}
  - {id: 1, start: {pose: [10.5, 2.5]}}
  - {id: 2, start: {pose: [18.5, 2.5]}}
  - {id: 3, start: {pose: [26.5, 2.5]}}
  - {id: 4, start: {pose: [3.5, 7.5]}}
  - {id: 5, start: {pose: [14.5, 8.5]}}
  - {id: 6, start: {pose: [25.5, 8.5]}}
  - {id: 7, start: {pose: [18.5, 12.5]}}
policy: ../policy/dodge.policy
