#!/bin/sh
# phongfig against POV-Ray 3.7, whole process, 1024 × 1024, 1 sample, 2 threads, on two
# scenes: scenes/heightmap.toml (heightmap.pov: a smooth triangulated height_field) and
# benches/peers/uvsphere64.toml (a 64 × 32 UV sphere, flat, orthographic; as a mesh2
# generated below). No shadows in either (no_shadow). Not run by cargo test.
#   apt-get install -y povray      # Debian's POV-Ray 3.7
#   cargo build --release && sh benches/peers/povray.sh
# Prints the median of 5 wall times of each program and their ratio.
set -e
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin="$root/target/release/phongfig"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# The UV sphere as phongfig builds it (poles on ±y, azimuth from +x towards +z), in
# POV-Ray's left-handed frame <x, y, -z>; quads split in two triangles.
awk -v S=64 -v R=32 'BEGIN {
  pi = atan2(0, -1)
  printf "#version 3.7;\nglobal_settings { assumed_gamma 1.0 ambient_light rgb 0.1 }\n"
  printf "background { rgb <0.02, 0.02, 0.03> }\n"
  printf "camera { orthographic location <0, 0, -10> look_at <0, 0, 0> right x*2.4 up y*2.4 }\n"
  printf "light_source { <0.4, 0.5, -0.77> * 1e5 color rgb 1.2 parallel point_at <0, 0, 0> }\n"
  printf "mesh2 {\n  vertex_vectors { %d,\n  <0, 1, 0>", 2 + (R - 1) * S
  for (i = 1; i < R; i++) for (j = 0; j < S; j++) {
    t = pi * i / R; p = 2 * pi * j / S
    printf ",\n  <%.17g, %.17g, %.17g>", sin(t) * cos(p), cos(t), -sin(t) * sin(p)
  }
  printf ",\n  <0, -1, 0> }\n"
  n = 2 * S * (R - 1)
  printf "  face_indices { %d", n
  last = 1 + (R - 1) * S
  for (j = 0; j < S; j++) printf ",\n  <0, %d, %d>", 1 + j, 1 + (j + 1) % S
  for (i = 1; i < R - 1; i++) for (j = 0; j < S; j++) {
    a = 1 + (i - 1) * S + j; b = 1 + (i - 1) * S + (j + 1) % S
    c = a + S; d = b + S
    printf ",\n  <%d, %d, %d>,\n  <%d, %d, %d>", a, c, d, a, d, b
  }
  for (j = 0; j < S; j++) printf ",\n  <%d, %d, %d>", last, 1 + (R - 2) * S + (j + 1) % S, 1 + (R - 2) * S + j
  printf " }\n"
  printf "  texture { pigment { rgb <0.2, 0.3, 0.8> } finish { ambient 1 diffuse 1 phong 0.6 phong_size 60 } }\n"
  printf "  no_shadow\n}\n"
}' > "$out/uvsphere64.pov"
cp "$here/heightmap.pov" "$out/heightmap.pov"
sed -i "s|\.\./\.\./scenes/heightmap.png|$root/scenes/heightmap.png|" "$out/heightmap.pov"

median() { sort -n | sed -n 3p; }
wall() { s=$(date +%s.%N); "$@" >/dev/null 2>&1; e=$(date +%s.%N); echo "$e - $s" | bc; }
compare() {
  name=$1; pov=$2; scene=$3
  p=$(for k in 1 2 3 4 5; do wall povray +I"$pov" +O"$out/pov.png" +W1024 +H1024 -D -A +WT2 +FN; done | median)
  f=$(for k in 1 2 3 4 5; do wall "$bin" render "$scene" -o "$out/pf.png" --width 1024 --height 1024 --samples 1; done | median)
  printf '| %s | %.3f s | %.3f s | %.1f× |\n' "$name" "$f" "$p" "$(echo "$p / $f" | bc -l)"
}
povray --version 2>&1 | grep -m1 'POV-Ray'
echo '| scene | phongfig | POV-Ray | ratio |'
echo '|---|---:|---:|---:|'
compare "scenes/heightmap.toml" "$out/heightmap.pov" "$root/scenes/heightmap.toml"
compare "64 × 32 UV sphere, flat, orthographic" "$out/uvsphere64.pov" "$here/uvsphere64.toml"
