// scenes/heightmap.toml for POV-Ray 3.7 (benches/peers/povray.sh renders it). phongfig's
// right-handed (x, y, z) with z up is POV-Ray's left-handed <x, z, y>. The heightmap is a
// triangulated height_field with smoothed normals; no shadows (no_shadow), no antialiasing.
#version 3.7;
global_settings { assumed_gamma 1.0 ambient_light rgb 0.05 }
background { rgb <0.1, 0.1, 0.12> }
camera {
  perspective
  location <0, 4.5, -5.5>
  look_at <0, 0, 0>
  sky <0, 1, 0>
  right x * image_width / image_height
  angle 40
}
light_source { <1, 0.8, -0.5> * 1e5 color rgb 1.1 parallel point_at <0, 0, 0> }
height_field {
  png "../../scenes/heightmap.png"
  smooth
  // The unit square onto the domain [-3, 3] × [-2, 2], white at 0.6.
  translate <0, 0, 0>
  scale <6, 0.6, 4>
  translate <-3, 0, -2>
  texture {
    pigment { rgb <0.7, 0.6, 0.4> }
    finish { ambient 1 diffuse 1 phong 0.2 phong_size 30 }
  }
  no_shadow
}
