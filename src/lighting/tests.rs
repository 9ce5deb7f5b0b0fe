//! Every formula against a hand-computed value, and the hard numerical cases by name.

use super::*;
use crate::testutil::{assert_close, assert_vec_close};

const Z: DVec3 = DVec3::Z;

fn diffuse_only(k_d: f64) -> Material {
    Material { k_d: Rgb::splat(k_d), ..Material::default() }
}

fn specular_only(alpha: f64) -> Material {
    Material { k_d: Rgb::ZERO, k_s: Rgb::ONE, alpha, ..Material::default() }
}

fn directional(towards_light: DVec3, intensity: f64) -> Light {
    Light {
        intensity: Rgb::splat(intensity),
        emitter: Emitter::Directional { direction: -towards_light.normalize() },
    }
}

fn point(position: DVec3, intensity: f64, a: [f64; 3]) -> Light {
    Light {
        intensity: Rgb::splat(intensity),
        emitter: Emitter::Point { position, attenuation: Attenuation { a0: a[0], a1: a[1], a2: a[2] } },
    }
}

fn spot(position: DVec3, axis: DVec3, focus: f64, outer_deg: f64) -> Light {
    Light {
        intensity: Rgb::ONE,
        emitter: Emitter::Spot {
            position,
            attenuation: Attenuation::default(),
            cone: SpotCone::new(axis, focus, outer_deg.to_radians()).unwrap(),
        },
    }
}

fn shade_one(p: DVec3, N: DVec3, V: DVec3, m: &Material, lights: &[Light], model: SpecularModel) -> Terms {
    shade(p, N, V, m, &Lighting { I_a: Rgb::ZERO, lights, model })
}

/// L at 45° from N in the xz-plane.
fn l45() -> DVec3 {
    DVec3::new(1.0, 0.0, 1.0).normalize()
}

#[test]
fn emission_and_ambient() {
    let m = Material { k_e: Rgb::splat(0.1), k_a: Rgb::new(0.5, 0.25, 1.0), ..Material::default() };
    let t = shade(
        DVec3::ZERO,
        Z,
        Z,
        &m,
        &Lighting { I_a: Rgb::splat(0.2), lights: &[], model: SpecularModel::Phong },
    );
    assert_vec_close(t.emission, Rgb::splat(0.1), 1e-15);
    assert_vec_close(t.ambient, Rgb::new(0.1, 0.05, 0.2), 1e-15);
    assert_eq!(t.diffuse, Rgb::ZERO);
    assert_eq!(t.specular, Rgb::ZERO);
}

#[test]
fn diffuse_from_a_directional_light() {
    // k_d · I · N·L = 0.5 · 2 · cos 45° = 0.70710678.
    let t =
        shade_one(DVec3::ZERO, Z, Z, &diffuse_only(0.5), &[directional(l45(), 2.0)], SpecularModel::Phong);
    assert_vec_close(t.diffuse, Rgb::splat(0.707_106_781_186_547_5), 1e-12);
}

#[test]
fn directional_light_is_not_attenuated_however_far() {
    let light = directional(Z, 1.0);
    let near = light.incidence(DVec3::ZERO).unwrap();
    let far = light.incidence(DVec3::splat(1e12)).unwrap();
    assert_eq!(near.factor, 1.0);
    assert_eq!(far.factor, 1.0);
    assert_vec_close(near.L, Z, 0.0);
}

#[test]
fn reflection_vector() {
    // R = 2(N·L)N − L for L = (1,0,1)/√2 about N = z is (−1,0,1)/√2.
    assert_vec_close(reflect(Z, l45()), DVec3::new(-1.0, 0.0, 1.0).normalize(), 1e-15);
    // The lecture's identity R·V = 2(N·L)(N·V) − L·V.
    let V = DVec3::new(0.3, -0.2, 0.9).normalize();
    let L = l45();
    assert_close(reflect(Z, L).dot(V), 2.0 * Z.dot(L) * Z.dot(V) - L.dot(V), 1e-15);
}

#[test]
fn phong_specular_factor() {
    // V = N: R·V = cos 45°, α = 2 gives 0.5.
    assert_close(specular_factor(SpecularModel::Phong, Z, l45(), Z, 2.0), 0.5, 1e-15);
    // V = R gives the maximum, 1.
    let R = reflect(Z, l45());
    assert_close(specular_factor(SpecularModel::Phong, Z, l45(), R, 50.0), 1.0, 1e-13);
}

#[test]
fn blinn_phong_specular_factor() {
    // V = N: H bisects N and L, N·H = cos 22.5° = 0.92387953, α = 2 gives 0.85355339.
    assert_close(
        specular_factor(SpecularModel::BlinnPhong, Z, l45(), Z, 2.0),
        0.853_553_390_593_273_8,
        1e-14,
    );
    assert_vec_close(
        halfway(l45(), Z).unwrap(),
        DVec3::new(0.382_683_432_365_09, 0.0, 0.923_879_532_511_286_7),
        1e-14,
    );
}

#[test]
fn specular_term_sums_intensity_and_k_s() {
    let m = Material { k_d: Rgb::ZERO, k_s: Rgb::new(1.0, 0.5, 0.0), alpha: 2.0, ..Material::default() };
    let t = shade_one(DVec3::ZERO, Z, Z, &m, &[directional(l45(), 2.0)], SpecularModel::Phong);
    assert_vec_close(t.specular, Rgb::new(1.0, 0.5, 0.0), 1e-14);
}

#[test]
fn point_light_quadratic_attenuation() {
    // d = 2, 1/(1 + 0.5·2 + 0.25·4) = 1/3; k_d · I · N·L · f = 0.9 · 3 · 1 / 3 = 0.9.
    let light = point(DVec3::new(0.0, 0.0, 3.0), 3.0, [1.0, 0.5, 0.25]);
    let t = shade_one(Z, Z, Z, &diffuse_only(0.9), &[light], SpecularModel::Phong);
    assert_vec_close(t.diffuse, Rgb::splat(0.9), 1e-15);
}

#[test]
fn lecture_form_d_plus_k() {
    // I/(d + k) with k = 1 at d = 3 is I/4.
    let a = Attenuation { a0: 1.0, a1: 1.0, a2: 0.0 };
    assert_close(a.factor(3.0), 0.25, 0.0);
    assert!(!a.is_constant());
    assert!(Attenuation::default().is_constant());
}

#[test]
fn attenuation_positivity() {
    let ok = |a0, a1, a2| Attenuation { a0, a1, a2 }.is_positive_for_all_distances();
    assert!(ok(1.0, 0.0, 0.0));
    assert!(ok(0.1, 2.0, 3.0));
    assert!(ok(1.0, -1.0, 1.0)); // 1 − d + d² > 0 everywhere (minimum 3/4).
    assert!(ok(1.0, -1.99, 1.0)); // minimum 0.0099 > 10⁻³.
    assert!(!ok(1.0, -1.9995, 1.0)); // minimum 0.0005: too close to 0 to survive rounding.
    assert!(!ok(1.0, -2.0, 1.0)); // (1 − d)² is 0 at d = 1.
    assert!(!ok(0.0, 0.0, 1.0)); // 1/d² is infinite at d = 0.
    assert!(!ok(1.0, -0.1, 0.0)); // negative beyond d = 10.
    assert!(!ok(1.0, 0.0, -0.1));
    assert!(!ok(f64::NAN, 0.0, 0.0));
    assert!(!ok(1.0, f64::INFINITY, 0.0));
}

#[test]
fn spot_inside_and_outside_the_cone() {
    // Light 2 above the origin shining down; point (1,0,0): cos θ = 2/√5, θ = 26.57°.
    // Inside a 30° cone with focus 2: f = 4/5; N·L = 2/√5; diffuse = 0.8 · 0.894427.
    let p = DVec3::X;
    let inside = spot(DVec3::new(0.0, 0.0, 2.0), -Z, 2.0, 30.0);
    let t = shade_one(p, Z, Z, &diffuse_only(1.0), &[inside], SpecularModel::Phong);
    assert_vec_close(t.diffuse, Rgb::splat(0.8 * 2.0 / 5f64.sqrt()), 1e-14);
    let outside = spot(DVec3::new(0.0, 0.0, 2.0), -Z, 2.0, 20.0);
    assert_eq!(outside.incidence(p), None);
    let t = shade_one(p, Z, Z, &diffuse_only(1.0), &[outside], SpecularModel::Phong);
    assert_eq!(t.diffuse, Rgb::ZERO);
}

#[test]
fn spot_focus_zero_is_uniform_inside_the_cone() {
    let cone = SpotCone::new(-Z, 0.0, 1.0).unwrap();
    assert_eq!(cone.falloff(0.0), 1.0);
    assert_eq!(cone.falloff(0.4), 1.0);
    assert_eq!(cone.falloff(0.5), 0.0); // 1 − cos 1 rad = 0.4597 < 0.5: outside.
}

#[test]
fn spot_cutoff_exactly_at_cos_outer_is_dark() {
    let cone = SpotCone::new(-Z, 1.0, 40f64.to_radians()).unwrap();
    let at = cone.one_minus_cos_outer();
    assert_close(at, 1.0 - 40f64.to_radians().cos(), 1e-16);
    assert_eq!(cone.falloff(at), 0.0);
    assert!(cone.falloff(at.next_down()) > 0.0);
}

#[test]
fn spot_outer_angle_near_zero_still_lights_its_axis() {
    // cos(1e-9) rounds to 1; the 1 − cos form keeps the cone.
    let cone = SpotCone::new(-Z, 5.0, 1e-9).unwrap();
    assert_eq!(cone.falloff(cone.one_minus_cos(-Z)), 1.0);
    let off_axis = DVec3::new(2e-9, 0.0, -1.0).normalize();
    assert_eq!(cone.falloff(cone.one_minus_cos(off_axis)), 0.0);
    let just_inside = DVec3::new(0.5e-9, 0.0, -1.0).normalize();
    assert!(cone.falloff(cone.one_minus_cos(just_inside)) > 0.999);
}

#[test]
fn spot_outer_angle_near_180_degrees() {
    // θ_outer = 179.999°: everything but a sliver behind the light is inside; behind the
    // light's plane cos θ < 0, so max(0, cos θ)^α is 0 there for α > 0 and 1 for α = 0.
    let wide = SpotCone::new(-Z, 1.0, 179.999f64.to_radians()).unwrap();
    let sideways = DVec3::X;
    let behind = DVec3::new(0.01, 0.0, 1.0).normalize();
    assert!(wide.one_minus_cos(behind) < wide.one_minus_cos_outer());
    assert_eq!(wide.falloff(wide.one_minus_cos(sideways)), 0.0);
    assert_eq!(wide.falloff(wide.one_minus_cos(behind)), 0.0);
    let uniform = SpotCone::new(-Z, 0.0, 179.999f64.to_radians()).unwrap();
    assert_eq!(uniform.falloff(uniform.one_minus_cos(behind)), 1.0);
    assert_eq!(uniform.falloff(uniform.one_minus_cos(Z)), 0.0); // exactly behind: outside.
}

#[test]
fn shininess_zero_gives_factor_one_wherever_n_dot_l_is_positive() {
    // R·V < 0 here (V opposite R), yet 0^0 = 1.
    let V = -reflect(Z, l45());
    let t =
        shade_one(DVec3::ZERO, Z, V, &specular_only(0.0), &[directional(l45(), 1.0)], SpecularModel::Phong);
    assert_vec_close(t.specular, Rgb::ONE, 0.0);
}

#[test]
fn shininess_tiny_huge_and_enormous() {
    let V = DVec3::new(-0.2, 0.0, 1.0).normalize();
    for model in [SpecularModel::Phong, SpecularModel::BlinnPhong] {
        for alpha in [1e-6, 1e4, 1e6] {
            let s = specular_factor(model, Z, l45(), V, alpha);
            assert!(s.is_finite() && (0.0..=1.0).contains(&s), "{model:?} α={alpha}: {s}");
        }
        assert!(specular_factor(model, Z, l45(), V, 1e-6) > 0.999_99);
    }
    // Exactly on the mirror direction the factor is 1 for any α.
    let R = reflect(Z, l45());
    assert_close(specular_factor(SpecularModel::Phong, Z, l45(), R, 1e6), 1.0, 1e-8);
    // cos(1e-3)^1e6 = exp(1e6 · ln cos 1e-3) = exp(−0.5 − 1e6·1e-12/12) = exp(−0.50000008333).
    let off = DVec3::new(0.0, (1e-3f64).sin(), (1e-3f64).cos());
    let s = specular_factor(SpecularModel::Phong, Z, Z, off, 1e6);
    assert_close(s / (-0.500_000_083_333f64).exp(), 1.0, 1e-6);
}

#[test]
fn n_dot_l_exactly_zero_and_just_below() {
    let m = Material { k_d: Rgb::ONE, k_s: Rgb::ONE, alpha: 0.0, ..Material::default() };
    for L in [DVec3::X, DVec3::new(1.0, 0.0, -1e-12).normalize()] {
        let t = shade_one(DVec3::ZERO, Z, Z, &m, &[directional(L, 1.0)], SpecularModel::Phong);
        assert_eq!(t.diffuse, Rgb::ZERO, "L = {L:?}");
        assert_eq!(t.specular, Rgb::ZERO, "L = {L:?}");
    }
    let just_above = DVec3::new(1.0, 0.0, 1e-12).normalize();
    let t = shade_one(DVec3::ZERO, Z, Z, &m, &[directional(just_above, 1.0)], SpecularModel::Phong);
    assert_close(t.diffuse.x, 1e-12, 1e-20);
    assert_eq!(t.specular, Rgb::ONE);
}

#[test]
fn blinn_phong_with_light_exactly_opposite_the_viewer() {
    let light = directional(l45(), 1.0);
    let L = light.incidence(DVec3::ZERO).unwrap().L;
    assert_eq!(halfway(L, -L), None);
    let s = specular_factor(SpecularModel::BlinnPhong, Z, L, -L, 8.0);
    assert_eq!(s, 0.0);
    // Even with α = 0, where 0^0 would otherwise give 1.
    let t = shade_one(DVec3::ZERO, Z, -L, &specular_only(0.0), &[light], SpecularModel::BlinnPhong);
    assert_eq!(t.specular, Rgb::ZERO);
}

#[test]
fn point_light_on_the_surface_contributes_nothing() {
    let light = point(Z, 1.0, [1.0, 0.0, 0.0]);
    assert_eq!(light.incidence(Z), None);
    let t = shade_one(Z, Z, Z, &diffuse_only(1.0), &[light], SpecularModel::BlinnPhong);
    assert!(t.total().is_finite());
    assert_eq!(t.diffuse, Rgb::ZERO);
}

#[test]
fn point_light_inside_a_sphere_lights_none_of_its_surface() {
    // A light at (0.5, 0, 0) inside the unit sphere: N·L < 0 at every surface point.
    let light = point(DVec3::new(0.5, 0.0, 0.0), 10.0, [1.0, 0.0, 0.0]);
    let m = Material { k_d: Rgb::ONE, k_s: Rgb::ONE, alpha: 0.0, ..Material::default() };
    for i in 0..64 {
        let a = f64::from(i) * 0.1;
        let N = DVec3::new(a.cos(), a.sin() * 0.6, a.sin() * 0.8);
        let t = shade_one(N, N, N, &m, &[light], SpecularModel::Phong);
        assert_eq!(t.total(), Rgb::ZERO, "at {N:?}");
    }
}

#[test]
fn many_lights_sum_far_above_one() {
    let lights: Vec<Light> = (0..1000).map(|_| directional(Z, 100.0)).collect();
    let t = shade_one(DVec3::ZERO, Z, Z, &diffuse_only(1.0), &lights, SpecularModel::Phong);
    assert_close(t.diffuse.x, 1e5, 1e-9);
    assert_eq!(crate::color::encode_rgb(t.total(), crate::color::Encoding::Srgb), [255, 255, 255]);
}

#[test]
fn material_only_keeps_one_term() {
    let m = Material {
        k_e: Rgb::splat(0.1),
        k_a: Rgb::splat(0.2),
        k_d: Rgb::splat(0.3),
        k_s: Rgb::splat(0.4),
        alpha: 8.0,
    };
    let lighting =
        Lighting { I_a: Rgb::ONE, lights: &[directional(l45(), 1.0)], model: SpecularModel::BlinnPhong };
    let full = shade(DVec3::ZERO, Z, Z, &m, &lighting);
    for term in [Term::Emission, Term::Ambient, Term::Diffuse, Term::Specular] {
        let alone = shade(DVec3::ZERO, Z, Z, &m.only(term), &lighting);
        assert_vec_close(alone.total(), full.get(term), 1e-15);
    }
}
