//! ChaCha8 generators keyed by a few numbers and a tag: draws that belong to a run and an
//! index (a rough trial's profile, a push's time, a training walk's condition) without taking
//! from a trial's own stream, so that they leave the trial's start and noise as they were.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// ChaCha8 keyed by `parts` (little-endian, bytes 0–23) and `tag` (bytes 24–31).
pub(crate) fn keyed_rng(parts: [u64; 3], tag: &[u8; 8]) -> ChaCha8Rng {
    let mut key = [0u8; 32];
    for (chunk, part) in key.chunks_exact_mut(8).zip(parts) {
        chunk.copy_from_slice(&part.to_le_bytes());
    }
    key[24..].copy_from_slice(tag);
    ChaCha8Rng::from_seed(key)
}
