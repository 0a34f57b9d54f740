//! The indices of refraction a scene may name for `int_ior` and `ext_ior`:
//! Mitsuba 3's table (`include/mitsuba/render/ior.h`; from Hecht, Optics,
//! 4th ed., measured at 0–20 °C and about 589 nm).

/// (name, η) pairs, as Mitsuba lists them.
pub const NAMED_IORS: [(&str, f64); 23] = [
    ("vacuum", 1.0),
    ("helium", 1.000036),
    ("hydrogen", 1.000132),
    ("air", 1.000277),
    ("carbon dioxide", 1.00045),
    ("water", 1.3330),
    ("acetone", 1.36),
    ("ethanol", 1.361),
    ("carbon tetrachloride", 1.461),
    ("glycerol", 1.4729),
    ("benzene", 1.501),
    ("silicone oil", 1.52045),
    ("bromine", 1.661),
    ("water ice", 1.31),
    ("fused quartz", 1.458),
    ("pyrex", 1.470),
    ("acrylic glass", 1.49),
    ("polypropylene", 1.49),
    ("bk7", 1.5046),
    ("sodium chloride", 1.544),
    ("amber", 1.55),
    ("pet", 1.5750),
    ("diamond", 2.419),
];

/// The IOR of a named material (case-insensitive), or an error listing the
/// names.
pub fn named_ior(name: &str) -> Result<f64, String> {
    let lower = name.to_lowercase();
    NAMED_IORS
        .iter()
        .find(|(n, _)| *n == lower)
        .map(|&(_, v)| v)
        .ok_or_else(|| {
            let names: Vec<&str> = NAMED_IORS.iter().map(|(n, _)| *n).collect();
            format!(
                "unknown IOR \"{name}\"; expected a number or one of {}",
                names.join(", ")
            )
        })
}
