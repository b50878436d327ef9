//! A small seeded pseudo-random generator for the fur particle system.
//!
//! Hand-written SplitMix64 (Steele, Lea and Flood, "Fast Splittable Pseudorandom Number
//! Generators", OOPSLA 2014; the constants are those of `java.util.SplittableRandom`). It is
//! pure 64-bit integer arithmetic with wrapping operations, so a seed gives the same stream on
//! every platform and compiler; floats are made from the top 24 bits, exactly representable in
//! an `f32`. No dependency on `rand`: the bake needs a handful of uniform draws per hair, and a
//! stream that can never change under a dependency update.
//!
//! Each hair draws from its own stream, [`SplitMix64::for_item`], so hairs can be generated in
//! parallel and hair `i` is the same whatever the thread count or the number of hairs after it.

/// SplitMix64 state: one 64-bit counter advanced by the golden-ratio increment.
#[derive(Debug, Clone)]
pub struct SplitMix64 {
    state: u64,
}

const GOLDEN_GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// The SplitMix64 output function (a variant of MurmurHash3's 64-bit finaliser).
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl SplitMix64 {
    /// A generator whose stream is fixed by `seed`.
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64 { state: seed }
    }

    /// An independent stream for item `index` (a hair, a clump) of a bake seeded with `seed`.
    /// The seed and the index are mixed before use so neighbouring indices give unrelated
    /// streams rather than overlapping ones shifted by one step.
    pub fn for_item(seed: u64, stream: u64, index: u64) -> SplitMix64 {
        let key = mix64(seed ^ mix64(stream.wrapping_mul(GOLDEN_GAMMA) ^ index.wrapping_add(1)));
        SplitMix64 { state: key }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(GOLDEN_GAMMA);
        mix64(self.state)
    }

    /// Uniform in [0, 1), with 24 bits of resolution (every value exactly an f32).
    pub fn next_f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 * (1.0 / (1u32 << 24) as f32)
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.next_f32()
    }

    /// Uniform in [-1, 1).
    pub fn signed(&mut self) -> f32 {
        self.next_f32() * 2.0 - 1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_reference_splitmix64_stream() {
        // First outputs for seed 1234567, from the reference C implementation
        // (Vigna's splitmix64.c), pinned so the stream can never drift.
        let mut r = SplitMix64::new(1234567);
        assert_eq!(r.next_u64(), 6457827717110365317);
        assert_eq!(r.next_u64(), 3203168211198807973);
        assert_eq!(r.next_u64(), 9817491932198370423);
    }

    #[test]
    fn floats_are_in_the_unit_interval_and_streams_differ() {
        let mut r = SplitMix64::for_item(7, 0, 3);
        let mut s = SplitMix64::for_item(7, 0, 4);
        let a: Vec<f32> = (0..1000).map(|_| r.next_f32()).collect();
        let b: Vec<f32> = (0..1000).map(|_| s.next_f32()).collect();
        assert!(a.iter().all(|v| (0.0..1.0).contains(v)));
        assert_ne!(a, b);
        let mean = a.iter().sum::<f32>() / a.len() as f32;
        assert!((mean - 0.5).abs() < 0.05, "mean {mean}");
    }
}
