// Compiled with `mod generated` and `mod scalar_only` (from lanes.qspec), `type T` and
// `const LAYOUT` in front.

/// A quaternion from (s, x, y, z) in the storage order of the layout.
fn quat(s: T, x: T, y: T, z: T) -> [T; 4] {
    match LAYOUT {
        "sv" => [s, x, y, z],
        "vs" => [x, y, z, s],
        other => panic!("unknown layout {other}"),
    }
}

/// The same bits in every component, or NaN in both (a NaN's sign is not defined).
fn same(a: [T; 4], b: [T; 4]) -> bool {
    a.iter()
        .zip(&b)
        .all(|(x, y)| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()))
}

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A component: special values, small integers (exact sums and cancellations, signed
    /// zeros), or any magnitude from subnormal to near overflow.
    fn component(&mut self) -> T {
        let specials = [0.0, -0.0, 1.0, -1.0, T::INFINITY, T::NEG_INFINITY, T::NAN, T::MAX, T::MIN_POSITIVE];
        let r = self.next();
        match r % 4 {
            0 => specials[(r >> 8) as usize % specials.len()],
            1 => ((r >> 8) % 7) as T - 3.0,
            _ => {
                let m = ((r >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0;
                let e = ((r >> 3) % 256) as i32 - 150;
                (m * 2f64.powi(e)) as T
            }
        }
    }

    fn quat(&mut self) -> [T; 4] {
        [self.component(), self.component(), self.component(), self.component()]
    }
}

fn main() {
    use generated::*;
    let a = quat(1.0, 2.0, 3.0, 4.0);
    let b = quat(5.0, 6.0, 7.0, 8.0);
    assert_eq!(mul(a, b), quat(-60.0, 12.0, 30.0, 24.0), "a b ({LAYOUT})");
    assert_eq!(named(a, b), mul(a, b), "named ({LAYOUT})");
    assert_eq!(mul_dot(a, b), quat(-60.0, 12.0, 30.0, 24.0), "a b ({LAYOUT})");
    assert_eq!(neg_mul(a, b), quat(60.0, -12.0, -30.0, -24.0), "-(a b) ({LAYOUT})");
    assert_eq!(square(a), quat(-28.0, 4.0, 6.0, 8.0), "a² ({LAYOUT})");
    // (1, 2, 3, 4) ⊗ (2, 3, 4, 1): (2 - 22, (3, 4, 1) + 2 (2, 3, 4) + (-13, 10, -1)).
    assert_eq!(twist(a), quat(-20.0, -6.0, 20.0, 8.0), "twist ({LAYOUT})");
    assert_eq!(conj_mul(a, a), quat(30.0, 0.0, 0.0, 0.0), "a* a ({LAYOUT})");
    // (1, -2, -3, -4) ⊗ (5, 6, 7, 8): (5 + 65, (6, 7, 8) + 5 (-2, -3, -4) + (4, -8, 4)).
    assert_eq!(conj_mul(a, b), quat(70.0, 0.0, -16.0, -8.0), "a* b ({LAYOUT})");
    // (2, [4, 3, -2]) ⊗ b = (10 - 29, 2 (6, 7, 8) + 5 (4, 3, -2) + (38, -44, 10)), plus a.
    assert_eq!(affine(a, b, 2.0), quat(-18.0, 72.0, -12.0, 20.0), "affine ({LAYOUT})");
    // k = ‖(1, ½, ½, ½)‖² = 1.75: (1.75 · 5 - 10.5, 1.75 (6, 7, 8) + 5 (½, ½, ½) + (½, -1, ½)).
    let c = quat(1.0, 0.5, 0.5, 0.5);
    assert_eq!(clamped(c, b), quat(-1.75, 13.5, 13.75, 17.0), "clamped ({LAYOUT})");
    // j i = -k, with every zero +0: (0 - 0) - (0 + 0), 0 + 0 + (0 - 0), ...
    let (i, j) = (quat(0.0, 1.0, 0.0, 0.0), quat(0.0, 0.0, 1.0, 0.0));
    assert!(same(mul(j, i), quat(0.0, 0.0, 0.0, -1.0)), "j i ({LAYOUT}): {:?}", mul(j, i));

    // Guarded forms: the likely arm in lanes, the other out of line. 0.75 / 1.25 and 1 / 1.25
    // round to the nearest values of 0.6 and 0.8, as the literals do.
    let u = quat(0.75, 0.0, 0.0, 1.0);
    assert_eq!(guarded_unit(u), quat(0.6, 0.0, 0.0, 0.8), "unit ({LAYOUT})");
    assert_eq!(guarded_unit(a), quat(0.5, 1.0, 1.5, 2.0), "unit, out of range ({LAYOUT})");
    assert_eq!(guarded_uneven(u), quat(0.6, 0.0, 0.0, 0.8), "uneven ({LAYOUT})");
    let d4 = quat(4.0, 0.0, 0.0, 0.0);
    assert_eq!(guarded_scaled(a, d4), quat(0.5, 1.0, 1.5, 2.0), "scaled ({LAYOUT})");
    let neg = quat(-1.0, 0.0, 0.0, 0.0);
    assert_eq!(guarded_scaled(a, neg), neg, "scaled, d < 0 ({LAYOUT})");
    // d = a·b in the pairs (s, x), (y, z): (5 + 12) + (21 + 32) = 70.
    let want = a.map(|x| x * (1.0 / (70.0 as T).sqrt()));
    assert!(same(guarded_scaled(a, b), want), "scaled a b ({LAYOUT})");
    // ‖u‖ = 1.25: (0.75, -0, -0, -1) (-2 / 1.25) = (-1.2, +0, +0, 1.6), each the nearest value.
    let conj = guarded_conj(u);
    assert!(same(conj, quat(0.75 * (-2.0 / 1.25), 0.0, 0.0, 1.6)), "conj ({LAYOUT}): {conj:?}");
    assert_eq!(guarded_conj(a), a, "conj, out of range ({LAYOUT})");
    // d = (1·6 + 2·5) + (3·8 + 4·7) = 68: b (√68 - ½); for (4, 0, 0, 0) twice, d = 0.
    let want = b.map(|x| x * ((68.0 as T).sqrt() - 0.5));
    assert!(same(guarded_cross(a, b), want), "cross ({LAYOUT})");
    assert_eq!(guarded_cross(d4, d4), d4, "cross, d ≤ 1 ({LAYOUT})");
    assert_eq!(guarded_double(a), quat(2.0, 4.0, 6.0, 8.0), "double ({LAYOUT})");
    assert_eq!(guarded_double(quat(9.0, 1.0, 0.0, 0.0)), quat(9.0, 1.0, 0.0, 0.0), "double, out of range ({LAYOUT})");
    assert_eq!(guarded_named(u), quat(0.6, 0.0, 0.0, 0.8), "named ({LAYOUT})");

    // 3-vector results: 180° about z takes (1, 2, 3) to (-1, -2, 3); (1, 2, 3, 4) and (1, 2, 3)
    // give (2·2 + 1·3, 3·3 - 1·1, 4·1 - 1·2) in `tilt`, (√4 + 2, 5·2 + 3, 4·3 + 4) in `lifted`.
    let p = [1.0, 2.0, 3.0];
    assert_eq!(turn(quat(1.0, 0.0, 0.0, 0.0), p), p, "turn, identity ({LAYOUT})");
    assert_eq!(turn(quat(0.0, 0.0, 0.0, 1.0), p), [-1.0, -2.0, 3.0], "turn, half turn ({LAYOUT})");
    assert_eq!(tilt(a, p), [7.0, 8.0, 2.0], "tilt ({LAYOUT})");
    assert_eq!(lifted(a, p, 4.0), [4.0, 13.0, 16.0], "lifted ({LAYOUT})");
    // (1, [1, 2, 3]) ⊗ (1, 2, 3, 4) = (1 - 20, (2, 3, 4) + (1, 2, 3) + (-1, 2, -1)).
    assert_eq!(spun(a, p), quat(-19.0, 2.0, 7.0, 6.0), "spun ({LAYOUT})");
    // u = (2·2, 5·3, 4·4), p + u × p = (1, 2, 3) + (13, 4, -7).
    assert_eq!(crossed(a, p, 4.0), [14.0, 6.0, -4.0], "crossed ({LAYOUT})");
    assert_eq!(named_vector(a, p, 2.0), [4.0, 9.0, 16.0], "named_vector ({LAYOUT})");
    // A quarter turn about z applied by hand: v = (0, 0, 1), a = (2v) × p = (-4, 2, 0),
    // v × a = (-2, -4, 0), v × (v × a) = (4, -2, 0), p + that = (5, 0, 3).
    let z = quat(0.0, 0.0, 0.0, 1.0);
    assert_eq!(deep(z, p), [5.0, 0.0, 3.0], "deep ({LAYOUT})");

    // Bit for bit the scalar form's results, signed zeros, infinities and overflow included.
    let mut r = Rng(0x5EED);
    for n in 0..100_000 {
        let (a, b) = (r.quat(), r.quat());
        let k = r.component();
        let pairs: [(&str, [T; 4], [T; 4]); 17] = [
            ("guarded_unit", guarded_unit(a), scalar_only::guarded_unit(a)),
            ("guarded_conj", guarded_conj(a), scalar_only::guarded_conj(a)),
            ("guarded_cross", guarded_cross(a, b), scalar_only::guarded_cross(a, b)),
            ("guarded_double", guarded_double(a), scalar_only::guarded_double(a)),
            ("guarded_tenth", guarded_tenth(a), scalar_only::guarded_tenth(a)),
            ("guarded_large", guarded_large(a), scalar_only::guarded_large(a)),
            ("guarded_named", guarded_named(a), scalar_only::guarded_named(a)),
            ("guarded_scaled", guarded_scaled(a, b), scalar_only::guarded_scaled(a, b)),
            ("guarded_uneven", guarded_uneven(a), scalar_only::guarded_uneven(a)),
            ("clamped", clamped(a, b), scalar_only::clamped(a, b)),
            ("affine", affine(a, b, k), scalar_only::affine(a, b, k)),
            ("twist", twist(a), scalar_only::twist(a)),
            ("mul", mul(a, b), scalar_only::mul(a, b)),
            ("neg_mul", neg_mul(a, b), scalar_only::neg_mul(a, b)),
            ("square", square(a), scalar_only::square(a)),
            ("conj_mul", conj_mul(a, b), scalar_only::conj_mul(a, b)),
            ("mul_dot", mul_dot(a, b), scalar_only::mul_dot(a, b)),
        ];
        for (name, got, want) in pairs {
            assert!(
                same(got, want),
                "{name} ({LAYOUT}), case {n}: {a:?} {b:?}: {got:?}, the scalar form {want:?}"
            );
        }
        let p = [r.component(), r.component(), r.component()];
        let pad = |v: [T; 3]| [v[0], v[1], v[2], 0.0];
        assert!(
            same(spun(a, p), scalar_only::spun(a, p)),
            "spun ({LAYOUT}), case {n}: {a:?} {p:?}: {:?}, the scalar form {:?}",
            spun(a, p),
            scalar_only::spun(a, p)
        );
        let triples: [(&str, [T; 3], [T; 3]); 6] = [
            ("deep", deep(a, p), scalar_only::deep(a, p)),
            ("crossed", crossed(a, p, k), scalar_only::crossed(a, p, k)),
            ("named_vector", named_vector(a, p, k), scalar_only::named_vector(a, p, k)),
            ("turn", turn(a, p), scalar_only::turn(a, p)),
            ("tilt", tilt(a, p), scalar_only::tilt(a, p)),
            ("lifted", lifted(a, p, k), scalar_only::lifted(a, p, k)),
        ];
        for (name, got, want) in triples {
            assert!(
                same(pad(got), pad(want)),
                "{name} ({LAYOUT}), case {n}: {a:?} {p:?} {k:?}: {got:?}, the scalar form {want:?}"
            );
        }
    }
}
