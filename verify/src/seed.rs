//! Seeds of random cases, derived from names: a check draws the same cases wherever it is
//! registered, and adding, moving or renaming another check changes none of them.

/// FNV-1a of the parts, each ended by 0xFF (no UTF-8 text holds that byte, so no two lists of
/// parts hash alike).
pub(crate) fn hash(parts: &[&[u8]]) -> u64 {
    const FNV_OFFSET: u64 = 0xCBF2_9CE4_8422_2325;
    const FNV_PRIME: u64 = 0x0100_0000_01B3;
    let mut x = FNV_OFFSET;
    for part in parts {
        for &b in part.iter().chain(&[0xFF]) {
            x = (x ^ u64::from(b)).wrapping_mul(FNV_PRIME);
        }
    }
    x
}

/// 32 bytes from `x`, by splitmix64: a ChaCha seed.
pub(crate) fn stretch(mut x: u64) -> [u8; 32] {
    let mut out = [0u8; 32];
    for chunk in out.chunks_mut(8) {
        x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = x;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        chunk.copy_from_slice(&z.to_le_bytes());
    }
    out
}
