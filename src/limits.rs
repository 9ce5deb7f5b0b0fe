//! Time-independent resource limits. Anything above them is refused with
//! [`crate::Error::TooLarge`] or [`crate::Error::Invalid`] before any work or allocation,
//! but for the march work of heightfields and polygons ([`MAX_MARCH_WORK`]), which is only
//! known while rendering: it is metered per row ([`work::Meter`]) and a render over it
//! stops there with [`crate::Error::TooLarge`].

/// Most pixels in one output image (64 Mi: 8192 × 8192, 256 MiB as RGBA).
pub const MAX_PIXELS: u64 = 1 << 26;
/// Longest side of an output image.
pub const MAX_SIDE: u32 = 16_384;
/// Most supersamples per pixel side (n × n per pixel).
pub const MAX_SAMPLES: u32 = 16;
/// Most samples in one render, pixels × n² (4 Gi).
pub const MAX_SAMPLE_WORK: u64 = 1 << 32;
/// Most lights in a scene.
pub const MAX_LIGHTS: usize = 64;
/// Most objects (spheres and heightfields together) in a scene.
pub const MAX_OBJECTS: usize = 256;
/// Most segments and rings of a tessellated sphere.
pub const MAX_SEGMENTS: u32 = 1024;
/// Most rings of a tessellated sphere.
pub const MAX_RINGS: u32 = 512;
/// Most polygons of all tessellated spheres of a scene together (2²⁰, about 140 MiB).
pub const MAX_POLYGONS: u64 = 1 << 20;
/// Most bumps or waves in one heightfield.
pub const MAX_TERMS: usize = 256;
/// Most pixels in a heightmap image, and in all of a scene's heightmaps together (16 Mi).
pub const MAX_HEIGHTMAP_PIXELS: u64 = 1 << 24;
/// Largest magnitude of any number in a scene file (coordinates, lengths, colours,
/// intensities, exponents): with it, and with lengths and a0 at least [`MIN_POSITIVE`],
/// every intermediate of the f32 shader stays finite (f_att·I·k ≤ 10²⁷ per light).
pub const MAX_MAGNITUDE: f64 = 1e9;
/// Smallest length (radius, view height, bump width, wavelength) and attenuation a0.
pub const MIN_POSITIVE: f64 = 1e-9;
/// Largest scene file read, in bytes.
pub const MAX_SCENE_BYTES: u64 = 1 << 20;

/// Refuses an image whose pixels or samples are over the budget: sides in
/// 1..=[`MAX_SIDE`], at most [`MAX_PIXELS`] pixels, n in 1..=[`MAX_SAMPLES`] and at most
/// [`MAX_SAMPLE_WORK`] samples in all.
///
/// # Errors
/// Which limit is exceeded, with the numbers.
pub fn check_budget(width: u64, height: u64, samples: u64) -> Result<(), String> {
    let pixels = width.saturating_mul(height);
    let work = pixels.saturating_mul(samples.saturating_mul(samples));
    let side = u64::from(MAX_SIDE);
    if width == 0 || height == 0 {
        Err(format!("{width}×{height} pixels: a side is 0"))
    } else if width > side || height > side {
        Err(format!("{width}×{height} pixels: a side is over the limit of {side}"))
    } else if pixels > MAX_PIXELS {
        Err(format!("{width}×{height} = {pixels} pixels is over the budget of {MAX_PIXELS} pixels"))
    } else if samples == 0 || samples > u64::from(MAX_SAMPLES) {
        Err(format!("{samples}×{samples} samples per pixel: n must be in 1..={MAX_SAMPLES}"))
    } else if work > MAX_SAMPLE_WORK {
        Err(format!(
            "{width}×{height} pixels × {samples}×{samples} samples = {work} samples is over the budget of {MAX_SAMPLE_WORK} samples"
        ))
    } else {
        Ok(())
    }
}

/// Most work a render's samples may need before any march or polygon search, in units of
/// about 2.4 ns of one core here (an analytic sphere tested, a quarter of a light shaded,
/// at one sample): 5·10¹⁰, about a minute on 2 cores. Measured: the 1024² sphere scene at
/// one sample is 5 units a sample, 6 ms.
pub const MAX_WORK: u64 = 50_000_000_000;

/// Most work a render's heightfield marches and polygon searches may do, counted as they
/// run ([`work::Meter`]), in units of one term of h evaluated (a bump, a wave, a sample of a
/// bicubic patch) or one polygon tested: 2·10⁹. A unit costs 6–50 ns of one core here
/// (6 for heightmap cells, 15 for waves that cancel, seen grazing), so the budget is
/// 6–50 s on 2 cores.
pub const MAX_MARCH_WORK: u64 = 2_000_000_000;

/// Work units of one sample before any march or polygon search ([`MAX_WORK`]): each
/// object's fixed cost (an analytic sphere or a heightfield 1, a polygonal sphere
/// [`POLYGON_WALK_COST`]), plus [`LIGHT_COST`] a light.
pub const LIGHT_COST: u64 = 4;
/// The fixed cost of a polygonal sphere per sample: its walk to the face.
pub const POLYGON_WALK_COST: u64 = 16;

/// Refuses a render whose work is known before it starts to be over [`MAX_WORK`]: samples
/// × (the objects' fixed costs + [`LIGHT_COST`] × lights). What a march or a polygon search
/// adds is counted while rendering ([`work::Meter`]).
///
/// # Errors
/// Which product is too big, with the numbers.
pub fn check_work(samples: u64, object_cost: u64, lights: u64) -> Result<(), String> {
    let per_sample = object_cost.saturating_add(LIGHT_COST.saturating_mul(lights));
    let work = samples.saturating_mul(per_sample);
    if work > MAX_WORK {
        return Err(format!(
            "{samples} samples × ({object_cost} for the objects + {LIGHT_COST} × {lights} lights) = {work} work units is \
             over the budget of {MAX_WORK:e} (about a minute on 2 cores): lower the image size or samples, or the \
             number of objects or lights"
        ));
    }
    Ok(())
}

/// The work of a render counted as it is done: heightfield marches and polygon searches
/// charge what they evaluate, and a render stops once its budget is spent.
pub mod work {
    use std::cell::{Cell, RefCell};
    use std::sync::Arc;
    use std::sync::atomic::{AtomicU64, Ordering};

    /// The work units one render has used, shared by the threads rendering its rows.
    #[derive(Debug)]
    pub struct Meter {
        used: AtomicU64,
        budget: u64,
    }

    thread_local! {
        /// The meter of the render this thread is working for, if any.
        static CURRENT: RefCell<Option<Arc<Meter>>> = const { RefCell::new(None) };
        /// Units charged on this thread and not yet added to the meter.
        static PENDING: Cell<u64> = const { Cell::new(0) };
    }

    /// Units charged before they are added to the shared count (so atomics are rare).
    const FLUSH: u64 = 1 << 16;

    impl Meter {
        /// A meter with `budget` units ([`super::MAX_MARCH_WORK`] for renders).
        #[must_use]
        pub fn new(budget: u64) -> Arc<Meter> {
            Arc::new(Meter { used: AtomicU64::new(0), budget })
        }

        /// Runs `f` (one row of a render) with this meter charged on this thread: exactly
        /// the units charged inside `f`, and the meter before is back afterwards, even if
        /// `f` panics.
        pub fn run<R>(self: &Arc<Self>, f: impl FnOnce() -> R) -> R {
            /// Credits what `f` charged to this meter and puts the previous one back.
            struct Restore(Option<Arc<Meter>>);
            impl Drop for Restore {
                fn drop(&mut self) {
                    flush();
                    CURRENT.with(|c| *c.borrow_mut() = self.0.take());
                }
            }
            flush(); // units charged before belong to the meter before (or to none)
            let _restore = Restore(CURRENT.with(|c| c.replace(Some(Arc::clone(self)))));
            f()
        }

        /// The units used so far.
        #[must_use]
        pub fn used(&self) -> u64 {
            self.used.load(Ordering::Relaxed)
        }

        /// True once more than the budget is used.
        #[must_use]
        pub fn is_over(&self) -> bool {
            self.used() > self.budget
        }
    }

    fn flush() {
        let n = PENDING.with(|p| p.replace(0));
        if n > 0 {
            CURRENT.with(|c| {
                if let Some(m) = c.borrow().as_ref() {
                    m.used.fetch_add(n, Ordering::Relaxed);
                }
            });
        }
    }

    /// Charges `n` units to the render this thread works for (nothing outside a render).
    pub fn charge(n: u64) {
        let pending = PENDING.with(|p| {
            let v = p.get() + n;
            p.set(v);
            v
        });
        if pending >= FLUSH {
            flush();
        }
    }

    /// True when the render this thread works for has spent its budget: its rows stop.
    #[must_use]
    pub fn over_budget() -> bool {
        CURRENT.with(|c| c.borrow().as_ref().is_some_and(|m| m.is_over()))
    }
}

#[cfg(test)]
mod tests {
    use super::work::{Meter, charge, over_budget};
    use super::*;

    #[test]
    fn the_meter_counts_what_its_rows_charge_and_says_when_the_budget_is_spent() {
        let meter = Meter::new(100);
        meter.run(|| {
            charge(60);
            assert!(!over_budget(), "pending units are not counted before a flush");
        });
        assert_eq!(meter.used(), 60);
        assert!(!meter.is_over());
        meter.run(|| charge(41));
        assert!(meter.is_over());
        charge(1_000_000); // outside any render: counted nowhere
        assert_eq!(meter.used(), 101);
        meter.run(|| {
            charge(1 << 20); // a flush inside the row
            assert!(over_budget());
        });
    }

    #[test]
    fn a_meter_inside_another_gets_only_its_own_units_and_a_panic_puts_the_outer_back() {
        let (outer, inner) = (Meter::new(1 << 30), Meter::new(1 << 30));
        outer.run(|| {
            charge(5);
            inner.run(|| charge(3));
            charge(2);
            let caught = std::panic::catch_unwind(|| inner.run(|| panic!("a row that panics")));
            assert!(caught.is_err());
            charge(1);
        });
        assert_eq!((outer.used(), inner.used()), (8, 3));
    }

    #[test]
    fn the_static_work_names_its_product() {
        assert!(check_work(1 << 20, 2, 1).is_ok());
        let err = check_work(4_294_967_296, 32, 16).unwrap_err();
        assert!(err.contains("4294967296 samples × (32 for the objects + 4 × 16 lights)"), "{err}");
    }
}
