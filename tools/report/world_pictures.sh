#!/usr/bin/env bash
# Makes docs/img/world_*.png and docs/img/scan_through_smoke.png from the
# generated worlds of configs/campaign/disaster.yaml (seed 3), with
# build/bin/world_picture (built with the benchmarks).
set -euo pipefail
cd "$(dirname "$0")/../.."
pic=build/bin/world_picture
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
view() {  # name "generator args" "view args" title
  $pic --generate $2 --view $3 --out "$tmp/$1.ppm" --size 640 360
  $py tools/report/world_pictures.py view "$tmp/$1.ppm" "docs/img/world_$1.png" "$4"
}
view rubble "rubble 3 30 20 8 0.5" "-8 -4 9 30 22" "rubble (seed 3): broken walls, fallen slabs, column stubs, debris on rough ground"
view forest_yard "forest_yard 3 40 30 8 0.5" "-6 2 6 35 12" "forest_yard (seed 3): trees with leaf crowns, rocks, undulating ground"
view tunnel "tunnel 3 120 6 5 0.8" "-14 -5 4 15 5" "tunnel (seed 3): the portal of a 120 m horseshoe tunnel"
view tunnel_inside "tunnel 3 120 6 5 0.8" "50 0 2 0 0" "tunnel (seed 3): 50 m in, nothing along the axis within 50 m"
view smoke_hall "smoke_hall 3 30 20 8 0.5" "1 10 3 0 2" "smoke_hall (seed 3): inside the hall, the smoke layer under the roof, the plume, haze below"
# One sweep from inside the hall, 4.5 m up, with and without its smoke.
$pic --generate smoke_hall 3 30 20 8 0.5 --scan 8 10 4.5 --out "$tmp/clear.csv" --no-smoke
$pic --generate smoke_hall 3 30 20 8 0.5 --scan 8 10 4.5 --out "$tmp/smoke.csv"
$py tools/report/world_pictures.py scans "$tmp/clear.csv" "$tmp/smoke.csv" docs/img/scan_through_smoke.png \
  "one OS0-128 sweep in smoke_hall (seed 3) from (8, 10, 4.5), top down, coloured by height"
ls -la docs/img
