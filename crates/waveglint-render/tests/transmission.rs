//! The transmitting BSDFs against physics (issue 19): energy (a dielectric
//! reflects and refracts all it receives, a thin pane too), Snell's law and
//! the Fresnel reflectance at normal incidence, reciprocity, and a white
//! furnace: glass, a pane and a white mask in a uniform environment of
//! radiance 1 leave every pixel at 1.

use std::path::Path;

use glam::{DVec2, DVec3};
use waveglint_render::bsdf::{
    Bsdf, Dielectric, Distribution, Lobe, Mask, Material, Microfacet, Plastic, PrepareContext,
    Prepared, RoughDielectric, RoughPlastic, ThinDielectric,
};
use waveglint_render::spectrum::{Upsampler, Wavelengths};
use waveglint_render::{render, RenderSettings, Scene, SurfaceOptics};

fn prepared(b: &Bsdf) -> Prepared<'_> {
    let wl = Wavelengths::Single(0.5);
    let up = Upsampler::new(&wl);
    let ctx = PrepareContext {
        wavelengths: &wl,
        upsampler: &up,
        optics: SurfaceOptics::Wave,
        surfaces: &[],
        kernel_lobes: true,
    };
    b.prepare(&ctx).unwrap()
}

const UV: DVec2 = DVec2::new(0.5, 0.5);

fn dir(theta: f64, phi: f64) -> DVec3 {
    DVec3::new(
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    )
}

/// Mean sample weight over `n` stratified lobe choices, with the radiance
/// scaling (η_i/η_t)² of refraction undone by `undo`, and the share of
/// transmitted samples.
fn albedo(p: &Prepared, wo: DVec3, n: usize, undo: f64) -> (f64, f64) {
    let (mut sum, mut transmitted) = (0.0, 0usize);
    let mut state = 12345u64;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for i in 0..n {
        let u = [(i as f64 + 0.5) / n as f64, next(), next(), next()];
        if let Some(s) = p.sample(wo, UV, u) {
            let w = s.weight().get(0);
            if s.is_transmission() {
                transmitted += 1;
                sum += w * undo;
            } else {
                sum += w;
            }
        }
    }
    (sum / n as f64, transmitted as f64 / n as f64)
}

#[test]
fn smooth_dielectric_conserves_energy_and_follows_snell_and_fresnel() {
    let eta = 1.5;
    let b = Bsdf::Dielectric(Dielectric {
        eta,
        specular_reflectance: DVec3::ONE,
        specular_transmittance: DVec3::ONE,
    });
    let p = prepared(&b);
    // Normal incidence: F = ((η − 1)/(η + 1))² = 0.04, from outside and inside.
    for wo in [DVec3::Z, -DVec3::Z] {
        let (a, t) = albedo(
            &p,
            wo,
            100_000,
            if wo.z > 0.0 {
                eta * eta
            } else {
                1.0 / (eta * eta)
            },
        );
        assert!((t - 0.96).abs() < 1e-3, "{wo}: transmitted share {t}");
        assert!((a - 1.0).abs() < 1e-6, "{wo}: albedo {a}");
    }
    // Snell: sin θ_t = sin θ_i / η entering, and the weight is 1/η² entering.
    let wo = dir(0.7, 0.4);
    let s = p.sample(wo, UV, [0.999, 0.0, 0.0, 0.0]).unwrap();
    assert!(s.is_transmission() && s.wi.z < 0.0);
    let sin_t = (s.wi.x * s.wi.x + s.wi.y * s.wi.y).sqrt();
    assert!((sin_t - 0.7f64.sin() / eta).abs() < 1e-12, "{sin_t}");
    assert!(
        (s.wi.x / s.wi.y - wo.x / wo.y).abs() < 1e-12,
        "not in the plane of incidence"
    );
    assert!((s.weight().get(0) - 1.0 / (eta * eta)).abs() < 1e-6);
    // Beyond the critical angle from inside, everything reflects.
    let inside = -dir(0.8, 0.0); // sin 0.8 = 0.72 > 1/1.5
    for u in [0.0, 0.5, 0.999] {
        let s = p.sample(inside, UV, [u, 0.0, 0.0, 0.0]).unwrap();
        assert!(!s.is_transmission() && s.wi.z < 0.0);
        assert!((s.weight().get(0) - 1.0).abs() < 1e-6);
    }
}

#[test]
fn thin_pane_conserves_energy_from_both_sides() {
    let b = Bsdf::ThinDielectric(ThinDielectric {
        eta: 1.5,
        specular_reflectance: DVec3::ONE,
        specular_transmittance: DVec3::ONE,
    });
    let p = prepared(&b);
    for wo in [DVec3::Z, dir(1.2, 0.3), -dir(0.5, 2.0)] {
        let (a, t) = albedo(&p, wo, 50_000, 1.0);
        assert!((a - 1.0).abs() < 1e-6, "{wo}: albedo {a}");
        if wo == DVec3::Z {
            // R = 2F/(1 + F) with F = 0.04.
            assert!(
                (1.0 - t - 0.08 / 1.04).abs() < 1e-3,
                "reflected share {}",
                1.0 - t
            );
        }
        // Straight through, unbent.
        let s = p.sample(wo, UV, [0.9999, 0.0, 0.0, 0.0]).unwrap();
        assert!(s.is_transmission() && (s.wi + wo).length() < 1e-15);
    }
}

/// A smooth-ish rough dielectric reflects and refracts nearly all it
/// receives (single scattering loses a little), with refracted radiance
/// scaled by (η_i/η_t)².
#[test]
fn rough_dielectric_nearly_conserves_energy() {
    for distribution in [Distribution::Beckmann, Distribution::Ggx] {
        let eta: f64 = 1.5;
        let b = Bsdf::RoughDielectric(RoughDielectric {
            microfacet: Microfacet {
                distribution,
                alpha_u: 0.05,
                alpha_v: 0.05,
            },
            eta,
            specular_reflectance: DVec3::ONE,
            specular_transmittance: DVec3::ONE,
        });
        let p = prepared(&b);
        for wo in [dir(0.3, 0.0), -dir(0.3, 1.0)] {
            let undo = if wo.z > 0.0 {
                eta * eta
            } else {
                1.0 / (eta * eta)
            };
            let (a, t) = albedo(&p, wo, 200_000, undo);
            assert!(
                a < 1.0 + 1e-3 && a > 0.98,
                "{distribution:?} {wo}: albedo {a}"
            );
            assert!(t > 0.9, "{distribution:?} {wo}: transmitted share {t}");
        }
    }
}

/// f(ω_i, ω_o) = f(ω_o, ω_i) for reflection, and f_t(ω_i, ω_o)/η_o² =
/// f_t(ω_o, ω_i)/η_i² for radiance-scaled refraction (Veach 1997, eq. 5.14),
/// η_o the IOR on ω_o's side.
#[test]
fn reciprocity() {
    let eta = 1.5;
    let rough = Bsdf::RoughDielectric(RoughDielectric {
        microfacet: Microfacet {
            distribution: Distribution::Ggx,
            alpha_u: 0.3,
            alpha_v: 0.2,
        },
        eta,
        specular_reflectance: DVec3::ONE,
        specular_transmittance: DVec3::ONE,
    });
    let plastic = Bsdf::Plastic(Plastic {
        diffuse_reflectance: DVec3::splat(0.6),
        specular_reflectance: DVec3::ONE,
        eta: 1.49,
        nonlinear: false,
    });
    let roughplastic = Bsdf::RoughPlastic(RoughPlastic::new(
        Microfacet {
            distribution: Distribution::Beckmann,
            alpha_u: 0.2,
            alpha_v: 0.2,
        },
        DVec3::splat(0.6),
        DVec3::ONE,
        1.49,
        false,
    ));
    let mask = Bsdf::Mask(Mask {
        opacity: 0.4,
        nested: Box::new(Material {
            bsdf: roughplastic.clone(),
            two_sided: false,
        }),
    });
    let f = |p: &Prepared, wi, wo| p.eval(wi, wo, UV, Lobe::Kernels).unwrap().get(0);
    let pairs = [
        (dir(0.4, 0.3), dir(1.0, 2.5)),
        (dir(0.1, 1.0), dir(0.7, 1.1)),
    ];
    for b in [&rough, &plastic, &roughplastic, &mask] {
        let p = prepared(b);
        for (a, c) in pairs {
            let (x, y) = (f(&p, a, c), f(&p, c, a));
            assert!(x > 0.0 && (x - y).abs() <= 1e-6 * x, "{b:?}: {x} vs {y}");
        }
    }
    let p = prepared(&rough);
    // a outside (η = 1), c inside (η = 1.5), near the refracted direction.
    for (a, c) in [
        (dir(0.4, 0.3), -dir(0.3, 0.5)),
        (dir(1.0, 2.0), -dir(0.5, 1.7)),
    ] {
        let (x, y) = (f(&p, a, c), f(&p, c, a));
        // f(a ← c) with ω_o = c inside: / η_c²; with ω_o = a outside: / 1.
        assert!(
            x > 0.0 && (x / (eta * eta) - y).abs() <= 1e-6 * y,
            "{x} vs {y}"
        );
    }
}

/// Inside a uniform environment of radiance 1 with nothing that absorbs,
/// radiance is 1 everywhere (the white furnace): a glass sphere (entering
/// and leaving scale by 1/η² and η²), a thin pane, and a mask over a white
/// two-sided diffuse card.
#[test]
fn white_furnace_through_glass_pane_and_mask() {
    let xml = r#"<scene version="3.0.0">
    <integrator type="path"><integer name="rr_depth" value="20"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, -6, 0" target="0, 0, 0" up="0, 0, 1"/></transform>
        <film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="24"/></film>
        <sampler type="independent"/>
    </sensor>
    <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
    <shape type="sphere"><point name="center" x="-1" y="0" z="0"/><float name="radius" value="0.9"/>
        <bsdf type="dielectric"><float name="int_ior" value="1.7"/></bsdf></shape>
    <shape type="rectangle"><transform name="to_world"><scale value="0.6"/><rotate x="1" angle="70"/><translate x="0.8" y="0" z="0.7"/></transform>
        <bsdf type="thindielectric"/></shape>
    <shape type="rectangle"><transform name="to_world"><scale value="0.6"/><rotate x="1" angle="110"/><translate x="0.8" y="0" z="-0.7"/></transform>
        <bsdf type="mask"><float name="opacity" value="0.6"/><bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="1"/></bsdf></bsdf></bsdf></shape>
</scene>"#;
    let scene = Scene::from_str(xml, Path::new("furnace.xml"), &[]).unwrap();
    let img = render(
        &scene,
        RenderSettings {
            sample_count: Some(64),
            seed: 3,
            ..RenderSettings::default()
        },
        None,
        &|_| {},
    )
    .unwrap();
    let grey: Vec<f64> = img
        .rgb
        .iter()
        .map(|p| f64::from(p[0] + p[1] + p[2]) / 3.0)
        .collect();
    let mean = grey.iter().sum::<f64>() / grey.len() as f64;
    let worst = grey.iter().map(|v| (v - 1.0).abs()).fold(0.0, f64::max);
    eprintln!("furnace: mean {mean}, worst pixel off by {worst}");
    assert!((mean - 1.0).abs() < 5e-3, "mean {mean}");
    assert!(worst < 0.25, "a pixel is off by {worst}");
}

/// A mask over a one-sided BSDF seen from behind shows only its null lobe:
/// −ω_o with weight 1 in a share 1 − α of the draws, nothing else.
#[test]
fn mask_over_a_one_sided_bsdf_from_behind_only_passes_light() {
    let b = Bsdf::Mask(Mask {
        opacity: 0.7,
        nested: Box::new(Material {
            bsdf: Bsdf::Plastic(Plastic {
                diffuse_reflectance: DVec3::splat(0.5),
                specular_reflectance: DVec3::ONE,
                eta: 1.5,
                nonlinear: false,
            }),
            two_sided: false,
        }),
    });
    let p = prepared(&b);
    let wo = -dir(0.5, 1.0);
    let (mut null, n) = (0, 10_000);
    for i in 0..n {
        let u = [(i as f64 + 0.5) / n as f64, 0.3, 0.6, 0.2];
        if let Some(s) = p.sample(wo, UV, u) {
            assert!(s.is_delta() && s.is_transmission() && !s.is_refraction());
            assert!((s.wi + wo).length() < 1e-15 && (s.weight().get(0) - 1.0).abs() < 1e-6);
            null += 1;
        }
    }
    assert_eq!(null, 3000);
    let wi = -dir(0.3, 2.0);
    assert_eq!(p.eval(wi, wo, UV, Lobe::Kernels).unwrap().get(0), 0.0);
    assert_eq!(p.pdf(wi, wo, UV), 0.0);
    // From the front the nested plastic shows, scaled by α.
    let plastic = Bsdf::Plastic(Plastic {
        diffuse_reflectance: DVec3::splat(0.5),
        specular_reflectance: DVec3::ONE,
        eta: 1.5,
        nonlinear: false,
    });
    let nested = prepared(&plastic);
    let (a, c) = (dir(0.3, 2.0), dir(0.5, 1.0));
    let f = |p: &Prepared| p.eval(a, c, UV, Lobe::Kernels).unwrap().get(0);
    assert!((f(&p) - 0.7 * f(&nested)).abs() < 1e-7 && f(&nested) > 0.0);
}
