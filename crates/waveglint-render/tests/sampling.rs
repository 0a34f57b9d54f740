//! Every BSDF's and emitter's sampler against its own density (issue 14):
//! a χ² test of the directions drawn ([`common::chi2`]), ∫ pdf = 1 (less
//! what a lobe loses below the horizon), and a sample's weight equal to
//! `f cos θ / pdf` with f from `eval`.

mod common;

use common::chi2::{chi2, Domain};
use glam::{DMat4, DVec2, DVec3};
use waveglint::heightfield::{Brushed, Isotropic};
use waveglint::optics::Model;
use waveglint::wave::{GaborKernel, WaveSettings};
use waveglint::Heightfield;
use waveglint_render::bsdf::{
    Bsdf, BumpMap, ConductorFresnel, Diffuse, Distribution, Glint, Ior, Lobe, Mask, Material,
    Microfacet, Microgeometry, NormalMap, Plastic, PrepareContext, RoughConductor, RoughDielectric,
    RoughPlastic, Wave, DEFAULT_DRAWN,
};
use waveglint_render::emitter::envmap::LatLong;
use waveglint_render::emitter::studio::studio;
use waveglint_render::emitter::{Emitter, Envmap};
use waveglint_render::shape::{Disk, Rectangle, Shape, ShapeSampler, Sphere};
use waveglint_render::spectrum::{Upsampler, Wavelengths};
use waveglint_render::texture::{Bitmap, BitmapImage, FilterType, Texture, UvTransform, WrapMode};
use waveglint_render::{Ray, SurfaceOptics};

/// The smallest p-value accepted: the tests are deterministic (fixed seeds),
/// and a correct sampler passes with p spread uniformly, so this fails one
/// correct test in a thousand per seed, once and for all.
const P_MIN: f64 = 1e-3;

fn perfect() -> ConductorFresnel {
    ConductorFresnel {
        ior: Ior::Perfect,
        specular_reflectance: DVec3::ONE.into(),
    }
}

fn dir(x: f64, y: f64) -> DVec3 {
    DVec3::new(x, y, (1.0 - x * x - y * y).sqrt())
}

/// χ²-tests `bsdf` for ω_o = `wo` over `domain` with `samples` draws,
/// checks sample = pdf and weight = f cos/pdf on the first 20 000, and that
/// the draws that failed or fell outside the domain are as many as the
/// density puts there; returns ∫ pdf over the domain.
fn check_bsdf(
    name: &str,
    bsdf: &Bsdf,
    surfaces: &[Heightfield],
    wo: DVec3,
    domain: Domain,
    samples: usize,
) -> f64 {
    let wl = Wavelengths::Single(0.5);
    let up = Upsampler::new(&wl);
    let ctx = PrepareContext {
        wavelengths: &wl,
        upsampler: &up,
        optics: SurfaceOptics::Wave,
        surfaces,
        kernel_lobes: true,
    };
    let p = bsdf.prepare(&ctx).unwrap();
    let uv = DVec2::new(0.37, 0.61);
    let mut rng = common::chi2::SplitMix(99);
    for _ in 0..20_000 {
        let u = [rng.next(), rng.next(), rng.next(), rng.next()];
        let Some(s) = p.sample(wo, uv, u) else {
            continue;
        };
        // The sample's own pdf and weight agree with pdf() and eval().
        let pdf = p.pdf(s.wi, wo, uv);
        assert!(
            (s.pdf - pdf).abs() <= 1e-9 * pdf,
            "{name}: sample pdf {} vs pdf {pdf}",
            s.pdf
        );
        let f = p.eval(s.wi, wo, uv, Lobe::Kernels).unwrap();
        // eval_pdf is exactly both.
        let (f2, pdf2) = p.eval_pdf(s.wi, wo, uv, Lobe::Kernels).unwrap();
        assert_eq!(
            (f2.get(0).to_bits(), pdf2.to_bits()),
            (f.get(0).to_bits(), pdf.to_bits()),
            "{name}: eval_pdf"
        );
        let want = f.get(0) * s.wi.z / pdf;
        let got = s.weight().get(0);
        assert!(
            (got - want).abs() <= 1e-5 * want.max(1e-3),
            "{name}: weight {got} vs f cos/pdf {want}"
        );
    }
    let result = chi2(
        domain,
        samples,
        7,
        |u| p.sample(wo, uv, u).map(|s| s.wi),
        |wi| p.pdf(wi, wo, uv),
    );
    assert!(
        result.p_value > P_MIN,
        "{name}: χ² = {:.1} on {} dof, p = {:.2e}; worst bin {} observed {} expected {:.1}",
        result.statistic,
        result.dof,
        result.p_value,
        result.worst.0,
        result.worst.1,
        result.worst.2
    );
    assert!(
        (result.outside - (1.0 - result.integral)).abs() < 3e-3,
        "{name}: {} of the draws outside, but 1 − ∫pdf = {}",
        result.outside,
        1.0 - result.integral
    );
    result.integral
}

#[test]
fn diffuse_samples_its_cosine_density() {
    let d = Bsdf::Diffuse(Diffuse {
        reflectance: DVec3::splat(0.6).into(),
    });
    let integral = check_bsdf(
        "diffuse",
        &d,
        &[],
        dir(0.3, 0.2),
        Domain::Sphere { n: 16, sub: 12 },
        400_000,
    );
    assert!((integral - 1.0).abs() < 1e-3, "{integral}");
}

#[test]
fn rough_conductors_sample_their_visible_normals() {
    for distribution in [Distribution::Ggx, Distribution::Beckmann] {
        for (au, av, wo) in [
            (0.3, 0.3, dir(0.0, 0.0)),
            (0.2, 0.45, dir(0.5, -0.3)),
            (0.5, 0.15, dir(-0.8, 0.1)),
        ] {
            let r = Bsdf::RoughConductor(RoughConductor {
                microfacet: Microfacet {
                    distribution,
                    alpha_u: au,
                    alpha_v: av,
                },
                alpha: None,
                fresnel: perfect(),
            });
            let name = format!("{distribution:?} α = ({au}, {av}), ω_o = {wo}");
            let integral = check_bsdf(
                &name,
                &r,
                &[],
                wo,
                Domain::Sphere { n: 24, sub: 12 },
                400_000,
            );
            // Rays reflected below the horizon are lost: ∫ pdf ≤ 1.
            assert!(
                integral <= 1.0 + 2e-3 && integral > 0.5,
                "{name}: ∫pdf = {integral}"
            );
        }
    }
}

/// Draws for the wave-optics samplers, whose densities cost microseconds.
const WAVE_SAMPLES: usize = 150_000;

fn micro() -> Microgeometry {
    Microgeometry {
        surface: 0,
        uv_scale: 10_000.0,
    }
}

/// Both forms of the kernel lobe: its whole sum, and the subset of kernels
/// drawn at the (fixed) hit point, sampled and evaluated alike.
#[test]
fn wave_and_glint_sample_their_kernel_lobe() {
    let iso = Isotropic::default().generate(256, 256, 1.0, 3).unwrap();
    let brushed = Brushed::default().generate(256, 256, 1.0, 4).unwrap();
    let cases = [("isotropic", iso, 0), ("brushed", brushed, 0)];
    let drawn = cases.clone().map(|(s, hf, _)| (s, hf, DEFAULT_DRAWN));
    for (surface, hf, lobe_kernels) in cases.into_iter().chain(drawn) {
        let surfaces = [hf];
        for (model, wo) in [
            (Model::Rohs, dir(0.2, 0.1)),
            (Model::Kirchhoff, dir(-0.5, 0.3)),
        ] {
            let wave = Bsdf::Wave(Wave {
                micro: micro(),
                settings: WaveSettings {
                    model,
                    coherence: 10.0,
                    ..WaveSettings::default()
                },
                subdivide: waveglint_render::bsdf::Subdivide::Fixed(1),
                fresnel: perfect(),
                lobe_kernels,
            });
            let domain = Domain::Disc {
                c: [-wo.x, -wo.y],
                h: 0.5,
                n: 24,
                sub: 12,
            };
            let name = format!("wave {model:?} on {surface}, lobe_kernels {lobe_kernels}");
            // The window holds nearly all of the lobe.
            let integral = check_bsdf(&name, &wave, &surfaces, wo, domain, WAVE_SAMPLES);
            assert!(integral > 0.97, "{name}: ∫pdf over the window = {integral}");
        }
        let glint = Bsdf::Glint(Glint {
            micro: micro(),
            wave: WaveSettings::default(),
            roughness: None,
            fresnel: perfect(),
            lobe_kernels,
        });
        let wo = dir(0.3, -0.2);
        let domain = Domain::Disc {
            c: [-wo.x, -wo.y],
            h: 0.5,
            n: 24,
            sub: 12,
        };
        check_bsdf(
            &format!("glint on {surface}, lobe_kernels {lobe_kernels}"),
            &glint,
            &surfaces,
            wo,
            domain,
            WAVE_SAMPLES,
        );
    }
}

/// A `wave` BSDF rendered with geometric optics keeps its own kernel lobe
/// (model and kernels, curvature ones included) for light other than direct
/// point light: the lobe's draws, densities and values are the wave
/// optics', to the bit.
#[test]
fn geometric_optics_keeps_a_wave_bsdfs_kernel_lobe() {
    let surfaces = [Isotropic::default().generate(128, 128, 1.0, 5).unwrap()];
    let wl = Wavelengths::Single(0.5);
    let up = Upsampler::new(&wl);
    let ctx = |optics| PrepareContext {
        wavelengths: &wl,
        upsampler: &up,
        optics,
        surfaces: &surfaces,
        kernel_lobes: true,
    };
    let (wo, uv) = (dir(0.2, 0.1), DVec2::new(0.37, 0.61));
    for kernel in [GaborKernel::Linear, GaborKernel::Curvature] {
        for lobe_kernels in [0, DEFAULT_DRAWN] {
            let name = format!("{kernel:?} kernels, lobe_kernels {lobe_kernels}");
            let bsdf = Bsdf::Wave(Wave {
                micro: micro(),
                settings: WaveSettings {
                    model: Model::Kirchhoff,
                    kernel,
                    ..WaveSettings::default()
                },
                subdivide: waveglint_render::bsdf::Subdivide::Fixed(1),
                fresnel: perfect(),
                lobe_kernels,
            });
            let wave = bsdf.prepare(&ctx(SurfaceOptics::Wave)).unwrap();
            let geometric = bsdf.prepare(&ctx(SurfaceOptics::Geometric)).unwrap();
            let mut rng = common::chi2::SplitMix(5);
            let mut drawn = 0;
            for _ in 0..200 {
                let u = [rng.next(), rng.next(), rng.next(), rng.next()];
                let (a, b) = (wave.sample(wo, uv, u), geometric.sample(wo, uv, u));
                let key = |s: &waveglint_render::bsdf::BsdfSample| (s.wi, s.pdf.to_bits());
                assert_eq!(a.as_ref().map(key), b.as_ref().map(key), "{name}: draws");
                let Some(s) = a else { continue };
                drawn += 1;
                let f = |p: &waveglint_render::bsdf::Prepared| {
                    p.eval(s.wi, wo, uv, Lobe::Kernels)
                        .unwrap()
                        .get(0)
                        .to_bits()
                };
                assert_eq!(f(&wave), f(&geometric), "{name}: f at {}", s.wi);
            }
            assert!(drawn > 100, "{name}: {drawn} of 200 draws");
        }
    }
}

#[test]
fn envmap_samples_luminance_times_sin_theta() {
    // The studio's soft boxes, and a map with black regions and one bright
    // texel, turned by to_world.
    let mut spot = LatLong {
        width: 64,
        height: 32,
        rgb: vec![[0.0; 3]; 64 * 32],
    };
    for i in 0..64 * 12 {
        spot.rgb[i] = [0.2, 0.3, 0.1];
    }
    spot.rgb[20 * 64 + 40] = [50.0, 40.0, 30.0];
    for (name, map) in [("studio", studio(128)), ("spot", spot)] {
        let e = Emitter::Envmap(Envmap {
            map: std::sync::Arc::new(map),
            scale: 2.0,
            to_world: DMat4::from_rotation_x(1.0) * DMat4::from_rotation_z(0.3),
        });
        let wl = Wavelengths::default();
        let up = Upsampler::new(&wl);
        let p = e.prepare(&up, &[]).unwrap();
        let r = chi2(
            Domain::Sphere { n: 32, sub: 48 },
            1_000_000,
            11,
            |u| p.sample_direction(DVec3::ZERO, [u[0], u[1]]).map(|s| s.wi),
            |w| p.pdf_direction(DVec3::ZERO, w, None),
        );
        assert!(r.p_value > P_MIN, "{name}: {r:?}");
        assert!(
            (r.integral - 1.0).abs() < 2e-3 && r.outside == 0.0,
            "{name}: {r:?}"
        );
        // The radiance a sample carries is eval's in its direction.
        let s = p.sample_direction(DVec3::ZERO, [0.3, 0.7]).unwrap();
        assert_eq!(s.radiance, p.eval_infinite(s.wi).unwrap());
    }
}

#[test]
fn area_emitters_sample_their_shapes() {
    let shapes = [
        Shape::Rectangle(Rectangle::new(
            DMat4::from_translation(DVec3::new(0.3, -0.2, 2.0))
                * DMat4::from_scale(DVec3::new(1.5, 0.5, 1.0))
                * DMat4::from_rotation_x(2.5),
            false,
        )),
        Shape::Disk(Disk::new(
            DMat4::from_translation(DVec3::new(0.0, 0.0, -1.5)),
            true,
        )),
        Shape::Sphere(Sphere::new(
            DVec3::new(1.0, 2.0, 0.5),
            0.7,
            DMat4::IDENTITY,
            false,
        )),
    ];
    for (k, shape) in shapes.iter().enumerate() {
        let sampler = ShapeSampler::new(shape).unwrap();
        let p = DVec3::new(0.1, 0.05, 0.0);
        let r = chi2(
            Domain::Sphere { n: 48, sub: 32 },
            500_000,
            13 + k as u64,
            |u| {
                sampler
                    .sample(p, [u[0], u[1]])
                    .map(|s| (s.p - p).normalize())
            },
            |w| match shape.intersect(0, &Ray::new(p, w), 0.0, f64::INFINITY) {
                Some(h) => sampler.pdf(p, h.p, h.ng),
                None => 0.0,
            },
        );
        assert!(r.p_value > P_MIN, "shape {k}: {r:?}");
        assert!(
            (r.integral - 1.0).abs() < 5e-3 && r.outside == 0.0,
            "shape {k}: {r:?}"
        );
    }
}

/// χ²-tests a BSDF that may transmit and may have delta lobes, for ω_o =
/// `wo` (either side) over the sphere: the smooth draws against pdf, their
/// pdf and weight `f |cos θ_i| / pdf` against pdf() and eval() on the first
/// 20 000, and the delta draws' share against `1 − ∫ pdf − lost`. Returns
/// (∫ pdf, the delta draws' share).
fn check_transmitting(name: &str, bsdf: &Bsdf, wo: DVec3, samples: usize) -> (f64, f64) {
    let wl = Wavelengths::Single(0.5);
    let up = Upsampler::new(&wl);
    let ctx = PrepareContext {
        wavelengths: &wl,
        upsampler: &up,
        optics: SurfaceOptics::Wave,
        surfaces: &[],
        kernel_lobes: true,
    };
    let p = bsdf.prepare(&ctx).unwrap();
    let uv = DVec2::new(0.37, 0.61);
    let mut rng = common::chi2::SplitMix(7);
    let n = 20_000;
    let mut delta = 0usize;
    for _ in 0..n {
        let u = [rng.next(), rng.next(), rng.next(), rng.next()];
        let Some(s) = p.sample(wo, uv, u) else {
            continue;
        };
        assert!(s.weight().is_finite(), "{name}: weight {:?}", s.weight());
        assert_eq!(
            s.is_transmission(),
            s.wi.z * wo.z < 0.0,
            "{name}: flags {:?} for ω_i {}",
            s.flags,
            s.wi
        );
        if s.is_delta() {
            delta += 1;
            continue;
        }
        let pdf = p.pdf(s.wi, wo, uv);
        assert!(
            (s.pdf - pdf).abs() <= 1e-9 * pdf,
            "{name}: sample pdf {} vs pdf {pdf}",
            s.pdf
        );
        let f = p.eval(s.wi, wo, uv, Lobe::Kernels).unwrap();
        let want = f.get(0) * s.wi.z.abs() / pdf;
        let got = s.weight().get(0);
        assert!(
            (got - want).abs() <= 1e-6 * want.max(1e-3),
            "{name}: weight {got} vs f |cos|/pdf {want}"
        );
    }
    let result = chi2(
        Domain::Sphere { n: 24, sub: 40 },
        samples,
        17,
        |u| p.sample(wo, uv, u).filter(|s| !s.is_delta()).map(|s| s.wi),
        |wi| p.pdf(wi, wo, uv),
    );
    assert!(
        result.p_value > P_MIN,
        "{name}: χ² = {:.1} on {} dof, p = {:.2e}; worst bin {} observed {} expected {:.1}",
        result.statistic,
        result.dof,
        result.p_value,
        result.worst.0,
        result.worst.1,
        result.worst.2
    );
    (result.integral, delta as f64 / n as f64)
}

fn dir_below(x: f64, y: f64) -> DVec3 {
    let d = dir(x, y);
    DVec3::new(d.x, d.y, -d.z)
}

#[test]
fn rough_dielectrics_sample_reflection_and_refraction_from_both_sides() {
    for distribution in [Distribution::Ggx, Distribution::Beckmann] {
        for (au, av, eta, wo) in [
            (0.3, 0.3, 1.5, dir(0.0, 0.0)),
            (0.2, 0.45, 1.33, dir(0.5, -0.3)),
            (0.4, 0.4, 1.5, dir_below(0.3, 0.2)),
            (0.5, 0.15, 2.4, dir_below(-0.8, 0.1)),
        ] {
            let b = Bsdf::RoughDielectric(RoughDielectric {
                microfacet: Microfacet {
                    distribution,
                    alpha_u: au,
                    alpha_v: av,
                },
                eta,
                specular_reflectance: DVec3::ONE,
                specular_transmittance: DVec3::ONE,
            });
            let name =
                format!("roughdielectric {distribution:?} α = ({au}, {av}), η = {eta}, ω_o = {wo}");
            let (integral, delta) = check_transmitting(&name, &b, wo, 400_000);
            assert_eq!(delta, 0.0, "{name}");
            // Draws that land on the wrong side are lost: ∫ pdf ≤ 1.
            assert!(
                integral <= 1.0 + 3e-3 && integral > 0.6,
                "{name}: ∫pdf = {integral}"
            );
        }
    }
}

#[test]
fn plastics_sample_their_coating_and_base() {
    for (name, b, wo) in [
        (
            "plastic",
            Bsdf::Plastic(Plastic {
                diffuse_reflectance: DVec3::new(0.2, 0.5, 0.8),
                specular_reflectance: DVec3::ONE,
                eta: 1.49,
                nonlinear: false,
            }),
            dir(0.6, 0.3),
        ),
        (
            "roughplastic ggx",
            Bsdf::RoughPlastic(RoughPlastic::new(
                Microfacet {
                    distribution: Distribution::Ggx,
                    alpha_u: 0.3,
                    alpha_v: 0.3,
                },
                DVec3::splat(0.5),
                DVec3::ONE,
                1.49,
                true,
            )),
            dir(0.5, -0.2),
        ),
        (
            "roughplastic beckmann",
            Bsdf::RoughPlastic(RoughPlastic::new(
                Microfacet {
                    distribution: Distribution::Beckmann,
                    alpha_u: 0.1,
                    alpha_v: 0.1,
                },
                DVec3::splat(0.8),
                DVec3::splat(0.5),
                1.8,
                false,
            )),
            dir(-0.2, 0.1),
        ),
    ] {
        let (integral, delta) = check_transmitting(name, &b, wo, 400_000);
        // The smooth coating's delta takes the rest; the rough coating's
        // glossy lobe loses a little below the horizon.
        if name == "plastic" {
            assert!(
                delta > 0.01 && (integral + delta - 1.0).abs() < 5e-3,
                "{name}: ∫pdf {integral} + delta {delta}"
            );
        } else {
            assert!(
                delta == 0.0 && integral > 0.95 && integral < 1.0 + 2e-3,
                "{name}: ∫pdf {integral}"
            );
        }
    }
}

#[test]
fn masks_sample_nested_lobes_and_pass_the_rest() {
    let nested = |bsdf, two_sided| Box::new(Material { bsdf, two_sided });
    let rough = Bsdf::RoughConductor(RoughConductor {
        microfacet: Microfacet {
            distribution: Distribution::Ggx,
            alpha_u: 0.3,
            alpha_v: 0.3,
        },
        alpha: None,
        fresnel: perfect(),
    });
    let diffuse = Bsdf::Diffuse(Diffuse {
        reflectance: DVec3::splat(0.6).into(),
    });
    for (name, m, wo, nested_share) in [
        (
            "mask(roughconductor)",
            Mask {
                opacity: 0.3,
                nested: nested(rough, false),
            },
            dir(0.4, 0.1),
            0.3,
        ),
        (
            "mask(twosided(diffuse)) from behind",
            Mask {
                opacity: 0.7,
                nested: nested(diffuse, true),
            },
            dir_below(0.2, 0.5),
            0.7,
        ),
    ] {
        let (integral, delta) = check_transmitting(name, &Bsdf::Mask(m), wo, 300_000);
        let null = 1.0 - nested_share;
        assert!(
            (delta - null).abs() < 0.015,
            "{name}: null share {delta}, want {null}"
        );
        assert!(
            integral <= nested_share + 3e-3 && integral > nested_share * 0.9 - 1e-9,
            "{name}: ∫pdf = {integral}, want about {nested_share}"
        );
    }
}

/// A normal map over a roughconductor and a bump map over a diffuse
/// surface sample the nested lobe in their tilted frame: draws turned back,
/// those that end below the shading frame lost, as much as ∫pdf misses.
#[test]
fn normal_and_bump_maps_sample_their_tilted_nested_lobe() {
    let rough = Bsdf::RoughConductor(RoughConductor {
        microfacet: Microfacet {
            distribution: Distribution::Ggx,
            alpha_u: 0.3,
            alpha_v: 0.3,
        },
        alpha: None,
        fresnel: perfect(),
    });
    // 2·rgb − 1 = (0.5, −0.2, 0.84): a normal tilted by about 31°.
    let normalmap = Bsdf::NormalMap(NormalMap {
        normalmap: Texture::Constant(DVec3::new(0.75, 0.4, 0.92)),
        nested: Box::new(rough),
    });
    // A height ramp along u and v (the lookup at (0.37, 0.61) has slopes
    // of about 0.6 and 0.3 over the unit square's ∂p/∂u, ∂p/∂v).
    let (w, h) = (8usize, 8usize);
    let rgb = (0..w * h)
        .map(|i| [(0.6 * (i % w) as f64 / w as f64 + 0.3 * (i / w) as f64 / h as f64) as f32; 3])
        .collect();
    let bumpmap = Bsdf::BumpMap(BumpMap {
        height: Texture::Bitmap(Bitmap {
            image: std::sync::Arc::new(BitmapImage {
                width: w,
                height: h,
                rgb,
            }),
            filter: FilterType::Bilinear,
            wrap: WrapMode::Clamp,
            to_uv: UvTransform::default(),
        }),
        scale: 1.0,
        nested: Box::new(Bsdf::Diffuse(Diffuse {
            reflectance: DVec3::splat(0.6).into(),
        })),
    });
    for (name, b) in [("normalmap", &normalmap), ("bumpmap", &bumpmap)] {
        for wo in [dir(0.0, 0.0), dir(0.6, 0.3), dir(-0.7, 0.2)] {
            let name = format!("{name}, ω_o = {wo}");
            let integral = check_bsdf(
                &name,
                b,
                &[],
                wo,
                Domain::Sphere { n: 24, sub: 12 },
                300_000,
            );
            // Draws below the shading frame are lost, and some always are
            // for a tilted lobe.
            assert!(
                integral < 1.0 - 1e-3 && integral > 0.5,
                "{name}: ∫pdf = {integral}"
            );
        }
    }
}
