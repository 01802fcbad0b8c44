#!/usr/bin/env bash
# Plan time against map size: `dodge bench table1` with ROBOTS robots (default 20) on RUNS seeded
# terrains (default 1) per square size, for Voronoi, DARP, the learned planner with its default
# block and, up to 49x49 (beyond, a plan takes many minutes), the learned planner at cell level
# (--block 1). Writes into OUT (default docs/bench/cost-curve): cost.csv (planner, side, cells,
# median plan s, worst ratio), cost.svg (log-log, one line per planner, each with the exponent of
# a least-squares fit of log time on log cells in its legend) and the bench folders it ran (their
# report.md, runs.csv and summary.csv: the pictures of large plans are megabytes).
#   bench/cost-curve.sh [ROBOTS] [RUNS] [OUT]   (build/release must be built)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
dodge="${DODGE_BUILD_DIR:-$root/build/release}/cli/dodge"
robots="${1:-20}" runs="${2:-1}" out="${3:-$root/docs/bench/cost-curve}"
sides=(20 30 40 49 64 96 128 192 256)
cell_level=(20 30 40 49)
mkdir -p "$out"
csv="$out/cost.csv"
echo "planner,side,cells,plan_seconds_median,ratio_worst" >"$csv"
row() {  # planner label, side, summary.csv, the summary's planner name
  awk -F, -v label="$1" -v side="$2" -v name="$4" 'NR > 1 && $1 == name {print label "," side "," side * side "," $12 "," $8}' "$3"
}
for side in "${sides[@]}"; do
  dir="$out/bench-$side"
  "$dodge" bench table1 --size "${side}x${side}" --robots "$robots" --runs "$runs" --planners voronoi,darp,dodge \
    --threads 1 --out "$dir" >/dev/null 2>&1
  for p in voronoi darp dodge; do row "$p" "$side" "$dir/summary.csv" "$p" >>"$csv"; done
  find "$dir" -type f ! -name runs.csv ! -name summary.csv ! -name report.md -delete
done
for side in "${cell_level[@]}"; do
  dir="$out/bench-$side-block1"
  "$dodge" bench table1 --size "${side}x${side}" --robots "$robots" --runs "$runs" --planners dodge --block 1 \
    --threads 1 --out "$dir" >/dev/null 2>&1
  row "dodge --block 1" "$side" "$dir/summary.csv" dodge >>"$csv"
  find "$dir" -type f ! -name runs.csv ! -name summary.csv ! -name report.md -delete
done
python3 - "$csv" "$out/cost.svg" "$robots" "$runs" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
robots, runs = sys.argv[3], sys.argv[4]
series = {}
for r in rows:
    series.setdefault(r["planner"], []).append((int(r["cells"]), max(float(r["plan_seconds_median"]), 1e-4)))
def fit(points):  # least squares of log t on log n: t ~ n^k
    xs = [math.log(n) for n, _ in points]; ys = [math.log(t) for _, t in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else float("nan")
W, H, L, R, T, B = 720, 460, 70, 250, 40, 50
n_lo, n_hi = 100, 100000
t_lo, t_hi = 1e-4, 1e3
X = lambda n: L + (math.log10(n) - math.log10(n_lo)) / (math.log10(n_hi) - math.log10(n_lo)) * (W - L - R)
Y = lambda t: H - B - (math.log10(t) - math.log10(t_lo)) / (math.log10(t_hi) - math.log10(t_lo)) * (H - T - B)
colours = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"]
svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
       f'<rect width="{W}" height="{H}" fill="white"/>',
       f'<text x="{L}" y="20" font-size="14">Plan time against cells, {robots} robots, median of {runs} terrain(s) per size</text>']
for e in range(2, 6):
    x = X(10 ** e)
    svg.append(f'<line x1="{x:.1f}" y1="{T}" x2="{x:.1f}" y2="{H - B}" stroke="#ddd"/>')
    svg.append(f'<text x="{x:.1f}" y="{H - B + 16}" text-anchor="middle">1e{e}</text>')
for e in range(-4, 4):
    y = Y(10 ** e)
    svg.append(f'<line x1="{L}" y1="{y:.1f}" x2="{W - R}" y2="{y:.1f}" stroke="#ddd"/>')
    svg.append(f'<text x="{L - 6}" y="{y + 4:.1f}" text-anchor="end">1e{e} s</text>')
svg.append(f'<text x="{(L + W - R) / 2}" y="{H - 12}" text-anchor="middle">cells (rows x cols, log)</text>')
for i, (name, pts) in enumerate(series.items()):
    pts.sort()
    c = colours[i % len(colours)]
    path = " ".join(f"{X(n):.1f},{Y(t):.1f}" for n, t in pts)
    svg.append(f'<polyline points="{path}" fill="none" stroke="{c}" stroke-width="2"/>')
    for n, t in pts:
        svg.append(f'<circle cx="{X(n):.1f}" cy="{Y(t):.1f}" r="3" fill="{c}"/>')
    y = T + 20 + 22 * i
    svg.append(f'<line x1="{W - R + 15}" y1="{y}" x2="{W - R + 40}" y2="{y}" stroke="{c}" stroke-width="2"/>')
    svg.append(f'<text x="{W - R + 46}" y="{y + 4}">{name}: t ~ cells^{fit(pts):.2f}</text>')
    print(f"{name}: exponent {fit(pts):.2f}")
svg.append("</svg>")
open(sys.argv[2], "w").write("\n".join(svg) + "\n")
PY
