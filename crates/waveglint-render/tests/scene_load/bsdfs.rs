//! BSDFs: each type's values and defaults, shared materials, wave and
//! glint heightfields, and the errors that name the element.

use super::*;

#[test]
fn simple_bsdfs_and_their_defaults() {
    let s = load(&scene(&[
        rect(r#"<bsdf type="diffuse"><rgb name="reflectance" value="0.1, 0.2, 0.3"/></bsdf>"#),
        rect(r#"<bsdf type="diffuse"/>"#),
        rect(r#"<bsdf type="conductor"/>"#),
        rect(r#"<bsdf type="conductor"><string name="material" value="Au"/><rgb name="specular_reflectance" value="0.5"/></bsdf>"#),
        rect(r#"<bsdf type="conductor"><float name="eta" value="1.5"/><spectrum name="k" value="400:2, 700:3"/></bsdf>"#),
        rect(r#"<bsdf type="roughconductor"/>"#),
        rect(r#"<bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alpha_u" value="0.2"/><float name="alpha_v" value="0.3"/><string name="material" value="Cu"/></bsdf>"#),
        rect(r#"<bsdf type="roughconductor"><string name="distribution" value="beckmann"/><float name="alpha" value="0.05"/><float name="alpha_v" value="0.4"/></bsdf>"#),
        rect(r#"<bsdf type="twosided"><bsdf type="roughconductor"><string name="distribution" value="ggx"/></bsdf></bsdf>"#),
        rect(r#"<bsdf type="conductor"><float name="eta" value="0.2"/></bsdf>"#),
    ]
    .join("\n")));
    assert_eq!(s.materials.len(), 10);
    let m = |i| &material(&s, i).bsdf;
    match m(0) {
        Bsdf::Diffuse(d) => assert_eq!(d.reflectance, DVec3::new(0.1, 0.2, 0.3).into()),
        other => panic!("{other:?}"),
    }
    match m(1) {
        Bsdf::Diffuse(d) => assert_eq!(d.reflectance, DVec3::splat(0.5).into()),
        other => panic!("{other:?}"),
    }
    // A conductor's default is Mitsuba's "none": F = 1.
    match m(2) {
        Bsdf::Conductor(c) => {
            assert_eq!(c.fresnel.ior, Ior::Perfect);
            assert_eq!(c.fresnel.specular_reflectance, DVec3::ONE.into());
        }
        other => panic!("{other:?}"),
    }
    match m(3) {
        Bsdf::Conductor(c) => {
            assert_eq!(c.fresnel.ior, Ior::Metal(Metal::Au));
            assert_eq!(c.fresnel.specular_reflectance, DVec3::splat(0.5).into());
        }
        other => panic!("{other:?}"),
    }
    match m(4) {
        Bsdf::Conductor(c) => assert_eq!(
            c.fresnel.ior,
            Ior::Given {
                eta: Spectrum::Constant(1.5),
                k: Spectrum::Samples(vec![(400.0, 2.0), (700.0, 3.0)]),
            }
        ),
        other => panic!("{other:?}"),
    }
    match m(5) {
        Bsdf::RoughConductor(r) => {
            assert_eq!(r.microfacet.distribution, Distribution::Beckmann);
            assert_eq!((r.microfacet.alpha_u, r.microfacet.alpha_v), (0.1, 0.1));
            assert_eq!(r.fresnel.ior, Ior::Perfect);
        }
        other => panic!("{other:?}"),
    }
    match m(6) {
        Bsdf::RoughConductor(r) => {
            assert_eq!(r.microfacet.distribution, Distribution::Ggx);
            assert_eq!((r.microfacet.alpha_u, r.microfacet.alpha_v), (0.2, 0.3));
            assert_eq!(r.fresnel.ior, Ior::Metal(Metal::Cu));
        }
        other => panic!("{other:?}"),
    }
    match m(7) {
        Bsdf::RoughConductor(r) => {
            assert_eq!(r.microfacet.distribution, Distribution::Beckmann);
            assert_eq!((r.microfacet.alpha_u, r.microfacet.alpha_v), (0.05, 0.4));
        }
        other => panic!("{other:?}"),
    }
    assert!(!material(&s, 7).two_sided);
    assert!(material(&s, 8).two_sided);
    match m(8) {
        Bsdf::RoughConductor(r) => assert_eq!(r.microfacet.distribution, Distribution::Ggx),
        other => panic!("{other:?}"),
    }
    // η alone: κ = 0.
    match m(9) {
        Bsdf::Conductor(c) => assert_eq!(
            c.fresnel.ior,
            Ior::Given {
                eta: Spectrum::Constant(0.2),
                k: Spectrum::Constant(0.0),
            }
        ),
        other => panic!("{other:?}"),
    }
}

#[test]
fn wave_defaults_models_and_parameters() {
    let mut shapes = vec![rect(&wave(""))];
    for model in ["ohs", "ghs", "rohs", "rghs", "kirchhoff", "ROHS"] {
        shapes.push(rect(&wave(&format!(
            r#"<string name="model" value="{model}"/>"#
        ))));
    }
    shapes.push(rect(&wave(
        r#"<float name="coherence" value="4.5"/><float name="uv_scale" value="50000"/><integer name="subdivide" value="3"/><string name="kernel" value="curvature"/><string name="material" value="Ag"/><rgb name="specular_reflectance" value="0.5, 0.6, 0.7"/>"#,
    )));
    shapes.push(rect(&format!(
        "<bsdf type=\"twosided\">{}</bsdf>",
        wave(r#"<string name="material" value="none"/>"#)
    )));
    shapes.push(rect(&wave(r#"<string name="subdivide" value="auto"/>"#)));
    shapes.push(rect(&wave(
        r#"<string name="subdivide" value="auto"/><float name="accuracy" value="5"/>"#,
    )));
    let s = load(&scene(&shapes.join("\n")));
    assert_eq!(s.materials.len(), 11);
    // Each wave bsdf has its own nested heightfield.
    assert_eq!(s.surfaces.len(), 11);
    let w = |i: usize| match &material(&s, i).bsdf {
        Bsdf::Wave(w) => w.clone(),
        other => panic!("shape {i}: {other:?}"),
    };
    // Defaults: R-OHS, σ_c = 10 µm, 1 kernel a texel, 1 cm = 10⁴ µm per uv
    // unit, aluminium.
    let d = w(0);
    assert_eq!(d.settings.model, Model::Rohs);
    assert_eq!(d.settings.coherence, 10.0);
    assert_eq!(d.subdivide, Subdivide::Fixed(1));
    assert_eq!(d.settings.kernel, GaborKernel::Linear);
    assert_eq!(d.micro.uv_scale, 10_000.0);
    assert_eq!(d.fresnel.ior, Ior::Metal(Metal::Al));
    assert_eq!(d.fresnel.specular_reflectance, DVec3::ONE.into());
    assert_eq!(d.micro.surface, 0);
    let models = [
        Model::Ohs,
        Model::Ghs,
        Model::Rohs,
        Model::Rghs,
        Model::Kirchhoff,
        Model::Rohs,
    ];
    for (i, model) in models.into_iter().enumerate() {
        assert_eq!(w(i + 1).settings.model, model);
        assert_eq!(w(i + 1).micro.surface, i + 1);
    }
    let g = w(7);
    assert_eq!(g.settings.coherence, 4.5);
    assert_eq!(g.micro.uv_scale, 50_000.0);
    assert_eq!(g.subdivide, Subdivide::Fixed(3));
    for (i, target) in [(9, 0.01), (10, 0.05)] {
        let roughness = Roughness::of(&s.surfaces[i]);
        assert_eq!(w(i).subdivide, Subdivide::Auto { target, roughness });
    }
    assert_eq!(g.settings.kernel, GaborKernel::Curvature);
    assert_eq!(g.fresnel.ior, Ior::Metal(Metal::Ag));
    assert_eq!(
        g.fresnel.specular_reflectance,
        DVec3::new(0.5, 0.6, 0.7).into()
    );
    assert!(material(&s, 8).two_sided);
    assert_eq!(w(8).fresnel.ior, Ior::Perfect);
    assert_eq!(s.surfaces[0], Heightfield::flat(16, 16, 1.0).unwrap());
}

#[test]
fn nested_heightfields_of_each_type() {
    let hf = |ty: &str, params: &str| {
        rect(&format!(
            "<bsdf type=\"wave\"><heightfield type=\"{ty}\">{params}</heightfield></bsdf>"
        ))
    };
    let s = load(&scene(
        &[
            hf(
                "isotropic",
                r#"<integer name="size" value="32"/><float name="texel" value="0.5"/><float name="rms_height" value="0.1"/><float name="correlation" value="2"/><integer name="seed" value="3"/>"#,
            ),
            hf(
                "brushed",
                r#"<integer name="size" value="32"/><float name="rms_height" value="0.05"/><float name="length_along" value="16"/><float name="length_across" value="1.5"/><float name="direction" value="0"/><float name="noise_rms" value="0.002"/><float name="noise_correlation" value="1"/>"#,
            ),
            hf(
                "scratched",
                r#"<integer name="size" value="48"/><integer name="count" value="5"/><float name="depth" value="0.1"/><float name="width" value="1"/><float name="length" value="20"/><float name="noise_rms" value="0.001"/>"#,
            ),
            hf("flat", r#"<integer name="size" value="16"/><float name="texel" value="2"/>"#),
            // The same isotropic parameters and seed: the same heights.
            hf(
                "isotropic",
                r#"<integer name="size" value="32"/><float name="texel" value="0.5"/><float name="rms_height" value="0.1"/><float name="correlation" value="2"/><integer name="seed" value="3"/>"#,
            ),
            // A different seed: different heights.
            hf(
                "isotropic",
                r#"<integer name="size" value="32"/><float name="texel" value="0.5"/><float name="rms_height" value="0.1"/><float name="correlation" value="2"/><integer name="seed" value="4"/>"#,
            ),
            // Scratches with the default count (200 per 1024² µm², at least 1).
            hf("scratched", r#"<integer name="size" value="16"/>"#),
        ]
        .join("\n"),
    ));
    assert_eq!(s.surfaces.len(), 7);
    let sizes: Vec<(usize, usize, f64)> = s
        .surfaces
        .iter()
        .map(|h| (h.width(), h.height(), h.texel()))
        .collect();
    assert_eq!(
        sizes,
        [
            (32, 32, 0.5),
            (32, 32, 1.0),
            (48, 48, 1.0),
            (16, 16, 2.0),
            (32, 32, 0.5),
            (32, 32, 0.5),
            (16, 16, 1.0)
        ]
    );
    let rms = |h: &Heightfield| {
        let d = h.data();
        let mean = d.iter().map(|&v| f64::from(v)).sum::<f64>() / d.len() as f64;
        (d.iter()
            .map(|&v| (f64::from(v) - mean).powi(2))
            .sum::<f64>()
            / d.len() as f64)
            .sqrt()
    };
    for i in [0, 1, 2, 6] {
        assert!(rms(&s.surfaces[i]) > 0.0, "surface {i} is flat");
    }
    assert!(s.surfaces[3].data().iter().all(|&h| h == 0.0));
    assert_eq!(s.surfaces[0], s.surfaces[4]);
    assert_ne!(s.surfaces[0], s.surfaces[5]);
    // Each shape's wave bsdf points at its own surface.
    for i in 0..7 {
        match &material(&s, i).bsdf {
            Bsdf::Wave(w) => assert_eq!(w.micro.surface, i),
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn glint_bsdf() {
    let s = load(&scene(
        &[
            rect(&format!("<bsdf type=\"glint\">{}</bsdf>", flat(16))),
            rect(&format!(
                r#"<bsdf type="glint"><float name="roughness" value="0.02"/><float name="coherence" value="5"/><float name="uv_scale" value="100"/><string name="material" value="Fe"/>{}</bsdf>"#,
                flat(32)
            )),
        ]
        .join("\n"),
    ));
    let g = |i| match &material(&s, i).bsdf {
        Bsdf::Glint(g) => g.clone(),
        other => panic!("{other:?}"),
    };
    assert_eq!(g(0).roughness, None);
    assert_eq!(g(0).wave.coherence, 10.0);
    assert_eq!(g(0).micro.uv_scale, 10_000.0);
    assert_eq!(g(0).fresnel.ior, Ior::Metal(Metal::Al));
    assert_eq!(g(1).roughness, Some(0.02));
    assert_eq!(g(1).wave.coherence, 5.0);
    assert_eq!(g(1).micro.uv_scale, 100.0);
    assert_eq!(g(1).micro.surface, 1);
    assert_eq!(g(1).fresnel.ior, Ior::Metal(Metal::Fe));
    assert_eq!(s.surfaces[1].width(), 32);
}

#[test]
fn heightfield_files() {
    let dir = tempfile::tempdir().unwrap();
    let hf = Heightfield::from_fn(24, 16, 0.5, |x, y| 0.01 * x - 0.02 * y).unwrap();
    hf.save(&dir.path().join("hf.exr")).unwrap();
    let xml = scene(
        &[
            // The file's own texel, 0.5 µm.
            rect(r#"<bsdf type="wave"><string name="filename" value="hf.exr"/></bsdf>"#),
            // Texel and vertical scale given.
            rect(
                r#"<bsdf type="glint"><string name="filename" value="hf.exr"/><float name="texel" value="2"/><float name="vertical_scale" value="3"/></bsdf>"#,
            ),
            // A nested heightfield of type file.
            rect(
                r#"<bsdf type="wave"><heightfield type="file"><string name="filename" value="hf.exr"/><float name="texel" value="0.25"/></heightfield></bsdf>"#,
            ),
        ]
        .join("\n"),
    );
    let s = Scene::from_str(&xml, &dir.path().join(FILE), &[]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.surfaces.len(), 3);
    assert_eq!(s.surfaces[0], hf);
    assert_eq!(
        s.surfaces[1],
        hf.clone().with_texel(2.0).unwrap().scaled(3.0).unwrap()
    );
    assert_eq!(s.surfaces[2], hf.clone().with_texel(0.25).unwrap());
    match &material(&s, 1).bsdf {
        Bsdf::Glint(g) => assert_eq!(g.micro.surface, 1),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_shared_bsdf_is_one_material_and_one_heightfield() {
    let s = load(&scene(&format!(
        r#"<bsdf type="wave" id="metal">
    <float name="coherence" value="5"/>
    <heightfield type="isotropic"><integer name="size" value="32"/></heightfield>
</bsdf>
<heightfield type="brushed" id="grooves"><integer name="size" value="32"/><float name="length_along" value="16"/></heightfield>
<shape type="rectangle"><ref id="metal"/></shape>
<shape type="disk"><ref id="metal"/></shape>
<shape type="sphere"><bsdf type="wave"><ref id="grooves"/></bsdf></shape>
<shape type="sphere"><bsdf type="glint"><ref id="grooves"/></bsdf></shape>
<bsdf type="twosided" id="two">{}</bsdf>
<shape type="rectangle"><ref id="two"/></shape>
<shape type="rectangle"><ref id="two"/></shape>"#,
        wave("")
    )));
    assert_eq!(s.shape_material.len(), 6);
    assert_eq!(s.shape_material[0], s.shape_material[1]);
    assert_eq!(s.shape_material[4], s.shape_material[5]);
    // metal, the two bsdfs on grooves, two.
    assert_eq!(s.materials.len(), 4);
    // metal's, grooves, two's.
    assert_eq!(s.surfaces.len(), 3);
    let surface = |i| match &material(&s, i).bsdf {
        Bsdf::Wave(w) => w.micro.surface,
        Bsdf::Glint(g) => g.micro.surface,
        other => panic!("{other:?}"),
    };
    assert_eq!(surface(2), surface(3));
    assert_ne!(surface(0), surface(2));
    assert!(material(&s, 4).two_sided);
}

/// Mitsuba scenes often write `<ref name="bsdf" id="..."/>`: renaming the
/// reference must not duplicate the material or its heightfield.
#[test]
fn a_shared_bsdf_referenced_by_name_is_still_one_material() {
    let s = load(&scene(
        r#"<bsdf type="wave" id="metal">
    <heightfield type="isotropic" id="bumps"><integer name="size" value="32"/></heightfield>
</bsdf>
<shape type="rectangle"><ref name="bsdf" id="metal"/></shape>
<shape type="disk"><ref name="bsdf" id="metal"/></shape>
<shape type="sphere"><bsdf type="glint"><ref name="surface" id="bumps"/></bsdf></shape>"#,
    ));
    assert_eq!(s.shape_material[0], s.shape_material[1]);
    assert_eq!(s.materials.len(), 2);
    assert_eq!(s.surfaces.len(), 1);
}

/// The dielectric and plastic BSDFs with Mitsuba 3's defaults (values from
/// its `ior.h` table: bk7 1.5046, polypropylene 1.49, air 1.000277, water
/// 1.3330, diamond 2.419), given numbers and names, and `mask`.
#[test]
fn dielectrics_plastics_and_masks_take_mitsubas_defaults() {
    let s = load(&scene(&[
        rect(r#"<bsdf type="dielectric"/>"#),
        rect(r#"<bsdf type="thindielectric"><string name="int_ior" value="Water"/><float name="ext_ior" value="1"/><rgb name="specular_transmittance" value="0.5, 0.6, 0.7"/></bsdf>"#),
        rect(r#"<bsdf type="roughdielectric"><string name="int_ior" value="diamond"/><string name="ext_ior" value="water"/><string name="distribution" value="ggx"/><float name="alpha" value="0.3"/></bsdf>"#),
        rect(r#"<bsdf type="plastic"/>"#),
        rect(r#"<bsdf type="roughplastic"><boolean name="nonlinear" value="true"/></bsdf>"#),
        rect(r#"<bsdf type="mask"><bsdf type="twosided"><bsdf type="diffuse"/></bsdf></bsdf>"#),
    ]
    .join("\n")));
    let m = |i| &material(&s, i).bsdf;
    let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
    match m(0) {
        Bsdf::Dielectric(d) => {
            assert!(close(d.eta, 1.5046 / 1.000277), "{}", d.eta);
            assert_eq!(d.specular_reflectance, DVec3::ONE);
            assert_eq!(d.specular_transmittance, DVec3::ONE);
        }
        other => panic!("{other:?}"),
    }
    match m(1) {
        Bsdf::ThinDielectric(d) => {
            assert!(close(d.eta, 1.3330), "{}", d.eta);
            assert_eq!(d.specular_transmittance, DVec3::new(0.5, 0.6, 0.7));
        }
        other => panic!("{other:?}"),
    }
    match m(2) {
        Bsdf::RoughDielectric(d) => {
            assert!(close(d.eta, 2.419 / 1.3330), "{}", d.eta);
            assert_eq!(d.microfacet.distribution, Distribution::Ggx);
            assert_eq!((d.microfacet.alpha_u, d.microfacet.alpha_v), (0.3, 0.3));
        }
        other => panic!("{other:?}"),
    }
    match m(3) {
        Bsdf::Plastic(p) => {
            assert!(close(p.eta, 1.49 / 1.000277), "{}", p.eta);
            assert_eq!(p.diffuse_reflectance, DVec3::splat(0.5));
            assert_eq!(p.specular_reflectance, DVec3::ONE);
            assert!(!p.nonlinear);
        }
        other => panic!("{other:?}"),
    }
    match m(4) {
        Bsdf::RoughPlastic(p) => {
            assert!(close(p.eta, 1.49 / 1.000277), "{}", p.eta);
            assert_eq!(p.microfacet.distribution, Distribution::Beckmann);
            assert_eq!(p.microfacet.alpha_u, 0.1);
            assert!(p.nonlinear);
        }
        other => panic!("{other:?}"),
    }
    match m(5) {
        Bsdf::Mask(k) => {
            assert_eq!(k.opacity, 0.5);
            assert!(k.nested.two_sided);
            assert!(matches!(k.nested.bsdf, Bsdf::Diffuse(_)));
        }
        other => panic!("{other:?}"),
    }
}

/// An rgb η, κ on a conductor: grey is the number itself; coloured is kept
/// as its colours.
#[test]
fn conductors_take_rgb_eta_and_k() {
    let s = load(&scene(&[
        rect(r#"<bsdf type="conductor"><rgb name="eta" value="0.3"/><rgb name="k" value="2.5"/></bsdf>"#),
        rect(r#"<bsdf type="roughconductor"><rgb name="eta" value="0.2, 0.9, 1.1"/><rgb name="k" value="3.9, 2.4, 2.2"/></bsdf>"#),
        rect(r#"<bsdf type="conductor"><rgb name="eta" value="0.2, 0.9, 1.1"/><float name="k" value="2"/></bsdf>"#),
    ]
    .join("\n")));
    match &material(&s, 0).bsdf {
        Bsdf::Conductor(c) => assert_eq!(
            c.fresnel.ior,
            Ior::Given {
                eta: Spectrum::Constant(0.3),
                k: Spectrum::Constant(2.5)
            }
        ),
        other => panic!("{other:?}"),
    }
    match &material(&s, 1).bsdf {
        Bsdf::RoughConductor(c) => assert_eq!(
            c.fresnel.ior,
            Ior::Rgb {
                eta: DVec3::new(0.2, 0.9, 1.1),
                k: DVec3::new(3.9, 2.4, 2.2)
            }
        ),
        other => panic!("{other:?}"),
    }
    match &material(&s, 2).bsdf {
        Bsdf::Conductor(c) => assert_eq!(
            c.fresnel.ior,
            Ior::Rgb {
                eta: DVec3::new(0.2, 0.9, 1.1),
                k: DVec3::splat(2.0)
            }
        ),
        other => panic!("{other:?}"),
    }
}

#[test]
fn dielectric_and_mask_errors_name_the_element() {
    let one = |bsdf: &str| scene(&rect(bsdf));
    fails_at(
        &one("<bsdf type=\"dielectric\">\n<string name=\"int_ior\" value=\"glas\"/>\n</bsdf>"),
        "type=\"dielectric\"",
        &["int_ior", "unknown IOR \"glas\"", "bk7", "diamond"],
    );
    fails_at(
        &one("<bsdf type=\"plastic\">\n<float name=\"int_ior\" value=\"0\"/>\n</bsdf>"),
        "type=\"plastic\"",
        &["int_ior = 0 is not a positive number"],
    );
    fails_at(
        &one("<bsdf type=\"thindielectric\">\n<float name=\"ext_ior\" value=\"-1.2\"/>\n</bsdf>"),
        "type=\"thindielectric\"",
        &["ext_ior = -1.2 is not a positive number"],
    );
    fails_at(
        &one("<bsdf type=\"roughdielectric\">\n<float name=\"int_ior\" value=\"1.000277\"/>\n</bsdf>"),
        "type=\"roughdielectric\"",
        &["int_ior and ext_ior", "differ"],
    );
    fails_at(
        &one("<bsdf type=\"mask\">\n<float name=\"opacity\" value=\"0.3\"/>\n</bsdf>"),
        "type=\"mask\"",
        &["needs exactly one nested bsdf"],
    );
    fails_at(
        &one("<bsdf type=\"mask\">\n<float name=\"opacity\" value=\"1.5\"/>\n<bsdf type=\"diffuse\"/>\n</bsdf>"),
        "type=\"mask\"",
        &["opacity = 1.5 is not within 0 to 1"],
    );
    fails_at(
        &one("<bsdf type=\"roughplastic\">\n<float name=\"alpha_u\" value=\"0.1\"/>\n<float name=\"alpha_v\" value=\"0.3\"/>\n</bsdf>"),
        "type=\"roughplastic\"",
        &["isotropic"],
    );
    fails_at(
        &one("<bsdf type=\"dielectric\">\n<float name=\"intior\" value=\"1.5\"/>\n</bsdf>"),
        "intior",
        &["unknown parameter \"intior\"", "int_ior"],
    );
    fails_at(
        &one("<bsdf type=\"conductor\">\n<rgb name=\"eta\" value=\"0.2, 0.3, 0.4\"/>\n<spectrum name=\"k\" value=\"400:2, 700:3\"/>\n</bsdf>"),
        "type=\"conductor\"",
        &["both as rgb", "both as spectra"],
    );
}

/// `normalmap` and `bumpmap` wrap their nested bsdf; a normal map may be
/// an rgb.
#[test]
fn normalmap_and_bumpmap_wrap_a_nested_bsdf() {
    let s = load(&scene(&rect(
        r#"<bsdf type="normalmap"><rgb name="normalmap" value="0.6, 0.5, 0.9"/><bsdf type="roughconductor"/></bsdf>"#,
    )));
    match &material(&s, 0).bsdf {
        Bsdf::NormalMap(m) => {
            assert_eq!(m.normalmap.constant(), Some(DVec3::new(0.6, 0.5, 0.9)));
            assert!(matches!(*m.nested, Bsdf::RoughConductor(_)));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn normalmap_and_bumpmap_errors_name_the_element() {
    let one = |bsdf: &str| scene(&rect(bsdf));
    let normal = "<texture name=\"normalmap\" type=\"checkerboard\"/>";
    fails_at(
        &one("<bsdf type=\"normalmap\">\n<bsdf type=\"diffuse\"/>\n</bsdf>"),
        "type=\"normalmap\"",
        &["needs a nested <texture name=\"normalmap\">"],
    );
    fails_at(
        &one(&format!("<bsdf type=\"normalmap\">\n{normal}\n</bsdf>")),
        "type=\"normalmap\"",
        &["needs exactly one nested bsdf"],
    );
    fails_at(
        &one(&format!("<bsdf type=\"normalmap\">\n{normal}\n<float name=\"scale\" value=\"2\"/>\n<bsdf type=\"diffuse\"/>\n</bsdf>")),
        "name=\"scale\"",
        &["unknown parameter \"scale\"", "normalmap"],
    );
    fails_at(
        &one(&format!("<bsdf type=\"normalmap\">\n{normal}\n<texture name=\"bump\" type=\"checkerboard\"/>\n<bsdf type=\"diffuse\"/>\n</bsdf>")),
        "name=\"bump\"",
        &["not allowed inside a normalmap"],
    );
    fails_at(
        &one(&format!("<bsdf type=\"normalmap\">\n{normal}\n<bsdf type=\"twosided\"><bsdf type=\"diffuse\"/></bsdf>\n</bsdf>")),
        "type=\"twosided\"",
        &["put the normalmap inside the twosided"],
    );
    fails_at(
        &one(&format!(
            "<bsdf type=\"normalmap\">\n{normal}\n<bsdf type=\"dielectric\"/>\n</bsdf>"
        )),
        "type=\"dielectric\"",
        &["cannot nest inside a normalmap", "reflects from its front"],
    );
    fails_at(
        &one(&format!("<bsdf type=\"normalmap\">\n{normal}\n<boolean name=\"flip_invalid_normals\" value=\"false\"/>\n<bsdf type=\"diffuse\"/>\n</bsdf>")),
        "type=\"normalmap\"",
        &["flip_invalid_normals = false is not supported"],
    );
    fails_at(
        &one("<bsdf type=\"bumpmap\">\n<bsdf type=\"diffuse\"/>\n</bsdf>"),
        "type=\"bumpmap\"",
        &["needs exactly one nested texture"],
    );
    fails_at(
        &one("<bsdf type=\"bumpmap\">\n<texture type=\"checkerboard\"/>\n<bsdf type=\"diffuse\"/>\n</bsdf>"),
        "type=\"checkerboard\"",
        &["checkerboard has no gradient"],
    );
}
