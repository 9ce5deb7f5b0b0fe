//! Property tests of the lighting model and the renderer (proptest), over random materials,
//! lights of all three kinds (degenerate-but-valid ones included: focus 0, outer angles near
//! 0° and 180°, shininess 0 and 10⁶, attenuation with a1 = a2 = 0), normals, view vectors
//! and scales from 1e-6 to 1e6.
//!
//! Every property states its invariant and tolerance. Case counts are bounded so that the
//! whole module runs in seconds under `cargo test --release`. Failures are not persisted to
//! disk (`failure_persistence: None`): a case that proptest finds is copied, minimised, into
//! `regressions.rs` by hand.
#![allow(non_snake_case)] // N, L, V, R, H are the lecture's names.

use glam::{DQuat, DVec2, DVec3};
use phongfig::camera::{Camera, Projection};
use phongfig::color::Encoding;
use phongfig::lighting::{
    Attenuation, Emitter, Light, Lighting, Material, Rgb, SpecularModel, SpotCone, Term, Terms, reflect,
    shade, specular_factor,
};
use phongfig::render::{Layer, encode, fast, render, render_linear};
use phongfig::scene::{ImageSettings, LoadOptions, Object, Scene, Shading};
use phongfig::surface::{Bump, HeightKind, HeightMap, Heightfield, PolySphere, Sphere, Surface, Wave};
use proptest::prelude::*;
use proptest::test_runner::Config;
use std::f64::consts::PI;

/// `cases` cases, no failure files written next to the sources.
fn config(cases: u32) -> Config {
    Config { cases, failure_persistence: None, ..Config::default() }
}

// ---------------------------------------------------------------------------------------
// Strategies.

/// 10^e for e uniform in [−6, 6]: a scale anywhere from 1e-6 to 1e6.
fn scale() -> impl Strategy<Value = f64> {
    (-6.0f64..=6.0).prop_map(|e| 10f64.powf(e))
}

/// A coefficient or intensity channel: 0, a value in [0, 1], or any scale.
fn channel() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), 0.0f64..=1.0, scale()]
}

fn rgb() -> impl Strategy<Value = Rgb> {
    prop_oneof![channel().prop_map(Rgb::splat), (channel(), channel(), channel()).prop_map(Rgb::from)]
}

/// A unit vector, uniform on the sphere, or one of the axes exactly.
fn unit() -> impl Strategy<Value = DVec3> {
    prop_oneof![
        4 => (-1.0f64..=1.0, 0.0f64..2.0 * PI).prop_map(|(z, phi)| {
            let s = (1.0 - z * z).max(0.0).sqrt();
            DVec3::new(s * phi.cos(), s * phi.sin(), z).normalize()
        }),
        1 => prop_oneof![Just(DVec3::X), Just(DVec3::Y), Just(DVec3::Z), Just(-DVec3::Z)],
    ]
}

/// A point with each coordinate ± a scale (or 0).
fn point() -> impl Strategy<Value = DVec3> {
    let coordinate = prop_oneof![1 => Just(0.0), 4 => (scale(), any::<bool>()).prop_map(|(s, neg)| if neg { -s } else { s })];
    (coordinate.clone(), coordinate.clone(), coordinate).prop_map(DVec3::from)
}

/// Shininess α: 0, fractional, lecture-sized, or up to 10⁶.
fn shininess() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), 0.0f64..1.0, 1.0f64..200.0, scale(), Just(1e6)]
}

fn material() -> impl Strategy<Value = Material> {
    (rgb(), rgb(), rgb(), rgb(), shininess()).prop_map(|(k_e, k_a, k_d, k_s, alpha)| Material {
        k_e,
        k_a,
        k_d,
        k_s,
        alpha,
    })
}

/// a0 > 0 and a1, a2 ≥ 0 (each 0 a quarter of the time): valid and non-increasing.
fn attenuation() -> impl Strategy<Value = Attenuation> {
    let optional = prop_oneof![1 => Just(0.0), 3 => scale()];
    (scale(), optional.clone(), optional).prop_map(|(a0, a1, a2)| Attenuation { a0, a1, a2 })
}

/// θ_outer in degrees, as a scene file gives it: near 0, ordinary, or near 180.
fn outer_angle_deg() -> impl Strategy<Value = f64> {
    prop_oneof![
        (-9.0f64..0.0).prop_map(|e| 10f64.powf(e)),
        1.0f64..179.0,
        (-9.0f64..0.0).prop_map(|e| 180.0 - 10f64.powf(e)),
    ]
}

/// Spot focus: 0 (uniform), ordinary, or huge.
fn focus() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), 0.0f64..50.0, scale()]
}

fn cone() -> impl Strategy<Value = SpotCone> {
    (unit(), focus(), outer_angle_deg())
        .prop_map(|(axis, alpha, deg)| SpotCone::new(axis, alpha, deg.to_radians()).unwrap())
}

/// A light of any kind, positioned at a random distance and direction from `p`.
fn light_near(p: DVec3) -> impl Strategy<Value = Light> {
    let directional = unit().prop_map(|direction| Emitter::Directional { direction });
    let position = move || (unit(), scale()).prop_map(move |(u, d)| p + d * u);
    let point = (position(), attenuation())
        .prop_map(|(position, attenuation)| Emitter::Point { position, attenuation });
    let spot = (position(), attenuation(), cone()).prop_map(|(position, attenuation, cone)| Emitter::Spot {
        position,
        attenuation,
        cone,
    });
    (rgb(), prop_oneof![directional, point, spot])
        .prop_map(|(intensity, emitter)| Light { intensity, emitter })
}

fn model() -> impl Strategy<Value = SpecularModel> {
    prop_oneof![Just(SpecularModel::Phong), Just(SpecularModel::BlinnPhong)]
}

/// One shading problem: a point, N, V, a material, 1–4 lights, I_a and the model.
#[derive(Clone, Debug)]
struct Problem {
    p: DVec3,
    N: DVec3,
    V: DVec3,
    material: Material,
    lights: Vec<Light>,
    I_a: Rgb,
    model: SpecularModel,
}

impl Problem {
    fn shade(&self) -> Terms {
        self.shade_with(&self.lights, &self.material)
    }

    fn shade_with(&self, lights: &[Light], material: &Material) -> Terms {
        let lighting = Lighting { I_a: self.I_a, lights, model: self.model };
        shade(self.p, self.N, self.V, material, &lighting)
    }
}

fn problem(max_lights: usize) -> impl Strategy<Value = Problem> {
    point().prop_flat_map(move |p| {
        (unit(), unit(), material(), prop::collection::vec(light_near(p), 1..=max_lights), rgb(), model())
            .prop_map(move |(N, V, material, lights, I_a, model)| Problem {
                p,
                N,
                V,
                material,
                lights,
                I_a,
                model,
            })
    })
}

const TERMS: [Term; 4] = [Term::Emission, Term::Ambient, Term::Diffuse, Term::Specular];

/// |a − b| ≤ rel·max(|a|, |b|) + abs on every channel.
fn close(a: Rgb, b: Rgb, rel: f64, abs: f64) -> bool {
    (a - b).abs().cmple(rel * a.abs().max(b.abs()) + Rgb::splat(abs)).all()
}

// ---------------------------------------------------------------------------------------
// The lighting model.

proptest! {
    #![proptest_config(config(256))]

    /// Every term is finite and ≥ 0 on every channel; the total is exactly (tolerance 0)
    /// emission + ambient + diffuse + specular; and shading `Material::only(term)` gives the
    /// same term exactly (what `--terms` relies on).
    #[test]
    fn terms_are_finite_non_negative_and_add_up_to_the_total(pr in problem(4)) {
        let t = pr.shade();
        for term in TERMS {
            let c = t.get(term);
            prop_assert!(c.is_finite() && c.cmpge(Rgb::ZERO).all(), "{term:?} = {c}");
            prop_assert_eq!(pr.shade_with(&pr.lights, &pr.material.only(term)).get(term), c, "{:?} alone", term);
        }
        prop_assert_eq!(t.total(), t.emission + t.ambient + t.diffuse + t.specular);
    }

    /// With one light, diffuse and specular are exactly 0 wherever the light gives no
    /// incidence or N·L ≤ 0 (L as [`Light::incidence`] computes it). Half of the lights are
    /// put below the tangent plane on purpose.
    #[test]
    fn no_diffuse_or_specular_from_below_the_horizon(pr in problem(1), flip in any::<bool>()) {
        let mut pr = pr;
        let N = pr.N;
        if flip {
            // Mirror the light to the other side of the tangent plane.
            let light = &mut pr.lights[0];
            let mirror = |v: DVec3| v - 2.0 * v.dot(N) * N;
            light.emitter = match light.emitter {
                Emitter::Directional { direction } => Emitter::Directional { direction: mirror(direction).normalize() },
                Emitter::Point { position, attenuation } => Emitter::Point { position: pr.p + mirror(position - pr.p), attenuation },
                Emitter::Spot { position, attenuation, cone } => Emitter::Spot { position: pr.p + mirror(position - pr.p), attenuation, cone },
            };
        }
        let t = pr.shade();
        match pr.lights[0].incidence(pr.p) {
            Some(inc) if N.dot(inc.L) > 0.0 => {}
            _ => {
                prop_assert_eq!(t.diffuse, Rgb::ZERO);
                prop_assert_eq!(t.specular, Rgb::ZERO);
            }
        }
    }

    /// A spot gives no incidence (so exactly 0 diffuse and specular) at points whose angle θ
    /// from its axis exceeds θ_outer by a margin of 1e-9 rad + 1e-6·θ_outer, plus 1e-7 rad
    /// for θ_outer > 3 rad (near π, 1 − cos θ ≈ 2 resolves angles only to ~3e-8 rad); with
    /// focus 0 it is uniform inside the cone (same margin): f_spot = 1, so f = f_att(d) to
    /// 1e-12 relative.
    #[test]
    fn spot_contributes_nothing_outside_its_cone(
        cone in cone(),
        position in point(),
        outside in 0.0f64..=1.0,
        inside in 0.0f64..1.0,
        spin in 0.0f64..2.0 * PI,
        distance in scale(),
        attenuation in attenuation(),
        pr in problem(1),
    ) {
        let D = cone.axis();
        let margin = 1e-9 + 1e-6 * cone.outer_angle() + if cone.outer_angle() > 3.0 { 1e-7 } else { 0.0 };
        // u at angle θ from D: rotate D about an axis perpendicular to it.
        let axis = D.any_orthonormal_vector();
        let axis = DQuat::from_axis_angle(D, spin) * axis;
        let at_angle = |theta: f64| DQuat::from_axis_angle(axis, theta) * D;
        // Far enough that p − position keeps its direction to ~1e-13.
        let distance = distance.max(1e3 * position.abs().max_element());
        let light = Light { intensity: Rgb::ONE, emitter: Emitter::Spot { position, attenuation, cone } };

        let theta_min = cone.outer_angle() + margin;
        if theta_min < PI {
            let u = at_angle(theta_min + outside * (PI - theta_min));
            let p = position + distance * u;
            prop_assert!(light.incidence(p).is_none(), "θ − θ_outer = {}", u.angle_between(D) - cone.outer_angle());
            let lights = [light];
            let lighting = Lighting { I_a: pr.I_a, lights: &lights, model: pr.model };
            let t = shade(p, pr.N, pr.V, &pr.material, &lighting);
            prop_assert_eq!(t.diffuse, Rgb::ZERO);
            prop_assert_eq!(t.specular, Rgb::ZERO);
        }
        let theta_max = cone.outer_angle() - margin;
        if theta_max > 0.0 {
            let uniform = SpotCone::new(D, 0.0, cone.outer_angle()).unwrap();
            let light = Light { emitter: Emitter::Spot { position, attenuation, cone: uniform }, ..light };
            let p = position + distance * at_angle(inside * theta_max);
            let inc = light.incidence(p);
            prop_assert!(inc.is_some(), "no incidence inside the cone");
            let want = attenuation.factor((p - position).length());
            let got = inc.unwrap().factor;
            prop_assert!((got - want).abs() <= 1e-12 * want, "f = {got:e}, f_att = {want:e}");
        }
    }

    /// Multiplying every I_j by s ∈ [1e-6, 1e6] multiplies diffuse and specular by s
    /// (relative tolerance 1e-12, plus 1e-290·s absolute for subnormal underflow) and leaves
    /// emission and ambient exactly unchanged.
    #[test]
    fn light_intensity_scales_diffuse_and_specular_only(pr in problem(4), s in scale()) {
        let before = pr.shade();
        let scaled: Vec<Light> = pr.lights.iter().map(|l| Light { intensity: l.intensity * s, ..*l }).collect();
        let after = pr.shade_with(&scaled, &pr.material);
        prop_assert_eq!(after.emission, before.emission);
        prop_assert_eq!(after.ambient, before.ambient);
        for (term, a, b) in [("diffuse", after.diffuse, before.diffuse), ("specular", after.specular, before.specular)] {
            prop_assert!(close(a, b * s, 1e-12, 1e-290 * s.max(1.0)), "{term}: {a} vs {b} · {s:e}");
        }
    }

    /// Phong and Blinn-Phong agree where they must. With N·L > 0 and V = R (the mirror
    /// direction) both factors are 1, Phong's maximum; with L = V = N both are 1; for α = 0
    /// both are 1 (0^0 = 1) unless L = −V. Tolerance 1e-14·(1 + α), the rounding of R·V
    /// raised to α. Phong's factor never exceeds 1 by more than that, for any V.
    #[test]
    fn phong_and_blinn_phong_agree_at_the_mirror_direction(
        N in unit(), L in unit(), V in unit(), alpha in shininess(),
    ) {
        let tol = 1e-14 * (1.0 + alpha);
        let L = if N.dot(L) > 0.0 { L } else { L - 2.0 * N.dot(L) * N };
        prop_assume!(N.dot(L) > 1e-6);
        let R = reflect(N, L).normalize();
        for model in [SpecularModel::Phong, SpecularModel::BlinnPhong] {
            let at_mirror = specular_factor(model, N, L, R, alpha);
            prop_assert!((at_mirror - 1.0).abs() <= tol, "{model:?} at V = R: {at_mirror}");
            let head_on = specular_factor(model, N, N, N, alpha);
            prop_assert!((head_on - 1.0).abs() <= tol, "{model:?} at L = V = N: {head_on}");
            if (L + V).length() > 1e-12 {
                prop_assert_eq!(specular_factor(model, N, L, V, 0.0), 1.0, "{:?} at α = 0", model);
            }
        }
        prop_assert!(specular_factor(SpecularModel::Phong, N, L, V, alpha) <= 1.0 + tol);
    }

    /// For a0 > 0 and a1, a2 ≥ 0, f_att(d) is non-increasing in d ≥ 0 exactly (tolerance 0:
    /// every operation is monotone under rounding), and a point light's incidence factor at
    /// distances d1 ≤ d2 along one ray is non-increasing to 1e-12 relative.
    #[test]
    fn attenuation_is_non_increasing_in_distance(
        a in attenuation(), d1 in prop_oneof![Just(0.0), scale()], d2 in prop_oneof![Just(0.0), scale()],
        position in point(), u in unit(),
    ) {
        let (near, far) = if d1 <= d2 { (d1, d2) } else { (d2, d1) };
        prop_assert!(a.factor(near) >= a.factor(far), "f({near:e}) = {:e} < f({far:e}) = {:e}", a.factor(near), a.factor(far));
        prop_assert!(a.factor(far) > 0.0 && a.factor(near).is_finite());
        let light = Light { intensity: Rgb::ONE, emitter: Emitter::Point { position, attenuation: a } };
        // Distances at least 1e-3·|position| so that p − position keeps them to ~1e-13.
        let floor = 1e-3 * position.abs().max_element();
        let (near, far) = (near.max(floor), far.max(floor));
        if near > 0.0 {
            let f_near = light.incidence(position + near * u).unwrap().factor;
            let f_far = light.incidence(position + far * u).unwrap().factor;
            prop_assert!(f_far <= f_near * (1.0 + 1e-12), "{f_far:e} > {f_near:e}");
        }
    }
}

/// a0 > 0 and a1 < 0 < a2 with a1² just below 4·a0·a2, on both sides of the validator's
/// margin (it accepts a1² < 4·a0·a2·(1 − 10⁻³), i.e. a shave ≳ 5·10⁻⁴ here). Also gives the
/// minimum d = −a1/(2·a2).
fn borderline_attenuation() -> impl Strategy<Value = (Attenuation, f64)> {
    let shaves = vec![1e-16, 1e-9, 4.9e-4, 5.01e-4, 5.1e-4, 6e-4, 1e-3, 1e-2, 0.1];
    (scale(), scale(), prop::sample::select(shaves)).prop_map(|(a0, a2, shave)| {
        let a1 = -2.0 * (a0 * a2).sqrt() * (1.0 - shave);
        (Attenuation { a0, a1, a2 }, -a1 / (2.0 * a2))
    })
}

proptest! {
    #![proptest_config(config(1024))]

    /// Whenever `Attenuation::is_positive_for_all_distances` accepts coefficients (as the
    /// scene validator does), f_att(d) is finite and > 0 at every d ≥ 0, in f64 and in the
    /// fast path's f32: here at the minimum of a0 + a1·d + a2·d² (a1 < 0) and 8 ulps either
    /// side. Tolerance: none (the property is about the sign of the float result).
    #[test]
    fn accepted_attenuation_is_finite_and_positive((a, d_min) in borderline_attenuation()) {
        prop_assume!(a.is_positive_for_all_distances());
        // d_min and its neighbours, 8 ulps either side (d_min > 0, so the bits are ordered).
        for k in -8i64..=8 {
            let d = f64::from_bits(d_min.to_bits().wrapping_add_signed(k));
            let f = a.factor(d);
            prop_assert!(f.is_finite() && f > 0.0, "{a:?} at d = {d:?}: f_att = {f:e}");
            let (a0, a1, a2, d) = (a.a0 as f32, a.a1 as f32, a.a2 as f32, d as f32);
            let f32_factor = 1.0 / (a0 + a1 * d + a2 * d * d);
            prop_assert!(f32_factor.is_finite() && f32_factor > 0.0, "{a:?} at d = {d:?}: f32 f_att = {f32_factor:e}");
        }
    }
}

// ---------------------------------------------------------------------------------------
// The renderer.

/// 32 × 32 pixels, one sample, sRGB.
fn small() -> ImageSettings {
    ImageSettings { width: 32, height: 32, samples: 1, encoding: Encoding::Srgb, ..ImageSettings::default() }
}

/// A scene around one analytic sphere of radius r at c, with lights placed relative to it,
/// seen from a few radii away: every length is a multiple of r, with r from 1e-6 to 1e6.
fn sphere_scene() -> impl Strategy<Value = Scene> {
    (scale(), (-10.0f64..10.0, -10.0f64..10.0, -10.0f64..10.0)).prop_flat_map(|(r, k)| {
        let c = r * DVec3::from(k);
        let projection = prop_oneof![
            (2.2f64..4.0).prop_map(move |h| Projection::Orthographic { view_height: h * r }),
            (20.0f64..60.0).prop_map(|deg| Projection::Perspective { fov_y: deg.to_radians() }),
        ];
        let camera = (unit(), 4.0f64..12.0, unit(), projection)
            .prop_filter_map("up parallel to forward", move |(dir, dist, up, projection)| {
                Camera::look_at(c + dist * r * dir, c, up, projection)
            });
        let intensity = (0.0f64..2.0, 0.0f64..2.0, 0.0f64..2.0).prop_map(Rgb::from);
        let placed = move || (unit(), 1.5f64..20.0).prop_map(move |(u, k)| c + k * r * u);
        let falloff = move || {
            (0.1f64..10.0, prop_oneof![Just(0.0), 0.0f64..1.0], prop_oneof![Just(0.0), 0.0f64..1.0])
                // a2 within the numbers a scene may hold (it reaches 10¹² at r = 10⁻⁶).
                .prop_map(move |(a0, a1, a2)| Attenuation { a0, a1: a1 / r, a2: (a2 / (r * r)).min(1e9) })
        };
        let emitter = prop_oneof![
            unit().prop_map(|direction| Emitter::Directional { direction }),
            (placed(), falloff())
                .prop_map(|(position, attenuation)| Emitter::Point { position, attenuation }),
            (placed(), falloff(), unit(), focus(), outer_angle_deg()).prop_map(
                move |(position, attenuation, jitter, alpha, deg)| {
                    let axis = (c - position).normalize() + 0.5 * jitter;
                    let cone = SpotCone::new(axis, alpha.min(1e3), deg.to_radians()).unwrap();
                    Emitter::Spot { position, attenuation, cone }
                }
            ),
        ];
        let light = (intensity, emitter).prop_map(|(intensity, emitter)| Light { intensity, emitter });
        let unit_rgb = || (0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0).prop_map(Rgb::from);
        let material =
            (unit_rgb(), unit_rgb(), unit_rgb(), unit_rgb(), prop_oneof![Just(0.0), 0.0f64..300.0])
                .prop_map(|(k_e, k_a, k_d, k_s, alpha)| Material { k_e: 0.2 * k_e, k_a, k_d, k_s, alpha });
        (camera, prop::collection::vec(light, 1..=3), material, model(), unit_rgb(), unit_rgb()).prop_map(
            move |(camera, lights, material, model, ambient, background)| Scene {
                model,
                ambient: 0.3 * ambient,
                background,
                image: small(),
                camera,
                objects: vec![Object {
                    surface: Surface::Sphere(Sphere { center: c, radius: r }),
                    material,
                    shading: Shading::Phong,
                }],
                lights,
            },
        )
    })
}

/// The scene rotated by `q` about `c`: camera, lights and objects alike.
fn rotated(scene: &Scene, q: DQuat, c: DVec3) -> Scene {
    let at = |p: DVec3| c + q * (p - c);
    let cam = &scene.camera;
    let camera =
        Camera { eye: at(cam.eye), forward: q * cam.forward, right: q * cam.right, up: q * cam.up, ..*cam };
    let lights = scene
        .lights
        .iter()
        .map(|l| {
            let emitter = match l.emitter {
                Emitter::Directional { direction } => Emitter::Directional { direction: q * direction },
                Emitter::Point { position, attenuation } => {
                    Emitter::Point { position: at(position), attenuation }
                }
                Emitter::Spot { position, attenuation, cone } => Emitter::Spot {
                    position: at(position),
                    attenuation,
                    cone: SpotCone::new(q * cone.axis(), cone.focus(), cone.outer_angle()).unwrap(),
                },
            };
            Light { emitter, ..*l }
        })
        .collect();
    let objects = scene
        .objects
        .iter()
        .map(|o| match &o.surface {
            Surface::Sphere(s) => {
                Object { surface: Surface::Sphere(Sphere { center: at(s.center), ..*s }), ..o.clone() }
            }
            _ => panic!("only analytic spheres are rotation invariant"),
        })
        .collect();
    Scene { camera, lights, objects, ..scene.clone() }
}

/// RGBA bytes of a render.
fn bytes(scene: &Scene) -> Vec<u8> {
    render(scene).unwrap().data().to_vec()
}

/// RGBA bytes of the f64 path's render (the reference the fast path is measured against).
fn reference_bytes(scene: &Scene) -> Vec<u8> {
    encode(&render_linear(scene, &[Layer::Total]).unwrap()[0], scene.image.encoding).data().to_vec()
}

proptest! {
    #![proptest_config(config(64))]

    /// Rotating the whole scene (camera, lights, sphere) by any rotation about the sphere's
    /// centre changes no channel of any pixel by more than one 8-bit level (32 × 32, one
    /// sample, analytic sphere, all three kinds of light, r from 1e-6 to 1e6), on the fast
    /// f32 path (`render`) and on the f64 path (`render_linear`) alike.
    #[test]
    fn rotating_the_scene_about_the_sphere_leaves_the_image_unchanged(
        scene in sphere_scene(), axis in unit(), angle in 0.0f64..2.0 * PI,
    ) {
        let Surface::Sphere(sphere) = &scene.objects[0].surface else { unreachable!() };
        let turned = rotated(&scene, DQuat::from_axis_angle(axis, angle), sphere.center);
        for (path, render) in [("fast", bytes as fn(&Scene) -> Vec<u8>), ("f64", reference_bytes)] {
            let (a, b) = (render(&scene), render(&turned));
            let diffs: Vec<u8> = a.iter().zip(&b).map(|(x, y)| x.abs_diff(*y)).collect();
            let worst = diffs.iter().copied().max().unwrap_or(0);
            let count = diffs.iter().filter(|&&d| d > 1).count();
            prop_assert!(worst <= 1, "{path} path: {count} channels differ by more than 1 level (worst {worst})");
        }
    }
}

proptest! {
    #![proptest_config(config(64))]

    /// The fast f32 path and the f64 path agree within the bound `phongfig bench` measures
    /// on its scene (0 levels there): here, over random sphere scenes at scales 1e-6 … 1e6
    /// and every kind of light, no channel differs by more than 1 level except where a
    /// silhouette sample flips between hit and miss (f32 and f64 discriminants of opposite
    /// sign), which at most 2 % of the pixels may do; at least 97 % of pixels are identical.
    #[test]
    fn fast_and_f64_paths_agree(scene in sphere_scene()) {
        let (fast, exact) = (bytes(&scene), reference_bytes(&scene));
        let pixels = fast.len() / 4;
        let px_diff = |k: usize| (0..3).map(|c| fast[4 * k + c].abs_diff(exact[4 * k + c])).max().unwrap();
        let flips = (0..pixels).filter(|&k| px_diff(k) > 1).count();
        let differing = (0..pixels).filter(|&k| px_diff(k) > 0).count();
        prop_assert!(flips as f64 <= 0.02 * pixels as f64, "{flips} pixels differ by more than a level");
        prop_assert!(differing as f64 <= 0.03 * pixels as f64, "{differing} pixels differ");
    }
}

/// A mixed scene for the thread-count property: analytic and polygonal spheres (every
/// shading), a heightfield (plane, bumps, waves or a small heightmap) and lights of every
/// kind.
fn mixed_scene() -> impl Strategy<Value = Scene> {
    let shading = prop_oneof![Just(Shading::Flat), Just(Shading::Gouraud), Just(Shading::Phong)];
    let sphere = (
        (-1.5f64..1.5, -1.0f64..1.0, -1.0f64..1.0),
        0.2f64..1.0,
        prop::option::of((3usize..24, 2usize..16)),
        shading,
        material(),
    )
        .prop_map(|(c, radius, tess, shading, material)| {
            let sphere = Sphere { center: DVec3::from(c), radius };
            match tess {
                None => Object { surface: Surface::Sphere(sphere), material, shading: Shading::Phong },
                Some((segments, rings)) => Object {
                    surface: Surface::Polygonal(PolySphere::new(sphere, segments, rings)),
                    material,
                    shading,
                },
            }
        });
    let kind = prop_oneof![
        Just(HeightKind::Plane),
        (-1.0f64..1.0, -1.0f64..1.0, -0.8f64..0.8, 0.1f64..1.0).prop_map(|(x, y, height, width)| {
            HeightKind::Bumps(vec![Bump { center: DVec2::new(x, y), height, width }])
        }),
        (0.01f64..0.3, 0.2f64..2.0, 0.0f64..2.0 * PI).prop_map(|(amplitude, wavelength, a)| {
            HeightKind::Waves(vec![Wave { amplitude, wavelength, direction: DVec2::from_angle(a), phase: a }])
        }),
        (prop::collection::vec(0.0f32..1.0, 20), -1.0f64..1.0).prop_map(|(samples, scale)| {
            HeightKind::Image(HeightMap { width: 5, height: 4, samples, scale })
        }),
    ];
    let field = (kind, -1.5f64..-0.5, material()).prop_map(|(kind, base, material)| Object {
        surface: Surface::Heightfield(Heightfield::new(kind, base, DVec2::splat(-3.0), DVec2::splat(3.0))),
        material,
        shading: Shading::Phong,
    });
    let objects = (prop::collection::vec(sphere, 0..=3), prop::option::of(field)).prop_map(|(mut v, f)| {
        v.extend(f);
        v
    });
    let eye = (-3.0f64..3.0, -3.0f64..3.0, 4.0f64..10.0).prop_map(DVec3::from);
    let projection = prop_oneof![
        Just(Projection::Orthographic { view_height: 4.0 }),
        Just(Projection::Perspective { fov_y: 50f64.to_radians() }),
    ];
    let camera = (eye, projection)
        .prop_filter_map("degenerate", |(eye, p)| Camera::look_at(eye, DVec3::ZERO, DVec3::Y, p));
    let image = (8u32..=32, 8u32..=32, 1u32..=2).prop_map(|(width, height, samples)| ImageSettings {
        width,
        height,
        samples,
        encoding: Encoding::Srgb,
        ..ImageSettings::default()
    });
    (
        objects,
        prop::collection::vec(light_near(DVec3::new(0.0, 0.0, 3.0)), 1..=4),
        camera,
        image,
        model(),
        rgb(),
    )
        .prop_map(|(objects, lights, camera, image, model, ambient)| Scene {
            model,
            ambient: ambient.min(Rgb::ONE),
            background: Rgb::splat(0.1),
            image,
            camera,
            objects,
            lights,
        })
}

/// On a rayon pool of `threads` threads: the f64 path's total and specular layers as raw
/// f64 bits, and `render`'s RGBA bytes (the fast path, for every kind of object, whenever
/// `fast::supports` the scene, as it does these).
fn renders_on(threads: usize, scene: &Scene) -> (Vec<u64>, Vec<u8>) {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| {
        let images = render_linear(scene, &[Layer::Total, Layer::Term(Term::Specular)]).unwrap();
        let bits =
            images.iter().flat_map(|img| img.pixels.iter().flat_map(|c| c.to_array().map(f64::to_bits)));
        (bits.collect(), bytes(scene))
    })
}

proptest! {
    #![proptest_config(config(48))]

    /// The f64 path's linear image (total and a term layer) and `render`'s bytes are
    /// identical (tolerance 0) on a rayon pool of 1 thread and of 2–6 threads.
    #[test]
    fn image_is_identical_whatever_the_thread_count(scene in mixed_scene(), threads in 2usize..=6) {
        prop_assert!(fast::supports(&scene), "the fast path takes every mixed scene");
        prop_assert!(renders_on(1, &scene) == renders_on(threads, &scene), "1 vs {} threads", threads);
    }
}

proptest! {
    #![proptest_config(config(48))]

    /// Polygonal spheres and heightfields (every kind, every shading, every light, both
    /// projections) on the fast path are within one 8-bit level of the f64 path on every
    /// channel of every pixel: their hits are the f64 path's, only lighting is in f32.
    /// (Analytic spheres are left out: their silhouettes are f32 on the fast path.)
    #[test]
    fn fast_path_within_one_level_on_polygons_and_heightfields(scene in mixed_scene()) {
        let mut scene = scene;
        scene.objects.retain(|o| !matches!(o.surface, Surface::Sphere(_)));
        let (fast, exact) = (bytes(&scene), reference_bytes(&scene));
        let worst = fast.iter().zip(&exact).map(|(a, b)| a.abs_diff(*b)).max().unwrap_or(0);
        prop_assert!(worst <= 1, "{} levels", worst);
    }
}

/// The shipped scenes (every surface kind, the heightmap included), 48 × 32 at 2 × 2
/// samples, give the same RGBA bytes (tolerance 0) on 1 thread and on 4.
#[test]
fn shipped_scenes_are_identical_on_one_thread_and_on_four() {
    let dir = crate::support::root().join("scenes");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let mut scene = Scene::load(&path, false).unwrap();
        scene.image = ImageSettings { width: 48, height: 32, samples: 2, ..scene.image };
        let on = |threads| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| bytes(&scene))
        };
        assert!(on(1) == on(4), "{}: 1 vs 4 threads", path.display());
        n += 1;
    }
    assert!(n >= 8, "only {n} scenes");
}

// ---------------------------------------------------------------------------------------
// Scene files.

/// Keys of every table of the scene format, and a few that are not.
const KEYS: &[&str] = &[
    "model",
    "ambient",
    "background",
    "width",
    "height",
    "samples",
    "encoding",
    "projection",
    "eye",
    "target",
    "up",
    "view_height",
    "fov_deg",
    "center",
    "radius",
    "tessellation",
    "segments",
    "rings",
    "shading",
    "material",
    "ke",
    "ka",
    "kd",
    "ks",
    "shininess",
    "kind",
    "base",
    "domain",
    "min",
    "max",
    "bumps",
    "waves",
    "image",
    "height_scale",
    "amplitude",
    "wavelength",
    "direction",
    "phase_deg",
    "type",
    "intensity",
    "position",
    "attenuation",
    "focus",
    "outer_angle_deg",
    "sphere",
    "light",
    "heightfield",
    "camera",
    "heigth",
    "x",
];

const HEADERS: &[&str] = &[
    "[image]",
    "[camera]",
    "[[sphere]]",
    "[sphere.material]",
    "[sphere.tessellation]",
    "[[heightfield]]",
    "[heightfield.material]",
    "[heightfield.domain]",
    "[[heightfield.bumps]]",
    "[[heightfield.waves]]",
    "[[light]]",
    "[light]",
    "[sphere]",
    "[model]",
    "[[image]]",
    "[x.y]",
];

const WORDS: &[&str] = &[
    "phong",
    "blinn-phong",
    "orthographic",
    "perspective",
    "flat",
    "gouraud",
    "srgb",
    "linear",
    "plane",
    "bumps",
    "waves",
    "image",
    "directional",
    "point",
    "spot",
    "heightmap.png",
    "../heightmap.png",
    "/etc/passwd",
    ".",
    "",
    "heightmap.toml",
    "nope.png",
    "\\u0000",
];

const NUMBERS: &[&str] = &[
    "0",
    "-0",
    "1",
    "-1",
    "2",
    "3",
    "16",
    "17",
    "512",
    "513",
    "1024",
    "1025",
    "16384",
    "16385",
    "4294967295",
    "4294967296",
    "9223372036854775807",
    "-9223372036854775808",
    "0.5",
    "-0.0",
    "1e-320",
    "5e-324",
    "1e308",
    "1.7976931348623157e308",
    "-1e308",
    "nan",
    "inf",
    "-inf",
    "+inf",
    "179.9999999",
    "180",
    "1e15",
    "1e-9",
    "0x10",
    "1_000",
    "true",
    "1979-05-27",
];

fn scalar() -> BoxedStrategy<String> {
    prop_oneof![
        prop::sample::select(NUMBERS).prop_map(str::to_owned),
        any::<f64>().prop_map(|x| if x.is_finite() { format!("{x:e}") } else { "nan".into() }),
        any::<i64>().prop_map(|x| x.to_string()),
        prop::sample::select(WORDS).prop_map(|w| format!("\"{w}\"")),
    ]
    .boxed()
}

/// A TOML-ish value: scalars, arrays of 0–5 values, inline tables, nested a few levels.
fn value() -> BoxedStrategy<String> {
    scalar()
        .prop_recursive(3, 24, 5, |inner| {
            prop_oneof![
                prop::collection::vec(inner.clone(), 0..=5).prop_map(|v| format!("[{}]", v.join(", "))),
                prop::collection::vec((prop::sample::select(KEYS), inner), 0..=4).prop_map(|kv| {
                    let kv: Vec<String> = kv.iter().map(|(k, v)| format!("{k} = {v}")).collect();
                    format!("{{ {} }}", kv.join(", "))
                }),
            ]
        })
        .boxed()
}

fn line() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => (prop::sample::select(KEYS), value()).prop_map(|(k, v)| format!("{k} = {v}")),
        2 => prop::sample::select(HEADERS).prop_map(str::to_owned),
        1 => "\\PC{0,12}",
        1 => "[ =\\[\\]{}\",.#a-z0-9\n]{0,16}",
    ]
}

/// A few lines, sometimes after a shipped scene (so that deep keys are reached).
fn toml_ish() -> impl Strategy<Value = String> {
    let base = prop_oneof![
        2 => Just(String::new()),
        1 => Just(include_str!("../../scenes/sphere.toml").to_owned()),
        1 => Just(include_str!("../../scenes/lights.toml").to_owned()),
        1 => Just(include_str!("../../scenes/heightmap.toml").to_owned()),
    ];
    (base, prop::collection::vec(line(), 0..24))
        .prop_map(|(base, lines)| format!("{base}\n{}", lines.join("\n")))
}

proptest! {
    #![proptest_config(config(256))]

    /// `Scene::from_toml` returns Ok or Err, and never panics, on TOML-ish text (heightmap
    /// paths resolved in scenes/, not allowed outside it). Rendering what it accepts is the
    /// `render_scene` fuzz target's job: some accepted scenes hang (see regressions.rs).
    #[test]
    fn scene_parsing_never_panics(text in toml_ish()) {
        let options = LoadOptions { base_dir: Some(crate::support::root().join("scenes")), ..LoadOptions::default() };
        let _ = Scene::from_toml(&text, "prop.toml", &options);
    }
}
