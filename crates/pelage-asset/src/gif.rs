//! Animated GIF output for previews (`pelage demo`), through the `image` crate's GIF encoder.

/// Encodes RGBA8 frames of `width` x `height` as a looping GIF, `delay_cs` hundredths of a
/// second a frame.
pub fn encode_gif(
    width: u32,
    height: u32,
    frames: &[Vec<u8>],
    delay_cs: u16,
) -> Result<Vec<u8>, image::ImageError> {
    let mut out = Vec::new();
    {
        let mut enc = image::codecs::gif::GifEncoder::new_with_speed(&mut out, 10);
        enc.set_repeat(image::codecs::gif::Repeat::Infinite)?;
        for rgba in frames {
            let Some(buf) = image::RgbaImage::from_raw(width, height, rgba.clone()) else {
                return Err(image::ImageError::Parameter(
                    image::error::ParameterError::from_kind(
                        image::error::ParameterErrorKind::DimensionMismatch,
                    ),
                ));
            };
            let delay = image::Delay::from_numer_denom_ms(delay_cs as u32 * 10, 1);
            enc.encode_frame(image::Frame::from_parts(buf, 0, 0, delay))?;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_round_trip_through_the_decoder() {
        let a = vec![200u8; 8 * 4 * 4];
        let b: Vec<u8> = (0..8 * 4 * 4)
            .map(|i| if i % 4 == 3 { 255 } else { (i * 3) as u8 })
            .collect();
        let bytes = encode_gif(8, 4, &[a, b], 4).unwrap();
        let decoder = image::codecs::gif::GifDecoder::new(std::io::Cursor::new(&bytes)).unwrap();
        let frames = image::AnimationDecoder::into_frames(decoder)
            .collect_frames()
            .unwrap();
        assert_eq!(frames.len(), 2);
        assert_eq!(frames[0].buffer().dimensions(), (8, 4));
        assert!(encode_gif(8, 4, &[vec![0; 3]], 4).is_err());
    }
}
