//! A fixed, fast hasher for the maps of the pipeline, whose keys are small: node ids, nodes,
//! component indices.
//!
//! The standard hasher (SipHash with a random key) resists collision attacks, which a build
//! step does not need, and in a build script, which runs unoptimized, one hash of a `u32` costs
//! about a thousand instructions. This is the multiply-rotate hash of rustc's `FxHasher`. Its
//! seed is fixed, but no output depends on a map's order anyway: the emitter and the expander
//! only look keys up.

use std::collections::{HashMap, HashSet};
use std::hash::{BuildHasherDefault, Hasher};

/// A map with [`FastHasher`].
pub type FastMap<K, V> = HashMap<K, V, BuildHasherDefault<FastHasher>>;
/// A set with [`FastHasher`].
pub type FastSet<K> = HashSet<K, BuildHasherDefault<FastHasher>>;

/// rustc's `FxHasher`: per word, rotate, xor and multiply.
#[derive(Clone, Copy, Debug, Default)]
pub struct FastHasher {
    hash: u64,
}

const SEED: u64 = 0x51_7c_c1_b7_27_22_0a_95;

impl FastHasher {
    #[inline]
    fn add(&mut self, word: u64) {
        self.hash = (self.hash.rotate_left(5) ^ word).wrapping_mul(SEED);
    }
}

impl Hasher for FastHasher {
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            let mut w = [0u8; 8];
            w.copy_from_slice(c);
            self.add(u64::from_le_bytes(w));
        }
        let rest = chunks.remainder();
        if !rest.is_empty() {
            let mut w = [0u8; 8];
            w[..rest.len()].copy_from_slice(rest);
            self.add(u64::from_le_bytes(w));
        }
    }
    #[inline]
    fn write_u8(&mut self, i: u8) {
        self.add(u64::from(i));
    }
    #[inline]
    fn write_u16(&mut self, i: u16) {
        self.add(u64::from(i));
    }
    #[inline]
    fn write_u32(&mut self, i: u32) {
        self.add(u64::from(i));
    }
    #[inline]
    fn write_u64(&mut self, i: u64) {
        self.add(i);
    }
    #[inline]
    fn write_usize(&mut self, i: usize) {
        self.add(i as u64);
    }
    #[inline]
    fn finish(&self) -> u64 {
        self.hash
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::hash::{BuildHasher, Hash};

    fn hash<T: Hash>(t: &T) -> u64 {
        BuildHasherDefault::<FastHasher>::default().hash_one(t)
    }

    #[test]
    fn equal_keys_hash_equal_and_small_keys_spread() {
        assert_eq!(hash(&(3u16, 4u16)), hash(&(3u16, 4u16)));
        assert_ne!(hash(&(3u16, 4u16)), hash(&(4u16, 3u16)));
        // Consecutive ids land in distinct buckets of a 64-bucket table: hashbrown takes the
        // top 7 bits for its tags and the low bits for the bucket.
        let buckets: HashSet<u64> = (0u32..64).map(|i| hash(&i) & 63).collect();
        assert!(buckets.len() > 32, "{} buckets of 64", buckets.len());
    }

    #[test]
    fn a_map_finds_what_it_holds() {
        let mut m: FastMap<u32, u32> = FastMap::default();
        for i in 0..10_000 {
            m.insert(i * 7, i);
        }
        assert!((0..10_000).all(|i| m.get(&(i * 7)) == Some(&i)));
        assert_eq!(m.get(&1), None);
    }
}
