//! The lecture's lighting model as pure math: no pixels, no I/O.
//!
//! ```text
//! I = k_e + k_a·I_a + Σ_j f_att,j · f_spot,j · I_j · [ k_d·max(0, N·L_j) + k_s·S_j ]
//! Phong:       S = max(0, R·V)^α,  R = 2(N·L)N − L
//! Blinn-Phong: S = max(0, N·H)^α,  H = (L + V)/|L + V|
//! ```
//!
//! Every quantity is per RGB channel and linear. [`shade`] returns the colour broken into
//! its [`Terms`] so that a figure can show each term alone.
//!
//! # Conventions
//! - N, L, V, R and H are unit vectors pointing *away* from the surface: L towards the light
//!   (for a directional light, minus the direction it travels), V towards the viewer.
//! - The specular term is 0 wherever N·L ≤ 0 (the light is below the tangent plane), as in
//!   OpenGL's fixed-function lighting; the lecture only says "a negative dot product gives 0".
//! - Blinn-Phong: where |L + V| = 0 (the light exactly opposite the viewer) H is undefined and
//!   the specular term is 0, never NaN.
//! - 0^0 = 1: shininess α = 0 makes the specular factor 1 wherever N·L > 0 (except where
//!   the Blinn-Phong rule above applies: there H is undefined and the term is 0 whatever α),
//!   and a spot of focus 0 is uniform inside its cone.
//! - A spot's cutoff is strict, cos θ > cos θ_outer, and its falloff is max(0, cos θ)^α, so
//!   outer angles beyond 90° are well defined.
//! - Directional lights have no attenuation. A point or spot light exactly at the shaded
//!   point (d = 0) has no direction L and contributes nothing.
//! - Lighting is one-sided: a surface seen from behind (a heightfield from below, a sphere
//!   from inside) is shaded with its outward normal, as OpenGL does with two-sided lighting
//!   off; there are no shadows, as in the lecture's model.
//!
//! # The two copies of the model
//!
//! This module is the model in f64; the fast path (`render/fast/shader.rs` and
//! `render/fast/pow.rs`) is the same model in f32 lanes. Whoever changes a rule changes it
//! in both places; `render::tests::every_rule_of_the_model_agrees_on_both_paths` checks
//! each row below on a scene where it decides the pixels, within one 8-bit level.
//!
//! | rule | here | in f32 lanes |
//! |---|---|---|
//! | I = k_e + k_a·I_a + Σ_j f_j·I_j·[k_d·max(0, N·L) + k_s·S] | [`shade`] | `Shader::shade` (k_e + k_a·I_a folded into `base` by `Shader::new`) |
//! | no diffuse or specular work where k_d = k_s = 0; no specular where k_s = 0 | [`shade`] | `Shader::shade` |
//! | a light adds nothing where N·L ≤ 0 (specular included) | [`shade`] | `Shader::shade` (the `lit` mask) |
//! | directional light: L = −direction, f = 1 | [`Light::incidence`] | `shader::source` (`SourceF::Directional`) |
//! | f_att = 1/(a0 + a1·d + a2·d²), 1/a0 where a1 = a2 = 0 | [`Attenuation::factor`], `attenuation_at` | `Shader::arrival` (`AttenF`) |
//! | a light exactly at the point adds nothing | `towards` | `Shader::arrival` (d² > 0) |
//! | spot cutoff: ½\|u − D\|² < 2·sin²(θ_outer/2) | [`SpotCone::one_minus_cos`], [`SpotCone::falloff`] | `Shader::arrival` |
//! | spot falloff max(0, cos θ)^α, 0^0 = 1 | [`SpotCone::falloff`], [`pow`] | `pow_cos` |
//! | Phong: S = max(0, R·V)^α, R = 2(N·L)N − L | [`specular_factor`], [`reflect`] | `Shader::specular`, `pow_cos` with d = ½\|R − V\|² |
//! | Blinn-Phong: S = max(0, N·H)^α, 0 where L + V = 0 | [`specular_factor`], [`halfway`] | `Shader::specular`, `pow_cos` with d = ½\|N − H\|² |
#![allow(non_snake_case)] // N, L, V, R, H are the lecture's names.

use glam::DVec3;

/// A linear RGB triple: a colour, an intensity or a material coefficient.
pub type Rgb = DVec3;

/// Surface properties of the lecture's model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// k_e: light emitted by the material itself.
    pub k_e: Rgb,
    /// k_a: how much of the scene's ambient light I_a the material reflects.
    pub k_a: Rgb,
    /// k_d: diffuse reflection coefficient.
    pub k_d: Rgb,
    /// k_s: specular reflection coefficient.
    pub k_s: Rgb,
    /// α: shininess, the specular exponent (≥ 0).
    pub alpha: f64,
}

impl Default for Material {
    /// The scene file's defaults: grey diffuse (k_d = 0.8), nothing else, α = 32.
    fn default() -> Self {
        Material { k_e: Rgb::ZERO, k_a: Rgb::ZERO, k_d: Rgb::splat(0.8), k_s: Rgb::ZERO, alpha: 32.0 }
    }
}

impl Material {
    /// The same material keeping only the coefficient of one term (the others set to 0),
    /// so that shading it yields that term alone and does no work for the others.
    #[must_use]
    pub fn only(&self, term: Term) -> Material {
        let keep = |t: Term, k: Rgb| if t == term { k } else { Rgb::ZERO };
        Material {
            k_e: keep(Term::Emission, self.k_e),
            k_a: keep(Term::Ambient, self.k_a),
            k_d: keep(Term::Diffuse, self.k_d),
            k_s: keep(Term::Specular, self.k_s),
            alpha: self.alpha,
        }
    }
}

/// The specular model: which factor S is used.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SpecularModel {
    /// S = max(0, R·V)^α (Phong 1975).
    Phong,
    /// S = max(0, N·H)^α (Blinn 1977), the default.
    #[default]
    BlinnPhong,
}

/// Radial attenuation f_att(d) = 1/(a0 + a1·d + a2·d²).
///
/// The lecture's first form I_j/(d + k) is a0 = k, a1 = 1, a2 = 0.
/// Precondition (checked by the scene validator): a0 + a1·d + a2·d² > 0 for every d ≥ 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Attenuation {
    /// a0: constant coefficient.
    pub a0: f64,
    /// a1: linear coefficient.
    pub a1: f64,
    /// a2: quadratic coefficient.
    pub a2: f64,
}

impl Default for Attenuation {
    /// No attenuation: [1, 0, 0].
    fn default() -> Self {
        Attenuation { a0: 1.0, a1: 0.0, a2: 0.0 }
    }
}

impl Attenuation {
    /// f_att(d) = 1/(a0 + a1·d + a2·d²).
    #[must_use]
    pub fn factor(&self, d: f64) -> f64 {
        1.0 / (self.a0 + self.a1 * d + self.a2 * d * d)
    }

    /// True when f_att does not depend on d (a1 = a2 = 0), so no per-point work is needed.
    #[must_use]
    pub fn is_constant(&self) -> bool {
        self.a1 == 0.0 && self.a2 == 0.0
    }

    /// True when a0 + a1·d + a2·d² > 0 for every d ≥ 0 (all coefficients finite), with a
    /// margin: where a1 < 0 the minimum a0 − a1²/(4·a2) must stay above 10⁻³·a0, because
    /// at that distance the three terms cancel and rounding (in f32 on the fast path)
    /// could otherwise reach 0.
    #[must_use]
    pub fn is_positive_for_all_distances(&self) -> bool {
        let Attenuation { a0, a1, a2 } = *self;
        if !(a0.is_finite() && a1.is_finite() && a2.is_finite()) || a0 <= 0.0 || a2 < 0.0 {
            return false;
        }
        // With a2 ≥ 0 the minimum over d ≥ 0 is at d = 0 unless a1 < 0; then it is at
        // d = −a1/(2·a2) with value a0 − a1²/(4·a2).
        a1 >= 0.0 || (a2 > 0.0 && a1 * a1 < 4.0 * a0 * a2 * (1.0 - ATTENUATION_MARGIN))
    }
}

/// Where a1 < 0, how far above 0 (relative to a0) the attenuation's minimum must stay.
pub const ATTENUATION_MARGIN: f64 = 1e-3;

/// A spot light's cone: f_spot = max(0, cos θ)^α where cos θ > cos θ_outer, else 0.
///
/// θ is the angle between the axis D and the direction from the light to the point. The
/// cutoff is evaluated as 1 − cos θ < 1 − cos θ_outer with 1 − cos θ = ½|u − D|² and
/// 1 − cos θ_outer = 2·sin²(θ_outer/2): the same test, but exact for cones of a few
/// nanoradians, where cos θ_outer rounds to 1.
///
/// The fields are private so that the cached 1 − cos θ_outer cannot go stale: build a new
/// cone to change one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpotCone {
    /// D: unit axis, the way the spot shines.
    D: DVec3,
    /// α: focus exponent (≥ 0); not the material's shininess.
    alpha: f64,
    /// θ_outer ∈ (0, π), radians.
    theta_outer: f64,
    /// 1 − cos θ_outer, computed as 2·sin²(θ_outer/2).
    one_minus_cos_outer: f64,
}

impl SpotCone {
    /// A cone from its axis (normalised here), focus α and outer angle θ_outer in radians.
    ///
    /// Returns `None` when the axis has zero length or is not finite.
    #[must_use]
    pub fn new(axis: DVec3, alpha: f64, theta_outer: f64) -> Option<SpotCone> {
        let half_sin = (0.5 * theta_outer).sin();
        Some(SpotCone {
            D: axis.try_normalize()?,
            alpha,
            theta_outer,
            one_minus_cos_outer: 2.0 * half_sin * half_sin,
        })
    }

    /// D, the unit axis.
    #[must_use]
    pub fn axis(&self) -> DVec3 {
        self.D
    }

    /// α, the focus exponent.
    #[must_use]
    pub fn focus(&self) -> f64 {
        self.alpha
    }

    /// θ_outer in radians.
    #[must_use]
    pub fn outer_angle(&self) -> f64 {
        self.theta_outer
    }

    /// 1 − cos θ_outer.
    #[must_use]
    pub fn one_minus_cos_outer(&self) -> f64 {
        self.one_minus_cos_outer
    }

    /// 1 − cos θ = ½|u − D|² for the unit direction u from the light to the point.
    #[must_use]
    pub fn one_minus_cos(&self, u: DVec3) -> f64 {
        0.5 * (u - self.D).length_squared()
    }

    /// f_spot given 1 − cos θ: max(0, cos θ)^α inside the cone (strictly), else 0.
    #[must_use]
    pub fn falloff(&self, one_minus_cos_theta: f64) -> f64 {
        if one_minus_cos_theta < self.one_minus_cos_outer {
            pow((1.0 - one_minus_cos_theta).max(0.0), self.alpha)
        } else {
            0.0
        }
    }
}

/// Where a light is and how its intensity spreads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Emitter {
    /// Infinitely far: parallel rays travelling along `direction` (unit). L = −direction.
    Directional {
        /// Unit vector, the way the light travels.
        direction: DVec3,
    },
    /// Shines equally in all directions from `position`.
    Point {
        /// The light's position.
        position: DVec3,
        /// Radial attenuation.
        attenuation: Attenuation,
    },
    /// A point light restricted to a cone.
    Spot {
        /// The light's position.
        position: DVec3,
        /// Radial attenuation.
        attenuation: Attenuation,
        /// Axis, focus and outer angle.
        cone: SpotCone,
    },
}

/// One light source j: intensity I_j and its emitter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// I_j, linear RGB.
    pub intensity: Rgb,
    /// Kind, position and falloff.
    pub emitter: Emitter,
}

/// How light j arrives at a surface point: the unit vector L towards it and the scalar
/// factor f_att·f_spot that multiplies I_j.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Incidence {
    /// L: unit vector from the point towards the light.
    pub L: DVec3,
    /// f_att · f_spot.
    pub factor: f64,
}

impl Light {
    /// L and f_att·f_spot at point `p`; `None` where the light contributes nothing there
    /// (outside a spot's cone, or the light exactly at `p`).
    #[must_use]
    pub fn incidence(&self, p: DVec3) -> Option<Incidence> {
        match self.emitter {
            Emitter::Directional { direction } => Some(Incidence { L: -direction, factor: 1.0 }),
            Emitter::Point { position, attenuation } => {
                let (L, d) = towards(position, p)?;
                Some(Incidence { L, factor: attenuation_at(&attenuation, d) })
            }
            Emitter::Spot { position, attenuation, cone } => {
                let (L, d) = towards(position, p)?;
                let f_spot = cone.falloff(cone.one_minus_cos(-L));
                if f_spot == 0.0 {
                    return None;
                }
                Some(Incidence { L, factor: attenuation_at(&attenuation, d) * f_spot })
            }
        }
    }
}

/// Unit vector from `p` towards `position` and the distance d; `None` when d = 0.
fn towards(position: DVec3, p: DVec3) -> Option<(DVec3, f64)> {
    let to_light = position - p;
    let d = to_light.length();
    if d > 0.0 && d.is_finite() { Some((to_light / d, d)) } else { None }
}

/// f_att(d), skipping the work when it is constant.
fn attenuation_at(attenuation: &Attenuation, d: f64) -> f64 {
    if attenuation.is_constant() { 1.0 / attenuation.a0 } else { attenuation.factor(d) }
}

/// The four terms of the model at one point; [`Terms::total`] is their sum.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Terms {
    /// k_e.
    pub emission: Rgb,
    /// k_a·I_a.
    pub ambient: Rgb,
    /// Σ_j f_j·I_j·k_d·max(0, N·L_j).
    pub diffuse: Rgb,
    /// Σ_j f_j·I_j·k_s·S_j (0 where N·L_j ≤ 0).
    pub specular: Rgb,
}

/// One of the model's terms, to select it alone.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Term {
    /// k_e.
    Emission,
    /// k_a·I_a.
    Ambient,
    /// The diffuse sum.
    Diffuse,
    /// The specular sum.
    Specular,
}

impl Terms {
    /// I = emission + ambient + diffuse + specular.
    #[must_use]
    pub fn total(&self) -> Rgb {
        self.emission + self.ambient + self.diffuse + self.specular
    }

    /// One term alone.
    #[must_use]
    pub fn get(&self, term: Term) -> Rgb {
        match term {
            Term::Emission => self.emission,
            Term::Ambient => self.ambient,
            Term::Diffuse => self.diffuse,
            Term::Specular => self.specular,
        }
    }

    /// Component-wise sum of two sets of terms.
    #[must_use]
    pub fn add(&self, other: &Terms) -> Terms {
        Terms {
            emission: self.emission + other.emission,
            ambient: self.ambient + other.ambient,
            diffuse: self.diffuse + other.diffuse,
            specular: self.specular + other.specular,
        }
    }

    /// Every term multiplied by `s`.
    #[must_use]
    pub fn scale(&self, s: f64) -> Terms {
        Terms {
            emission: self.emission * s,
            ambient: self.ambient * s,
            diffuse: self.diffuse * s,
            specular: self.specular * s,
        }
    }
}

/// R = 2(N·L)N − L, the mirror image of L about N.
#[must_use]
pub fn reflect(N: DVec3, L: DVec3) -> DVec3 {
    2.0 * N.dot(L) * N - L
}

/// H = (L + V)/|L + V|; `None` where L = −V.
#[must_use]
pub fn halfway(L: DVec3, V: DVec3) -> Option<DVec3> {
    (L + V).try_normalize()
}

/// x^α with 0^0 = 1 (what `powf` gives), for x ≥ 0.
#[must_use]
pub fn pow(x: f64, alpha: f64) -> f64 {
    x.powf(alpha)
}

/// The specular factor S for unit N, L, V; the caller ensures N·L > 0.
///
/// Phong: max(0, R·V)^α. Blinn-Phong: max(0, N·H)^α, and 0 where |L + V| = 0.
#[must_use]
pub fn specular_factor(model: SpecularModel, N: DVec3, L: DVec3, V: DVec3, alpha: f64) -> f64 {
    match model {
        SpecularModel::Phong => pow(reflect(N, L).dot(V).max(0.0), alpha),
        SpecularModel::BlinnPhong => match halfway(L, V) {
            Some(H) => pow(N.dot(H).max(0.0), alpha),
            None => 0.0,
        },
    }
}

/// Everything [`shade`] needs besides the point: the scene-wide part of the model.
#[derive(Clone, Copy, Debug)]
pub struct Lighting<'a> {
    /// I_a: the scene's ambient intensity.
    pub I_a: Rgb,
    /// The lights j = 1..m.
    pub lights: &'a [Light],
    /// Phong or Blinn-Phong.
    pub model: SpecularModel,
}

/// The model's terms at point `p` with unit normal N and unit view vector V.
///
/// Work is done only for what the material uses: no diffuse sum where k_d = 0, no specular
/// factor where k_s = 0, no light loop when both are 0.
#[must_use]
pub fn shade(p: DVec3, N: DVec3, V: DVec3, material: &Material, lighting: &Lighting) -> Terms {
    let mut terms =
        Terms { emission: material.k_e, ambient: material.k_a * lighting.I_a, ..Terms::default() };
    let has_diffuse = material.k_d != Rgb::ZERO;
    let has_specular = material.k_s != Rgb::ZERO;
    if !has_diffuse && !has_specular {
        return terms;
    }
    for light in lighting.lights {
        let Some(Incidence { L, factor }) = light.incidence(p) else {
            continue;
        };
        let N_dot_L = N.dot(L);
        if N_dot_L <= 0.0 {
            continue;
        }
        let I = factor * light.intensity;
        if has_diffuse {
            terms.diffuse += I * material.k_d * N_dot_L;
        }
        if has_specular {
            let S = specular_factor(lighting.model, N, L, V, material.alpha);
            terms.specular += I * material.k_s * S;
        }
    }
    terms
}

#[cfg(test)]
mod tests;
