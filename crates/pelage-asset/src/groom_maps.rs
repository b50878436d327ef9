//! Groom maps ([`pelage_core::groom::GroomMap`]) from and to PNG files.
//!
//! A map is read from a PNG of any size up to [`MAX_MAP_SIZE`] a side, 8 or 16 bits a channel,
//! gray, gray-alpha, RGB or RGBA (palette images are expanded to RGB(A) by the decoder), and
//! becomes RGBA8 (16-bit channels rounded to 8 bits, gray copied to r, g and b, a missing alpha
//! 255). What each kind needs of the file:
//!
//! | map | reads | refuses |
//! |---|---|---|
//! | `length`, `density`, `clump` | r (gray is fine) | nothing |
//! | `direction` | r and g (a flow map) | gray and gray-alpha: no red and green channels |
//! | `color` | r, g and b | gray and gray-alpha |
//!
//! A file that is not a PNG or does not decode is refused naming it; so is one over
//! [`MAX_MAP_SIZE`] a side (checked from the header, before anything is decoded). Maps are
//! written as RGBA8 PNG, atomically, so that a map read back is the same bytes.

use std::io::Cursor;
use std::path::{Path, PathBuf};

use image::{ColorType, ImageDecoder};
use pelage_core::groom::{GroomMap, MAX_MAP_SIZE, MapKind};

use crate::output::{OutputError, encode_png_rgba8, write_atomic};

/// What is wrong with a map's image.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MapProblem {
    /// The bytes are not a PNG (no PNG signature).
    #[error("not a PNG image")]
    NotPng,
    /// The PNG is broken (its header or data do not decode).
    #[error("the PNG does not decode: {0}")]
    Decode(String),
    /// Wider or taller than [`MAX_MAP_SIZE`], or empty.
    #[error("{width}x{height} is out of range 1..={MAX_MAP_SIZE} a side")]
    Size {
        /// Its width.
        width: u32,
        /// Its height.
        height: u32,
    },
    /// The image lacks the channels the map needs.
    #[error(
        "the {map} map needs {need}, but the image has {channels} channel{} ({layout})",
        if *channels == 1 { "" } else { "s" }
    )]
    Channels {
        /// Which map.
        map: &'static str,
        /// What it needs, in words.
        need: &'static str,
        /// Channels the image has.
        channels: u8,
        /// The image's layout, in words (`gray`, `gray-alpha`).
        layout: &'static str,
    },
}

/// A map file that could not be read or written: the file, which map, and what is wrong.
#[derive(Debug, thiserror::Error)]
pub enum MapFileError {
    /// The file could not be read.
    #[error("{}: cannot read the {map} map", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Which map.
        map: &'static str,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The file was read but is not a map of that kind.
    #[error("{}: {map} map: {problem}", path.display())]
    Image {
        /// The file.
        path: PathBuf,
        /// Which map.
        map: &'static str,
        /// What is wrong.
        problem: MapProblem,
    },
    /// The map could not be written.
    #[error(transparent)]
    Write(#[from] OutputError),
}

fn layout(color: ColorType) -> (u8, &'static str) {
    let name = match color {
        ColorType::L8 | ColorType::L16 => "gray",
        ColorType::La8 | ColorType::La16 => "gray-alpha",
        ColorType::Rgb8 | ColorType::Rgb16 | ColorType::Rgb32F => "RGB",
        _ => "RGBA",
    };
    (color.channel_count(), name)
}

/// Decodes PNG `bytes` as the map of `kind` (see the module's table).
pub fn decode_map(bytes: &[u8], kind: MapKind) -> Result<GroomMap, MapProblem> {
    const SIGNATURE: &[u8] = b"\x89PNG\r\n\x1a\n";
    if !bytes.starts_with(SIGNATURE) {
        return Err(MapProblem::NotPng);
    }
    let decode = |e: image::ImageError| MapProblem::Decode(e.to_string());
    let decoder = image::codecs::png::PngDecoder::new(Cursor::new(bytes)).map_err(decode)?;
    let (width, height) = decoder.dimensions();
    if width == 0 || height == 0 || width > MAX_MAP_SIZE || height > MAX_MAP_SIZE {
        return Err(MapProblem::Size { width, height });
    }
    let (channels, name) = layout(decoder.color_type());
    let need = match kind {
        MapKind::Direction => Some("red and green channels (RG in an RGB or RGBA image)"),
        MapKind::Color => Some("red, green and blue channels (an RGB or RGBA image)"),
        _ => None,
    };
    if let Some(need) = need
        && name.starts_with("gray")
    {
        return Err(MapProblem::Channels {
            map: kind.name(),
            need,
            channels,
            layout: name,
        });
    }
    let image = image::DynamicImage::from_decoder(decoder).map_err(decode)?;
    let texels = image.to_rgba8().into_raw();
    Ok(GroomMap {
        width,
        height,
        texels,
    })
}

/// Reads the PNG at `path` as the map of `kind`.
pub fn read_map(path: &Path, kind: MapKind) -> Result<GroomMap, MapFileError> {
    let bytes = std::fs::read(path).map_err(|source| MapFileError::Read {
        path: path.to_owned(),
        map: kind.name(),
        source,
    })?;
    decode_map(&bytes, kind).map_err(|problem| MapFileError::Image {
        path: path.to_owned(),
        map: kind.name(),
        problem,
    })
}

/// The map as RGBA8 PNG bytes; `path` names it in errors.
pub fn encode_map(path: &Path, map: &GroomMap) -> Result<Vec<u8>, OutputError> {
    encode_png_rgba8(path, map.width, map.height, &map.texels)
}

/// Writes the map to `path` as an RGBA8 PNG, atomically.
pub fn write_map(path: &Path, map: &GroomMap) -> Result<(), MapFileError> {
    let bytes = encode_map(path, map)?;
    write_atomic(path, &bytes)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::ImageEncoder;

    fn png(width: u32, height: u32, color: image::ExtendedColorType, data: &[u8]) -> Vec<u8> {
        let mut out = Vec::new();
        image::codecs::png::PngEncoder::new(&mut out)
            .write_image(data, width, height, color)
            .unwrap();
        out
    }

    #[test]
    fn gray_8_and_16_bit_become_r() {
        let g8 = png(3, 1, image::ExtendedColorType::L8, &[0, 100, 255]);
        let m = decode_map(&g8, MapKind::Density).unwrap();
        assert_eq!((m.width, m.height), (3, 1));
        assert_eq!(
            m.texels,
            [0, 0, 0, 255, 100, 100, 100, 255, 255, 255, 255, 255]
        );
        // 16-bit big-endian samples: 0x8080 is 128 in 8 bits, 0xffff 255.
        let g16 = png(
            2,
            1,
            image::ExtendedColorType::L16,
            &[0x80, 0x80, 0xff, 0xff],
        );
        let m = decode_map(&g16, MapKind::Length).unwrap();
        assert_eq!(m.texels, [128, 128, 128, 255, 255, 255, 255, 255]);
        let la = png(1, 1, image::ExtendedColorType::La8, &[40, 7]);
        assert_eq!(
            decode_map(&la, MapKind::Clump).unwrap().texels,
            [40, 40, 40, 7]
        );
    }

    #[test]
    fn rgb_and_rgba_keep_their_channels() {
        let rgb = png(1, 2, image::ExtendedColorType::Rgb8, &[1, 2, 3, 4, 5, 6]);
        let m = decode_map(&rgb, MapKind::Direction).unwrap();
        assert_eq!(m.texels, [1, 2, 3, 255, 4, 5, 6, 255]);
        let rgba = png(1, 1, image::ExtendedColorType::Rgba8, &[9, 8, 7, 6]);
        assert_eq!(
            decode_map(&rgba, MapKind::Color).unwrap().texels,
            [9, 8, 7, 6]
        );
        let rgb16 = png(
            1,
            1,
            image::ExtendedColorType::Rgb16,
            &[0xff, 0xff, 0, 0, 0x80, 0x80],
        );
        assert_eq!(
            decode_map(&rgb16, MapKind::Direction).unwrap().texels,
            [255, 0, 128, 255]
        );
    }

    #[test]
    fn direction_and_color_refuse_gray() {
        let g = png(2, 2, image::ExtendedColorType::L8, &[0; 4]);
        for kind in [MapKind::Direction, MapKind::Color] {
            let e = decode_map(&g, kind).unwrap_err();
            assert!(matches!(e, MapProblem::Channels { channels: 1, .. }), "{e}");
            assert!(e.to_string().contains(kind.name()), "{e}");
            assert!(e.to_string().contains("1 channel (gray)"), "{e}");
        }
        let la = png(1, 1, image::ExtendedColorType::La8, &[0, 0]);
        let e = decode_map(&la, MapKind::Direction).unwrap_err();
        assert!(e.to_string().contains("2 channels (gray-alpha)"), "{e}");
    }

    #[test]
    fn broken_and_foreign_files_are_refused() {
        assert_eq!(
            decode_map(b"hello, not an image", MapKind::Density),
            Err(MapProblem::NotPng)
        );
        let mut good = png(4, 4, image::ExtendedColorType::Rgba8, &[7; 64]);
        good.truncate(good.len() - 20);
        assert!(matches!(
            decode_map(&good, MapKind::Density),
            Err(MapProblem::Decode(_))
        ));
        assert!(matches!(
            decode_map(b"\x89PNG\r\n\x1a\nxx", MapKind::Density),
            Err(MapProblem::Decode(_))
        ));
    }

    #[test]
    fn a_map_over_the_limit_is_refused_from_its_header() {
        // A valid header claiming 5000x1: refused before the (missing) data is decoded.
        let mut bytes = png(1, 1, image::ExtendedColorType::L8, &[0]);
        bytes[16..20].copy_from_slice(&(MAX_MAP_SIZE + 1).to_be_bytes());
        // The IHDR CRC now mismatches: the png crate may check it; fix it to be sure the size
        // check, not the CRC, refuses it.
        let crc = crc32(&bytes[12..29]);
        bytes[29..33].copy_from_slice(&crc.to_be_bytes());
        assert_eq!(
            decode_map(&bytes, MapKind::Length),
            Err(MapProblem::Size {
                width: MAX_MAP_SIZE + 1,
                height: 1
            })
        );
    }

    fn crc32(data: &[u8]) -> u32 {
        let mut crc = 0xffff_ffffu32;
        for &b in data {
            crc ^= b as u32;
            for _ in 0..8 {
                crc = if crc & 1 != 0 {
                    (crc >> 1) ^ 0xedb8_8320
                } else {
                    crc >> 1
                };
            }
        }
        !crc
    }

    #[test]
    fn files_round_trip_and_errors_name_the_file_and_map() {
        let dir = tempfile::tempdir().unwrap();
        let m = GroomMap {
            width: 3,
            height: 2,
            texels: (0..24).map(|i| (i * 11) as u8).collect(),
        };
        let path = dir.path().join("clump.png");
        write_map(&path, &m).unwrap();
        assert_eq!(read_map(&path, MapKind::Clump).unwrap(), m);
        let text = dir.path().join("notes.png");
        std::fs::write(&text, "just text").unwrap();
        let e = read_map(&text, MapKind::Density).unwrap_err().to_string();
        assert!(
            e.contains("notes.png") && e.contains("density") && e.contains("not a PNG"),
            "{e}"
        );
        let e = read_map(&dir.path().join("missing.png"), MapKind::Length)
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing.png") && e.contains("length"), "{e}");
    }
}
