#!/usr/bin/env python3
"""Writes a synthetic floor map as SLAM would publish it: a map_server YAML and a PGM.

    configs/maps/make-floor.py depot      # 30 x 15 m at 0.05 m per pixel -> depot.yaml, depot.pgm
    configs/maps/make-floor.py warehouse  # 50 x 40 m at 0.03 m per pixel -> warehouse.yaml, .pgm

The building stands in unknown space (grey) with a free margin outside its walls that no robot
can reach; inside are a hall of loading area, racks with aisles of 2 m or more and 3 m crossings, offices behind 1.6 m doors (the
first behind a 0.8 m one, narrower than two tool widths of 0.5 m), a closed room with no door,
free specks inside the racks and sparse sensor noise. Everything comes from a fixed seed, so the files are the same on every machine.
"""
import random
import sys
from pathlib import Path

FREE, UNKNOWN, WALL = 254, 205, 0

LAYOUTS = {
    # name: width m, height m, metres per pixel, rack rows, offices along the top, seed
    "depot": (30.0, 15.0, 0.05, 1, 3, 16),
    "warehouse": (50.0, 40.0, 0.03, 6, 5, 40),
}


def main():
    if len(sys.argv) != 2 or sys.argv[1] not in LAYOUTS:
        sys.exit(f"usage: {sys.argv[0]} {'|'.join(LAYOUTS)}")
    name = sys.argv[1]
    width_m, height_m, res, rack_rows, offices, seed = LAYOUTS[name]
    rng = random.Random(seed)
    w, h = round(width_m / res), round(height_m / res)
    img = [[UNKNOWN] * w for _ in range(h)]

    def px(m):
        return round(m / res)

    def fill(x0, y0, x1, y1, v):  # metres, y down from the top of the image
        for y in range(max(0, px(y0)), min(h, px(y1))):
            row = img[y]
            for x in range(max(0, px(x0)), min(w, px(x1))):
                row[x] = v

    # Free space seen outside the walls (the laser sees through the doors and windows), then the
    # building: 0.15 m walls around a free interior.
    fill(0.4, 0.4, width_m - 0.4, height_m - 0.4, FREE)
    fill(1.0, 1.0, width_m - 1.0, height_m - 1.0, WALL)
    fill(1.15, 1.15, width_m - 1.15, height_m - 1.15, FREE)
    # Offices along the top wall: 4 m deep, doors into the hall.
    depth = 4.0
    fill(1.15, 1.0 + depth, width_m - 1.15, 1.15 + depth, WALL)
    office_w = (width_m - 2.3) / (offices + 1)
    for k in range(offices + 1):
        x = 1.15 + k * office_w
        if k > 0:
            fill(x, 1.15, x + 0.15, 1.0 + depth, WALL)
        if k < offices:  # the last one is the closed room: no door
            door, half = x + office_w / 2, 0.4 if k == 0 else 0.8
            fill(door - half, 1.0 + depth, door + half, 1.15 + depth, FREE)
    # The hall: an open loading area on the left 40%, then rows of racks 0.6 m deep, aisles
    # between them, a 3 m gap in each row for crossing.
    hall_top, hall_bottom = 1.15 + depth + 1.5, height_m - 1.15 - 1.5
    pitch = (hall_bottom - hall_top) / rack_rows
    for k in range(rack_rows):
        y = hall_top + k * pitch + (pitch - 0.6) / 2
        gap = rng.uniform(0.55, 0.75) * width_m
        fill(0.4 * width_m, y, gap - 1.5, y + 0.6, WALL)
        fill(gap + 1.5, y, width_m - 3.0, y + 0.6, WALL)
        # Free specks inside the racks (empty shelf bays seen through).
        for _ in range(6):
            sx = rng.uniform(0.4 * width_m + 0.2, width_m - 3.2)
            fill(sx, y + 0.2, sx + 0.15, y + 0.4, FREE)
    # Sensor noise: single obstacle pixels here and there in the free space.
    for _ in range(w * h // 20000):
        x, y = rng.randrange(w), rng.randrange(h)
        if img[y][x] == FREE:
            img[y][x] = WALL

    out = Path(__file__).resolve().parent
    with open(out / f"{name}.pgm", "wb") as f:
        f.write(f"P5\n# {name}: synthetic floor, configs/maps/make-floor.py\n{w} {h}\n255\n".encode())
        f.write(bytes(v for row in img for v in row))
    (out / f"{name}.yaml").write_text(
        f"# {name}: a synthetic {width_m:g} x {height_m:g} m floor as SLAM publishes it "
        f"(configs/maps/make-floor.py)\n"
        f"image: {name}.pgm\nmode: trinary\nresolution: {res}\norigin: [0.0, 0.0, 0.0]\n"
        f"negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmap_type: occupancy\n")


if __name__ == "__main__":
    main()
