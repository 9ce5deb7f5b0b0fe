//! The lecture's model in f32 lanes, for one material and the scene's lights moved into a
//! frame (an origin and three axes) where positions stay small.
#![allow(non_snake_case)] // N, L, V, R, H as in the lecture.

use super::lanes::V3;
use super::pow::{PowMethod, pow_cos};
use crate::lighting::{Emitter, Material, SpecularModel};
use crate::scene::Scene;
use glam::DVec3;
use wide::f32x8;

/// One material under the scene's lights, in one frame.
pub(super) struct Shader {
    /// k_e + k_a·I_a.
    base: [f32; 3],
    k_d: [f32; 3],
    k_s: [f32; 3],
    alpha: f32,
    lights: Vec<LightF>,
    model: SpecularModel,
    pow: PowMethod,
}

struct LightF {
    I: [f32; 3],
    source: SourceF,
}

enum SourceF {
    /// Unit L.
    Directional { L: [f32; 3] },
    /// Position relative to the frame's origin.
    Local { pos: [f32; 3], atten: AttenF, spot: Option<SpotF> },
}

enum AttenF {
    /// 1/a0.
    Constant(f32),
    Quadratic {
        a0: f32,
        a1: f32,
        a2: f32,
    },
}

struct SpotF {
    D: [f32; 3],
    one_minus_cos_outer: f32,
    focus: f32,
}

/// A vector as three f32s.
#[must_use]
pub(super) fn f3(v: DVec3) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

impl Shader {
    /// `material` under the scene's lights, in the frame whose origin is `origin` (world)
    /// and whose axes `axes` maps a world vector to.
    pub fn new(
        scene: &Scene,
        axes: &impl Fn(DVec3) -> DVec3,
        origin: DVec3,
        m: &Material,
        pow: PowMethod,
    ) -> Shader {
        let lights = scene
            .lights
            .iter()
            .map(|l| LightF { I: f3(l.intensity), source: source(l.emitter, axes, origin) });
        Shader {
            base: f3(m.k_e + m.k_a * scene.ambient),
            k_d: f3(m.k_d),
            k_s: f3(m.k_s),
            alpha: m.alpha as f32,
            lights: lights.collect(),
            model: scene.model,
            pow,
        }
    }

    /// The model's total at 8 points P with normals N seen from V (all in the frame).
    #[must_use]
    pub fn shade(&self, N: &V3, P: &V3, V: &V3) -> [f32x8; 3] {
        let zero = f32x8::ZERO;
        let (mut diffuse, mut specular) = ([zero; 3], [zero; 3]);
        let has_specular = self.k_s != [0.0; 3];
        if self.k_d != [0.0; 3] || has_specular {
            for light in &self.lights {
                let (L, f) = self.arrival(light, P);
                let ndl = N.dot(&L);
                let lit = ndl.simd_gt(zero);
                if lit.none() {
                    continue;
                }
                let fd = lit.select(f * ndl, zero);
                let fs = if has_specular { lit.select(f * self.specular(N, &L, V), zero) } else { zero };
                for ch in 0..3 {
                    let I = f32x8::splat(light.I[ch]);
                    diffuse[ch] += fd * I;
                    specular[ch] += fs * I;
                }
            }
        }
        std::array::from_fn(|ch| {
            f32x8::splat(self.base[ch])
                + f32x8::splat(self.k_d[ch]) * diffuse[ch]
                + f32x8::splat(self.k_s[ch]) * specular[ch]
        })
    }

    /// L towards the light and the factor f_att·f_spot at 8 points.
    fn arrival(&self, light: &LightF, P: &V3) -> (V3, f32x8) {
        let zero = f32x8::ZERO;
        let SourceF::Local { pos, atten, spot } = &light.source else {
            let SourceF::Directional { L } = &light.source else { unreachable!() };
            return (V3::splat(*L), f32x8::ONE);
        };
        let to = V3::splat(*pos).sub(P);
        let d2 = to.dot(&to);
        let d = d2.sqrt();
        let L = to.scale(f32x8::ONE / d);
        let mut f = match atten {
            AttenF::Constant(f) => f32x8::splat(*f),
            AttenF::Quadratic { a0, a1, a2 } => {
                f32x8::ONE / (f32x8::splat(*a0) + f32x8::splat(*a1) * d + f32x8::splat(*a2) * d2)
            }
        };
        if let Some(spot) = spot {
            // 1 − cos θ = ½|u − D|², u = −L.
            let u_minus_d = L.scale(f32x8::splat(-1.0)).sub(&V3::splat(spot.D));
            let omc = f32x8::splat(0.5) * u_minus_d.dot(&u_minus_d);
            let inside = omc.simd_lt(f32x8::splat(spot.one_minus_cos_outer));
            f = inside.select(f * pow_cos(f32x8::ONE - omc, omc, spot.focus, self.pow), zero);
        }
        // A light exactly at the point contributes nothing.
        (L, d2.simd_gt(zero).select(f, zero))
    }

    /// S for the scene's model: max(0, N·H)^α (0 where L + V = 0) or max(0, R·V)^α, with
    /// d = 1 − cos computed as ½|N − H|² or ½|R − V|² ([`pow_cos`]): f32's rounding of the
    /// unit vectors' lengths moves d by its square, not its size, so a highlight of
    /// α = 10⁸ keeps its shape (and a cosine rounded above 1 counts as 1).
    fn specular(&self, N: &V3, L: &V3, V: &V3) -> f32x8 {
        let zero = f32x8::ZERO;
        let half = f32x8::splat(0.5);
        match self.model {
            SpecularModel::BlinnPhong => {
                let H = L.add(V);
                let len2 = H.dot(&H);
                let H = H.scale(f32x8::ONE / len2.sqrt());
                let N_H = N.sub(&H);
                let s = pow_cos(N.dot(&H), half * N_H.dot(&N_H), self.alpha, self.pow);
                len2.simd_gt(zero).select(s, zero)
            }
            SpecularModel::Phong => {
                let R = N.scale(f32x8::splat(2.0) * N.dot(L)).sub(L);
                let R_V = R.sub(V);
                pow_cos(R.dot(V), half * R_V.dot(&R_V), self.alpha, self.pow)
            }
        }
    }
}

/// A light's emitter in the frame.
fn source(emitter: Emitter, axes: &impl Fn(DVec3) -> DVec3, origin: DVec3) -> SourceF {
    let (position, attenuation, cone) = match emitter {
        Emitter::Directional { direction } => return SourceF::Directional { L: f3(axes(-direction)) },
        Emitter::Point { position, attenuation } => (position, attenuation, None),
        Emitter::Spot { position, attenuation, cone } => (position, attenuation, Some(cone)),
    };
    let atten = if attenuation.is_constant() {
        AttenF::Constant((1.0 / attenuation.a0) as f32)
    } else {
        let a = attenuation;
        AttenF::Quadratic { a0: a.a0 as f32, a1: a.a1 as f32, a2: a.a2 as f32 }
    };
    let spot = cone.map(|cone| SpotF {
        D: f3(axes(cone.axis())),
        one_minus_cos_outer: cone.one_minus_cos_outer() as f32,
        focus: cone.focus() as f32,
    });
    SourceF::Local { pos: f3(axes(position - origin)), atten, spot }
}
