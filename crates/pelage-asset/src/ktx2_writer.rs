//! A small KTX 2.0 writer for uncompressed RGBA8 textures: 2D or 2D-array, with any number of
//! mip levels, no supercompression. It is what the fur bake needs (one array layer per fur
//! slice, a full box-filtered mip chain) and nothing more.
//!
//! The crate `ktx2_writer` 0.3 was considered: it writes only BC6H cubemaps with zstd, so this
//! follows the KTX 2.0 specification (Khronos, ktxspec.v2) directly:
//! - §3.1 identifier, §3.2 header (vkFormat 37 = VK_FORMAT_R8G8B8A8_UNORM, typeSize 1,
//!   pixelDepth 0, layerCount = layers, faceCount 1, levelCount, supercompressionScheme 0) and
//!   the index of the DFD / key-value / supercompression-global-data sections;
//! - §3.9 the level index, level 0 (the largest) first;
//! - §3.10 a Data Format Descriptor with one Khronos basic descriptor block (KDFS 1.3 §5):
//!   RGBSDA colour model, BT.709 primaries, linear transfer (the RGB holds tangents, not colour),
//!   straight alpha, four 8-bit samples R, G, B, A;
//! - §3.11 key/value data holding `KTXwriter`;
//! - §3.15 mip level data laid out from the smallest level to the largest ("levelImages" are
//!   stored in order of increasing size), each level holding its layers in order, each level
//!   aligned to lcm(texel block size, 4) = 4 bytes.
//!
//! The tests read files back with the independent `ktx2` crate.

/// VK_FORMAT_R8G8B8A8_UNORM.
pub const VK_FORMAT_R8G8B8A8_UNORM: u32 = 37;

/// §3.1 file identifier: «KTX 20»\r\n\x1A\n.
pub const IDENTIFIER: [u8; 12] = [
    0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32, 0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A,
];

const HEADER_LEN: usize = 80;
const LEVEL_INDEX_ENTRY_LEN: usize = 24;

/// A texture that cannot be written as described.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Ktx2Error {
    /// The width, height or layer count is 0.
    #[error(
        "texture size {width}x{height} with {layers} layers: every dimension must be at least 1"
    )]
    Empty {
        /// Level 0's width, in texels.
        width: u32,
        /// Level 0's height, in texels.
        height: u32,
        /// Array layers.
        layers: u32,
    },
    /// No mip levels, or more than the full chain down to 1x1.
    #[error("{levels} mip levels given; a {width}x{height} texture has between 1 and {max}")]
    LevelCount {
        /// Levels given.
        levels: usize,
        /// Level 0's width, in texels.
        width: u32,
        /// Level 0's height, in texels.
        height: u32,
        /// Levels in the full chain: 1 + floor(log2(max(width, height))).
        max: u32,
    },
    /// A level's data is not width x height x layers x 4 bytes.
    #[error(
        "mip level {level} ({width}x{height}, {layers} layers) needs {expected} bytes but has {actual}"
    )]
    LevelSize {
        /// The mip level, 0 the largest.
        level: usize,
        /// That level's width, in texels.
        width: u32,
        /// That level's height, in texels.
        height: u32,
        /// Array layers.
        layers: u32,
        /// Bytes the level should have.
        expected: usize,
        /// Bytes given.
        actual: usize,
    },
    /// An offset in the file would not fit the 32 bits the KTX2 header gives it.
    #[error("texture too large for a KTX2 file's 32-bit section offsets")]
    TooLarge,
}

/// Width or height of mip `level` of a dimension `base` (§4.1: floor, never below 1).
pub fn mip_dim(base: u32, level: usize) -> u32 {
    (base >> level.min(31)).max(1)
}

fn push_u32(out: &mut Vec<u8>, v: u32) {
    out.extend_from_slice(&v.to_le_bytes());
}

fn push_u64(out: &mut Vec<u8>, v: u64) {
    out.extend_from_slice(&v.to_le_bytes());
}

/// The DFD (§3.10): its total size, then one basic descriptor block for RGBA8 UNORM.
fn rgba8_dfd() -> Vec<u8> {
    const SAMPLES: u32 = 4;
    let block_size = 24 + 16 * SAMPLES;
    let mut d = Vec::new();
    push_u32(&mut d, 4 + block_size); // dfdTotalSize, itself included
    push_u32(&mut d, 0); // vendorId 0 (Khronos) | descriptorType 0 (basic) << 17
    push_u32(&mut d, 2 | (block_size << 16)); // versionNumber 2 (KDFS 1.3) | descriptorBlockSize
    // colorModel 1 (RGBSDA) | colorPrimaries 1 (BT709) | transferFunction 1 (linear) | flags 0.
    push_u32(&mut d, 1 | (1 << 8) | (1 << 16));
    push_u32(&mut d, 0); // texelBlockDimension0..3, each stored minus one: 1x1x1x1
    push_u32(&mut d, 4); // bytesPlane0 = 4 bytes per texel, planes 1..3 = 0
    push_u32(&mut d, 0); // bytesPlane4..7
    // Samples R, G, B, A: channel ids 0, 1, 2 and 15 (alpha), 8 bits each at bit 0, 8, 16, 24.
    for (i, channel) in [0u32, 1, 2, 15].into_iter().enumerate() {
        let bit_offset = 8 * i as u32;
        let bit_length_minus_one = 7;
        push_u32(
            &mut d,
            bit_offset | (bit_length_minus_one << 16) | (channel << 24),
        ); // no qualifiers
        push_u32(&mut d, 0); // samplePosition0..3
        push_u32(&mut d, 0); // sampleLower
        push_u32(&mut d, 255); // sampleUpper
    }
    d
}

/// Key/value data (§3.11): one `KTXwriter` entry, padded to a multiple of 4.
fn key_value_data() -> Vec<u8> {
    let mut entry = b"KTXwriter\0".to_vec();
    entry.extend_from_slice(concat!("pelage ", env!("CARGO_PKG_VERSION"), "\0").as_bytes());
    let mut kvd = Vec::new();
    push_u32(&mut kvd, entry.len() as u32);
    kvd.extend_from_slice(&entry);
    while !kvd.len().is_multiple_of(4) {
        kvd.push(0);
    }
    kvd
}

/// Encodes an RGBA8 2D array texture of `layers` layers (layers = 1 writes a plain,
/// non-array 2D texture). `levels[l]` is mip level l (level 0 the largest): the layers of that
/// level one after another, each `mip_dim(width, l) x mip_dim(height, l)` texels in rows.
pub fn encode_rgba8(
    width: u32,
    height: u32,
    layers: u32,
    levels: &[Vec<u8>],
) -> Result<Vec<u8>, Ktx2Error> {
    if width == 0 || height == 0 || layers == 0 {
        return Err(Ktx2Error::Empty {
            width,
            height,
            layers,
        });
    }
    let max = 32 - width.max(height).leading_zeros();
    if levels.is_empty() || levels.len() > max as usize {
        return Err(Ktx2Error::LevelCount {
            levels: levels.len(),
            width,
            height,
            max,
        });
    }
    for (l, data) in levels.iter().enumerate() {
        let (w, h) = (mip_dim(width, l), mip_dim(height, l));
        let expected = w as usize * h as usize * 4 * layers as usize;
        if data.len() != expected {
            return Err(Ktx2Error::LevelSize {
                level: l,
                width: w,
                height: h,
                layers,
                expected,
                actual: data.len(),
            });
        }
    }

    let dfd = rgba8_dfd();
    let kvd = key_value_data();
    let level_index_len = LEVEL_INDEX_ENTRY_LEN * levels.len();
    let dfd_offset = HEADER_LEN + level_index_len;
    let kvd_offset = dfd_offset + dfd.len();
    // Level data starts 4-aligned after the key/value data (the required mip padding for a
    // 4-byte texel block); there is no supercompression global data.
    let data_start = (kvd_offset + kvd.len()).next_multiple_of(4);
    if u32::try_from(data_start).is_err() {
        return Err(Ktx2Error::TooLarge);
    }

    // Smallest level first in the file: offsets are assigned from the last level backwards.
    let mut offsets = vec![0u64; levels.len()];
    let mut at = data_start as u64;
    for l in (0..levels.len()).rev() {
        at = at.next_multiple_of(4);
        offsets[l] = at;
        at += levels[l].len() as u64;
    }

    let mut out = Vec::with_capacity(at as usize);
    out.extend_from_slice(&IDENTIFIER);
    push_u32(&mut out, VK_FORMAT_R8G8B8A8_UNORM);
    push_u32(&mut out, 1); // typeSize: bytes per component
    push_u32(&mut out, width);
    push_u32(&mut out, height);
    push_u32(&mut out, 0); // pixelDepth: not a 3D texture
    push_u32(&mut out, if layers > 1 { layers } else { 0 }); // layerCount 0 = not an array
    push_u32(&mut out, 1); // faceCount
    push_u32(&mut out, levels.len() as u32);
    push_u32(&mut out, 0); // supercompressionScheme: none
    push_u32(&mut out, dfd_offset as u32);
    push_u32(&mut out, dfd.len() as u32);
    push_u32(&mut out, kvd_offset as u32);
    push_u32(&mut out, kvd.len() as u32);
    push_u64(&mut out, 0); // sgdByteOffset
    push_u64(&mut out, 0); // sgdByteLength
    for (l, data) in levels.iter().enumerate() {
        push_u64(&mut out, offsets[l]);
        push_u64(&mut out, data.len() as u64);
        push_u64(&mut out, data.len() as u64); // uncompressedByteLength
    }
    out.extend_from_slice(&dfd);
    out.extend_from_slice(&kvd);
    for l in (0..levels.len()).rev() {
        out.resize(offsets[l] as usize, 0);
        out.extend_from_slice(&levels[l]);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A recognisable pattern: every byte says which level, layer, texel and channel it is.
    fn pattern(width: u32, height: u32, layers: u32, levels: usize) -> Vec<Vec<u8>> {
        (0..levels)
            .map(|l| {
                let n =
                    mip_dim(width, l) as usize * mip_dim(height, l) as usize * 4 * layers as usize;
                (0..n).map(|i| (i * 7 + l * 31 + i / 13) as u8).collect()
            })
            .collect()
    }

    #[test]
    fn array_with_full_mip_chain_reads_back_with_the_ktx2_crate() {
        let (w, h, layers) = (16u32, 8u32, 3u32);
        let levels = pattern(w, h, layers, 5);
        let bytes = encode_rgba8(w, h, layers, &levels).unwrap();
        let reader = ktx2::Reader::new(&bytes[..]).expect("ktx2 crate rejects the file");
        let hd = reader.header();
        assert_eq!(hd.format, Some(ktx2::Format::R8G8B8A8_UNORM));
        assert_eq!(
            (
                hd.type_size,
                hd.pixel_width,
                hd.pixel_height,
                hd.pixel_depth
            ),
            (1, w, h, 0)
        );
        assert_eq!(
            (hd.layer_count, hd.face_count, hd.level_count),
            (layers, 1, 5)
        );
        assert_eq!(hd.supercompression_scheme, None);
        let dfd = reader.basic_dfd().expect("basic DFD block");
        assert_eq!(dfd.color_model, Some(ktx2::ColorModel::RGBSDA));
        assert_eq!(dfd.transfer_function, Some(ktx2::TransferFunction::Linear));
        assert_eq!(dfd.bytes_planes[0], 4);
        assert_eq!(dfd.sample_information.len(), 4);
        assert_eq!(
            reader.writer(),
            Some(concat!("pelage ", env!("CARGO_PKG_VERSION"), "\0"))
        );
        let read: Vec<_> = reader.levels().collect();
        assert_eq!(read.len(), 5);
        for (l, level) in read.iter().enumerate() {
            assert_eq!(level.uncompressed_byte_length as usize, levels[l].len());
            let layer_len = levels[l].len() / layers as usize;
            for layer in 0..layers as usize {
                let r = layer * layer_len..(layer + 1) * layer_len;
                assert!(
                    level.data[r.clone()] == levels[l][r],
                    "level {l} layer {layer} differs"
                );
            }
        }
    }

    #[test]
    fn level_data_runs_from_the_smallest_mip_to_the_largest() {
        let levels = pattern(8, 8, 2, 4);
        let bytes = encode_rgba8(8, 8, 2, &levels).unwrap();
        let offset = |l: usize| u64::from_le_bytes(bytes[80 + 24 * l..][..8].try_into().unwrap());
        assert!(offset(3) < offset(2) && offset(2) < offset(1) && offset(1) < offset(0));
        assert!((0..4).all(|l| offset(l).is_multiple_of(4)));
        assert_eq!(
            offset(0) as usize + levels[0].len(),
            bytes.len(),
            "level 0 ends the file"
        );
        assert_eq!(&bytes[..12], &IDENTIFIER);
    }

    #[test]
    fn single_layer_is_a_plain_2d_texture() {
        let levels = pattern(4, 4, 1, 1);
        let bytes = encode_rgba8(4, 4, 1, &levels).unwrap();
        let reader = ktx2::Reader::new(&bytes[..]).unwrap();
        assert_eq!(reader.header().layer_count, 0);
        assert_eq!(reader.levels().next().unwrap().data, &levels[0][..]);
    }

    #[test]
    fn wrong_sizes_are_errors_with_context() {
        let mut levels = pattern(8, 8, 2, 2);
        levels[1].pop();
        let e = encode_rgba8(8, 8, 2, &levels).unwrap_err();
        assert!(
            e.to_string()
                .contains("mip level 1 (4x4, 2 layers) needs 128 bytes but has 127"),
            "{e}"
        );
        let e = encode_rgba8(8, 8, 1, &pattern(8, 8, 1, 5)).unwrap_err();
        assert!(matches!(e, Ktx2Error::LevelCount { max: 4, .. }), "{e}");
        assert!(matches!(
            encode_rgba8(0, 8, 1, &[]),
            Err(Ktx2Error::Empty { .. })
        ));
    }
}
