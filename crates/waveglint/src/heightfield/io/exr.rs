//! OpenEXR heightfields: one half or float channel (or the R of RGB(A)),
//! heights in µm, and the texel size as the attribute `waveglint.texel_um`
//! (docs/architecture.md, "Heightfield files").

use std::io::{Cursor, Seek, SeekFrom};
use std::path::Path;

use super::{check_size, open, Raster};
use crate::error::Result;

/// Name of the EXR attribute (f32) holding the texel size in µm.
const TEXEL_ATTRIBUTE: &str = "waveglint.texel_um";

/// Heights as an OpenEXR file in memory: f32, uncompressed, since ZIP saved
/// under 2% on rough heights and tripled the time to read them (a 1024²
/// surface: 7 ms against 20 ms).
pub(super) fn encode(
    path: &Path,
    width: usize,
    height: usize,
    texel: f64,
    data: &[f32],
) -> Result<Vec<u8>> {
    use crate::error::Error; // not exr's, from the glob below
    use exr::prelude::*;
    let pixels = SpecificChannels::build()
        .with_channel("Y")
        .with_pixel_fn(|p: Vec2<usize>| (data[p.y() * width + p.x()],));
    let mut attributes = LayerAttributes::default();
    attributes.other.insert(
        Text::from(TEXEL_ATTRIBUTE),
        AttributeValue::F32(texel as f32),
    );
    let layer = Layer::new((width, height), attributes, Encoding::UNCOMPRESSED, pixels);
    let mut out = Cursor::new(Vec::new());
    Image::from_layer(layer)
        .write()
        .to_buffered(&mut out)
        .map_err(|e| Error::format(path, format!("cannot encode OpenEXR: {e}")))?;
    Ok(out.into_inner())
}

/// Reads one channel of the first layer of an EXR: the only channel, or R.
pub(super) fn read(path: &Path) -> Result<Raster> {
    use crate::error::Error; // not exr's, from the glob below
    use exr::meta::attribute::{AttributeValue, SampleType, Text};
    use exr::prelude::*;

    let bad = |what: String| Error::format(path, what);
    let unreadable = |e: exr::error::Error| {
        bad(format!(
            "not a readable OpenEXR file ({e}); expected a single-channel or RGB(A) image"
        ))
    };

    // Choose the channel from the header alone, then read only that one.
    let mut reader = open(path)?;
    let meta = exr::meta::MetaData::read_from_buffered(&mut reader, false).map_err(unreadable)?;
    let header = meta
        .headers
        .first()
        .ok_or_else(|| bad("OpenEXR file has no layers".into()))?;
    if header.deep {
        return Err(bad(
            "holds deep data; expected a flat single-channel or RGB(A) image".into(),
        ));
    }
    let channels = &header.channels.list;
    let channel = match channels.iter().find(|c| c.name.eq("R")) {
        _ if channels.len() == 1 => &channels[0],
        Some(r) => r,
        None => {
            let names: Vec<String> = channels.iter().map(|c| c.name.to_string()).collect();
            return Err(bad(format!(
                "has channels {}; expected a single channel or an R channel",
                names.join(", ")
            )));
        }
    };
    if channel.sample_type == SampleType::U32 {
        return Err(bad(format!(
            "channel '{}' holds 32-bit integers; expected half or float heights",
            channel.name
        )));
    }
    let (width, height) = (header.layer_size.width(), header.layer_size.height());
    check_size(path, width, height)?;

    let attribute = header
        .own_attributes
        .other
        .get(&Text::from(TEXEL_ATTRIBUTE))
        .or_else(|| {
            header
                .shared_attributes
                .other
                .get(&Text::from(TEXEL_ATTRIBUTE))
        });
    let texel = match attribute {
        None => None,
        // Via the shortest decimal, so that 0.1 written as f32 reads as 0.1.
        Some(&AttributeValue::F32(v)) => Some(v.to_string().parse::<f64>().unwrap_or(f64::NAN)),
        Some(&AttributeValue::F64(v)) => Some(v),
        Some(_) => {
            return Err(bad(format!(
                "attribute {TEXEL_ATTRIBUTE} is not a float; expected the texel size in µm"
            )))
        }
    };
    if let Some(t) = texel {
        if !(t.is_finite() && t > 0.0) {
            return Err(bad(format!(
                "attribute {TEXEL_ATTRIBUTE} is {t}; expected a positive texel size in µm"
            )));
        }
    }

    reader
        .seek(SeekFrom::Start(0))
        .map_err(|e| Error::io(path, e))?;
    let name = channel.name.clone();
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .specific_channels()
        .required(name)
        .collect_pixels(
            |size: Vec2<usize>, _| (size.width(), vec![0.0f32; size.area()]),
            |(w, data): &mut (usize, Vec<f32>), p: Vec2<usize>, (v,): (f32,)| {
                data[p.y() * *w + p.x()] = v;
            },
        )
        .first_valid_layer()
        .all_attributes()
        .from_buffered(reader)
        .map_err(unreadable)?;
    let layer = image.layer_data;
    let (w, data) = layer.channel_data.pixels;
    Ok(Raster {
        width: w,
        height: layer.size.height(),
        data,
        texel,
    })
}

#[cfg(test)]
mod tests {
    use super::super::tests::{sample, tmp, write_exr_channels};
    use crate::Heightfield;

    #[test]
    fn exr_float_round_trip_keeps_heights_and_texel() {
        let dir = tempfile::tempdir().unwrap();
        let path = tmp(&dir, "h.exr");
        let hf = sample().with_texel(0.1).unwrap();
        hf.save(&path).unwrap();
        let back = Heightfield::load(&path, None, 1.0).unwrap();
        assert_eq!(back, hf, "texel {}", back.texel());
        assert_eq!(back.texel(), 0.1);
        // An explicit texel wins over the attribute; the scale multiplies.
        let scaled = Heightfield::load(&path, Some(2.0), 3.0).unwrap();
        assert_eq!(scaled.texel(), 2.0);
        assert!((scaled.at(4, 5) - 3.0 * hf.at(4, 5)).abs() < 1e-6);
    }

    #[test]
    fn exr_half_channel_of_any_name_is_read() {
        use exr::prelude::*;
        let dir = tempfile::tempdir().unwrap();
        let path = tmp(&dir, "half.exr");
        let hf = sample();
        let halves: Vec<f16> = hf.data().iter().map(|&v| f16::from_f32(v)).collect();
        write_exr_channels(
            &path,
            vec![AnyChannel::new("height", FlatSamples::F16(halves.clone()))],
            (37, 23),
        );
        let back = Heightfield::load(&path, None, 1.0).unwrap();
        assert_eq!((back.width(), back.height(), back.texel()), (37, 23, 1.0));
        for (b, h) in back.data().iter().zip(&halves) {
            assert_eq!(*b, h.to_f32());
        }
    }

    #[test]
    fn exr_rgba_reads_the_red_channel() {
        let dir = tempfile::tempdir().unwrap();
        let path = tmp(&dir, "rgba.exr");
        let hf = sample();
        exr::prelude::write_rgba_file(&path, 37, 23, |x, y| {
            (hf.at(y as isize, x as isize), 7.0f32, -7.0f32, 1.0f32)
        })
        .unwrap();
        let back = Heightfield::load(&path, Some(0.5), 1.0).unwrap();
        assert_eq!(back, hf);
    }

    #[test]
    fn exr_with_two_unnamed_channels_is_rejected() {
        use exr::prelude::*;
        let dir = tempfile::tempdir().unwrap();
        let path = tmp(&dir, "two.exr");
        let v = vec![0.0f32; 6];
        write_exr_channels(
            &path,
            vec![
                AnyChannel::new("U", FlatSamples::F32(v.clone())),
                AnyChannel::new("V", FlatSamples::F32(v)),
            ],
            (3, 2),
        );
        let e = Heightfield::load(&path, None, 1.0).unwrap_err();
        assert!(matches!(e, crate::Error::Format { .. }), "{e}");
        assert!(e.to_string().contains("U, V"), "{e}");
    }
}
