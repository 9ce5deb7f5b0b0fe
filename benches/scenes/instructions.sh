#!/bin/sh
# Instructions per pixel of one render, counted by callgrind (repeatable where wall time on
# a shared machine is not): the whole process less PNG encoding and scene loading, over
# the pixels. Needs valgrind.
#   sh benches/scenes/instructions.sh target/release/phongfig scenes/waves.toml 512
bin=$1; scene=$2; size=${3:-512}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
valgrind --tool=callgrind --callgrind-out-file="$out/cg" "$bin" render "$scene" -o "$out/x.png" \
  --width "$size" --height "$size" --samples 1 >/dev/null 2>&1
callgrind_annotate --inclusive=yes "$out/cg" 2>/dev/null > "$out/txt"
count() { grep -E "$1" "$out/txt" | head -1 | awk '{gsub(",", "", $1); print $1}'; }
total=$(count "PROGRAM TOTALS")
png=$(count "src/output.rs:phongfig::output::encode_png")
load=$(count "src/scene/mod.rs:phongfig::scene::Scene::load")
echo $(( (total - ${png:-0} - ${load:-0}) / (size * size) ))
