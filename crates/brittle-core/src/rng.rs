//! Keyed, portable random streams.
//!
//! Every random stream is a xoshiro256++ generator (from `rand_xoshiro`, a fixed
//! published algorithm) seeded from the run seed and a *purpose* by SplitMix64
//! mixing, so no stream depends on how many numbers another consumed. Only the
//! uniform sampler below is used: no distribution code from a crate can change
//! our numbers between versions. A test pins the first outputs.

use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// What a random stream is used for; part of its key.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u64)]
pub enum Purpose {
    /// The generator points of the vectorizable random lattice (§1.2).
    LatticePoints = 1,
    /// The position of the disc centre within one lattice cell (§1.3).
    DiscOffset = 2,
    /// Bootstrap resampling in the analysis.
    Bootstrap = 3,
    /// The generator points of a collision's second disc.
    SecondLatticePoints = 4,
    /// The position of the second disc's centre within one lattice cell.
    SecondDiscOffset = 5,
}

/// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mixer.
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A random stream keyed by (seed, purpose).
pub struct Stream(Xoshiro256PlusPlus);

impl Stream {
    /// The stream for `purpose` of the run with `seed`.
    pub fn new(seed: u64, purpose: Purpose) -> Self {
        let mut state = splitmix64(seed ^ splitmix64(purpose as u64));
        let mut bytes = [0u8; 32];
        for chunk in bytes.chunks_exact_mut(8) {
            state = splitmix64(state);
            chunk.copy_from_slice(&state.to_le_bytes());
        }
        Stream(Xoshiro256PlusPlus::from_seed(bytes))
    }

    /// Next raw 64-bit output.
    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }

    /// Uniform on [0, 1) with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_outputs_are_pinned() {
        // If this fails, every disc of every seed has changed: do not update the
        // numbers unless that is intended and announced.
        let mut s = Stream::new(1, Purpose::LatticePoints);
        let got: Vec<u64> = (0..3).map(|_| s.next_u64()).collect();
        assert_eq!(got, PINNED, "got {got:?}");
    }

    /// First outputs for (seed 1, lattice points), computed independently by a
    /// 20-line Python implementation of SplitMix64 and the reference xoshiro256++.
    const PINNED: [u64; 3] = [
        5541870173357708063,
        2487830478198815889,
        14145361414991495843,
    ];

    #[test]
    fn streams_differ_by_seed_and_purpose() {
        let a = Stream::new(1, Purpose::LatticePoints).next_u64();
        let b = Stream::new(2, Purpose::LatticePoints).next_u64();
        let c = Stream::new(1, Purpose::DiscOffset).next_u64();
        assert!(a != b && a != c && b != c);
    }

    #[test]
    fn uniform_in_unit_interval_with_right_mean() {
        let mut s = Stream::new(7, Purpose::DiscOffset);
        let n = 100_000;
        let mut sum = 0.0;
        for _ in 0..n {
            let u = s.uniform();
            assert!((0.0..1.0).contains(&u));
            sum += u;
        }
        // Standard error of the mean is 1/√(12n) ≈ 9e-4: 5σ.
        assert!((sum / n as f64 - 0.5).abs() < 5e-3);
    }
}
