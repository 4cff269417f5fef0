//! The benchmark of ops.rs again, from a second binary whose code lands at other addresses.
//!
//! A function's time can move threefold with where its code lands (the alignment of its loops
//! to the 32- and 64-byte windows that the front end fetches and caches). This binary holds
//! the same groups as ops.rs, behind 16 more read-only bytes that the linker places just before
//! the code; with the other differences of a second crate (its symbols' hashes order the
//! closures differently) the contenders sit at other offsets modulo 64 than in ops.rs's binary.
//! It writes to `target/interleaved-shifted` (and `target/criterion-shifted`), and
//! `python3 generated/benches/ratios.py target/interleaved target/interleaved-shifted` prints
//! how far each contender's time moved between the two binaries.
//!
//! To see the offsets, compare `nm -C target/release/deps/ops-<hash>` with
//! `nm -C target/release/deps/ops_shifted-<hash>`, e.g. for `quatspec::sv::f64::to_rotation_vector`
//! (a function of its own in both binaries: the optimizer calls it, it does not inline it).

#[path = "ops.rs"]
mod ops;

/// The shift: a section of its own, which rust-lld places after `.rodata`, before `.eh_frame`
/// and `.text`.
#[used]
#[link_section = ".quatspec_shift"]
static SHIFT: [u8; 16] = [0x5a; 16];

fn main() {
    ops::measure("-shifted");
}
