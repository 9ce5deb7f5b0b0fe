#!/bin/sh
# Whole-process wall time of `phongfig render` at 1024 × 1024, 1 sample, for every shipped
# scene and the scenes of this folder: the median of 5 runs, and Mpix/s from it.
#   sh benches/scenes/time.sh [path/to/phongfig]
set -e
bin=${1:-target/release/phongfig}
out=$(mktemp -d)
for scene in scenes/*.toml benches/scenes/*.toml; do
  times=""
  for run in 1 2 3 4 5; do
    s=$(date +%s.%N)
    "$bin" render "$scene" -o "$out/x.png" --width 1024 --height 1024 --samples 1 >/dev/null
    e=$(date +%s.%N)
    times="$times $(echo "$e - $s" | bc)"
  done
  median=$(echo $times | tr ' ' '\n' | sort -n | sed -n 3p)
  printf '| %s | %.3f s | %.1f |\n' "$scene" "$median" "$(echo "1.048576 / $median" | bc -l)"
done
rm -rf "$out"
