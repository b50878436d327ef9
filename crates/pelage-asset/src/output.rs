//! Writing files so that nothing is lost: every output goes to a temporary name beside its final
//! path and is renamed into place only once complete, so an interrupted run never leaves a
//! half-written file under the real name.

use std::io::Write;
use std::path::{Path, PathBuf};

/// An output that could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// Creating, writing, syncing or renaming the temporary file failed.
    #[error("{path}: {source}")]
    Io {
        /// The final path.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The PNG encoder refused the image.
    #[error("{path}: PNG encoding failed: {message}")]
    Encode {
        /// The path the PNG was meant for.
        path: PathBuf,
        /// The encoder's message.
        message: String,
    },
    /// The pixel data is not width x height x 4 bytes.
    #[error(
        "{path}: image is {width}x{height} but {actual} bytes were given (expected {expected})"
    )]
    Size {
        /// The path the PNG was meant for.
        path: PathBuf,
        /// The image's width, in pixels.
        width: u32,
        /// The image's height, in pixels.
        height: u32,
        /// Bytes expected: width x height x 4.
        expected: usize,
        /// Bytes given.
        actual: usize,
    },
}

fn temp_name(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}

/// Writes `bytes` to `path` through a temporary file and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let io = |source| OutputError::Io {
        path: path.to_owned(),
        source,
    };
    let tmp = temp_name(path);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io)
}

/// That `rgba` holds `width` x `height` RGBA8 pixels, tightly packed.
fn check_rgba(path: &Path, width: u32, height: u32, rgba: &[u8]) -> Result<(), OutputError> {
    let expected = width as usize * height as usize * 4;
    if rgba.len() != expected {
        return Err(OutputError::Size {
            path: path.to_owned(),
            width,
            height,
            expected,
            actual: rgba.len(),
        });
    }
    Ok(())
}

/// Encodes tightly packed RGBA8 pixels as PNG bytes.
pub fn encode_png_rgba8(
    path: &Path,
    width: u32,
    height: u32,
    rgba: &[u8],
) -> Result<Vec<u8>, OutputError> {
    check_rgba(path, width, height, rgba)?;
    let mut out = Vec::new();
    let encoder = image::codecs::png::PngEncoder::new(&mut out);
    image::ImageEncoder::write_image(
        encoder,
        rgba,
        width,
        height,
        image::ExtendedColorType::Rgba8,
    )
    .map_err(|e| OutputError::Encode {
        path: path.to_owned(),
        message: e.to_string(),
    })?;
    Ok(out)
}

/// Encodes tightly packed RGBA8 pixels as PNG bytes with `text` as tEXt chunks (keyword,
/// Latin-1 text) before the image data: what a frame was drawn with, read back by [`read_png`].
pub fn encode_png_rgba8_with_text(
    path: &Path,
    width: u32,
    height: u32,
    rgba: &[u8],
    text: &[(&str, &str)],
) -> Result<Vec<u8>, OutputError> {
    check_rgba(path, width, height, rgba)?;
    let encode = |e: png::EncodingError| OutputError::Encode {
        path: path.to_owned(),
        message: e.to_string(),
    };
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, width, height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        for (key, value) in text {
            encoder
                .add_text_chunk(key.to_string(), value.to_string())
                .map_err(encode)?;
        }
        let mut writer = encoder.write_header().map_err(encode)?;
        writer.write_image_data(rgba).map_err(encode)?;
        writer.finish().map_err(encode)?;
    }
    Ok(out)
}

/// A PNG read back whole: its size, its tEXt chunks and its pixels (RGBA8).
#[derive(Debug, Clone)]
pub struct PngFile {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// The tEXt chunks before the image data, (keyword, text).
    pub text: Vec<(String, String)>,
    /// The pixels, tightly packed RGBA8.
    pub rgba: Vec<u8>,
}

/// An 8-bit sRGB channel value in linear light, 0..=1.
pub fn srgb8_to_linear(c: u8) -> f32 {
    let c = f32::from(c) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Decodes the whole of the PNG at `path` (every row: a damaged file is an error, not a
/// partial image), 8-bit RGBA or RGB. For checking frames already written before drawing them
/// again; at most `max_pixels` pixels are decoded.
pub fn read_png(path: &Path, max_pixels: u64) -> Result<PngFile, String> {
    let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
    decode_png(&bytes, max_pixels)
}

/// [`read_png`] of bytes. Never panics; refuses an image of more than `max_pixels` pixels
/// before allocating for it.
pub fn decode_png(bytes: &[u8], max_pixels: u64) -> Result<PngFile, String> {
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::EXPAND);
    let mut reader = decoder.read_info().map_err(|e| e.to_string())?;
    let info = reader.info();
    let (width, height) = (info.width, info.height);
    if u64::from(width) * u64::from(height) > max_pixels {
        return Err(format!("{width}x{height} is larger than expected"));
    }
    let text = (info.uncompressed_latin1_text.iter())
        .map(|t| (t.keyword.clone(), t.text.clone()))
        .collect();
    let mut buf = vec![0; reader.output_buffer_size().ok_or("too large")?];
    let frame = reader.next_frame(&mut buf).map_err(|e| e.to_string())?;
    let rgba = match (frame.color_type, frame.bit_depth) {
        (png::ColorType::Rgba, png::BitDepth::Eight) => buf[..frame.buffer_size()].to_vec(),
        (png::ColorType::Rgb, png::BitDepth::Eight) => (buf[..frame.buffer_size()])
            .chunks_exact(3)
            .flat_map(|p| [p[0], p[1], p[2], 255])
            .collect(),
        (c, d) => return Err(format!("{c:?} at {d:?} bits, not 8-bit RGB(A)")),
    };
    Ok(PngFile {
        width,
        height,
        text,
        rgba,
    })
}

/// Writes RGBA8 pixels to `path` as a PNG, atomically.
pub fn write_png_rgba8(
    path: &Path,
    width: u32,
    height: u32,
    rgba: &[u8],
) -> Result<(), OutputError> {
    let bytes = encode_png_rgba8(path, width, height, rgba)?;
    write_atomic(path, &bytes)
}

/// Halves an sRGB RGBA8 image (`width` x `height`, both even) by averaging each 2x2 block in
/// linear light (the `image` crate's filters average the encoded values, which darkens edges
/// between light and dark): the last step of a supersampled render.
pub fn downsample_2x_srgb(rgba: &[u8], width: u32, height: u32) -> Vec<u8> {
    let to_linear: Vec<f32> = (0..256)
        .map(|i| {
            let c = i as f32 / 255.0;
            if c <= 0.04045 {
                c / 12.92
            } else {
                ((c + 0.055) / 1.055).powf(2.4)
            }
        })
        .collect();
    let to_srgb = |l: f32| {
        let c = if l <= 0.003_130_8 {
            l * 12.92
        } else {
            1.055 * l.powf(1.0 / 2.4) - 0.055
        };
        (c.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
    };
    let (w, h) = (width as usize, height as usize);
    let (nw, nh) = (w / 2, h / 2);
    let mut out = vec![0u8; nw * nh * 4];
    for y in 0..nh {
        for x in 0..nw {
            let mut sum = [0f32; 4];
            for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                let p = &rgba[((2 * y + dy) * w + 2 * x + dx) * 4..][..4];
                for c in 0..3 {
                    sum[c] += to_linear[p[c] as usize];
                }
                sum[3] += p[3] as f32;
            }
            let o = &mut out[(y * nw + x) * 4..][..4];
            for c in 0..3 {
                o[c] = to_srgb(sum[c] * 0.25);
            }
            o[3] = (sum[3] * 0.25 + 0.5) as u8;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn downsampling_averages_in_linear_light() {
        // Black and white average to linear 0.5, which is sRGB 188, not 128.
        let img = [0u8, 0, 0, 255, 255, 255, 255, 255].repeat(2);
        let out = super::downsample_2x_srgb(&img, 2, 2);
        assert_eq!(out, vec![188, 188, 188, 255]);
        let grey = [77u8, 77, 77, 255].repeat(4);
        assert_eq!(
            super::downsample_2x_srgb(&grey, 2, 2),
            vec![77, 77, 77, 255]
        );
    }

    use super::*;

    #[test]
    fn png_round_trips_and_leaves_no_temp_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.png");
        let px: Vec<u8> = (0..4 * 3 * 2).map(|i| i as u8 * 7).collect();
        write_png_rgba8(&path, 3, 2, &px).unwrap();
        let img = image::open(&path).unwrap().to_rgba8();
        assert_eq!(img.dimensions(), (3, 2));
        assert_eq!(img.into_raw(), px);
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }

    #[test]
    fn wrong_size_is_an_error_naming_the_file() {
        let e = write_png_rgba8(Path::new("x.png"), 2, 2, &[0; 3]).unwrap_err();
        assert!(e.to_string().contains("x.png"), "{e}");
    }

    #[test]
    fn unwritable_path_is_an_error_naming_the_file() {
        let e = write_atomic(Path::new("/nonexistent-dir/y.bin"), b"1").unwrap_err();
        assert!(e.to_string().contains("y.bin"), "{e}");
    }
}
