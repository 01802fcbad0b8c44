# depot: a synthetic 30 x 15 m floor as SLAM publishes it (configs/maps/make-floor.py)
image: depot.pgm
mode: trinary
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
map_type: occupancy
