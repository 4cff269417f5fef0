//! The `wide` and `wide_avx` modules of generated code: a vector of lanes of the scalar type
//! (in one SSE2 register four `f32` or two `f64`, in one AVX register eight or four) with the
//! operations the batch kernels use, and the loads and stores between a slice of elements and
//! one vector per component (a structure of arrays).
//!
//! Every operation is IEEE 754's on each lane, as the scalar code's is: `+ - * /` and the square
//! root are correctly rounded in both, a negation flips the sign bit and `abs` clears it, so a
//! kernel doing the scalar code's operations in the scalar code's order gets its results bit for
//! bit. There is no fused multiply-add. Comparisons give a lane mask: bit k set where lane k
//! holds.

use quote::{format_ident, quote};

use crate::Scalar;

/// The x86-64 vector instructions a kernel runs on: SSE2, part of the x86-64 baseline, or AVX,
/// twice as wide, where the processor has it (the batch functions ask at run time).
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Isa {
    Sse2,
    Avx,
}

impl Isa {
    /// The module of generated code with the vector type of this instruction set.
    pub(crate) fn module_name(self) -> &'static str {
        match self {
            Isa::Sse2 => "wide",
            Isa::Avx => "wide_avx",
        }
    }

    /// The lanes of one vector of `scalar`.
    pub(crate) fn lanes(self, scalar: Scalar) -> usize {
        let sse2 = match scalar {
            Scalar::F32 => 4,
            Scalar::F64 => 2,
        };
        match self {
            Isa::Sse2 => sse2,
            Isa::Avx => 2 * sse2,
        }
    }
}

/// The module of `isa`'s vector type for `scalar`, compiled on x86-64 only.
pub(crate) fn module(scalar: Scalar, isa: Isa) -> syn::Item {
    let t = format_ident!("{}", scalar.name());
    let l = isa.lanes(scalar);
    let (v, s) = match (scalar, isa) {
        (Scalar::F32, Isa::Sse2) => (format_ident!("__m128"), "ps"),
        (Scalar::F64, Isa::Sse2) => (format_ident!("__m128d"), "pd"),
        (Scalar::F32, Isa::Avx) => (format_ident!("__m256"), "ps"),
        (Scalar::F64, Isa::Avx) => (format_ident!("__m256d"), "pd"),
    };
    let prefix = match isa {
        Isa::Sse2 => "_mm",
        Isa::Avx => "_mm256",
    };
    let mm = |op: &str| format_ident!("{prefix}_{op}_{s}");
    let (set1, loadu, storeu) = (mm("set1"), mm("loadu"), mm("storeu"));
    let (add, sub, mul, div, sqrt) = (mm("add"), mm("sub"), mm("mul"), mm("div"), mm("sqrt"));
    let (xor, andnot, movemask) = (mm("xor"), mm("andnot"), mm("movemask"));
    // SSE2's cmplt_ps(a, b) is AVX's cmp_ps::<_CMP_LT_OS>(a, b), and so on: ordered but for
    // `ne` (and `unord`), which holds where either is NaN.
    let cmp = |c: &str, a: proc_macro2::TokenStream, b: proc_macro2::TokenStream| match isa {
        Isa::Sse2 => {
            let f = mm(&format!("cmp{c}"));
            quote! { #f(#a, #b) }
        }
        Isa::Avx => {
            let f = mm("cmp");
            let pred = format_ident!(
                "{}",
                match c {
                    "lt" => "_CMP_LT_OS",
                    "le" => "_CMP_LE_OS",
                    "gt" => "_CMP_GT_OS",
                    "ge" => "_CMP_GE_OS",
                    "eq" => "_CMP_EQ_OQ",
                    "neq" => "_CMP_NEQ_UQ",
                    _ => "_CMP_UNORD_Q",
                }
            );
            quote! { #f::<#pred>(#a, #b) }
        }
    };
    let cmps: Vec<_> = ["lt", "le", "gt", "ge", "eq", "ne"]
        .iter()
        .map(|c| {
            let name = format_ident!("{c}");
            let f = cmp(if *c == "ne" { "neq" } else { c }, quote!(a.0), quote!(b.0));
            quote! {
                /// The lanes where `a` and `b` compare so (none for a NaN, but `ne`).
                #[inline(always)]
                pub fn #name(a: W, b: W) -> u32 {
                    unsafe { #movemask(#f) as u32 }
                }
            }
        })
        .collect();
    let unord = cmp("unord", quote!(x.0), quote!(x.0));
    let lt_inf = cmp("lt", quote!(magnitude), quote!(#set1(#t::INFINITY)));
    let transposes = match isa {
        Isa::Sse2 => transposes(scalar),
        Isa::Avx => transposes_avx(scalar),
    };
    let full = (1u32 << l) - 1;
    let (register, name) = match isa {
        Isa::Sse2 => ("one SSE2 register", format_ident!("wide")),
        Isa::Avx => ("one AVX register", format_ident!("wide_avx")),
    };
    let doc = format!(
        " {l} lanes of `{t}` in {register} for the batch functions' kernels: each operation \
         IEEE 754's on every lane, as the scalar code's (`codegen/src/wide.rs`)."
    );
    let tokens = quote! {
        #[doc = #doc]
        #[cfg(target_arch = "x86_64")]
        #[allow(unused_unsafe, dead_code)]
        mod #name {
            use core::arch::x86_64::*;

            /// The lanes of a vector: the elements a kernel takes at once.
            pub const L: usize = #l;
            /// The mask of all lanes.
            pub const ALL: u32 = #full;

            /// One vector: lane k is element k's value.
            #[derive(Clone, Copy)]
            pub struct W(#v);

            impl W {
                /// The same value in every lane.
                #[inline(always)]
                pub fn splat(x: #t) -> W {
                    unsafe { W(#set1(x)) }
                }
                /// The correctly rounded square root of each lane.
                #[inline(always)]
                pub fn sqrt(self) -> W {
                    unsafe { W(#sqrt(self.0)) }
                }
                /// Each lane with its sign bit cleared.
                #[inline(always)]
                pub fn abs(self) -> W {
                    unsafe { W(#andnot(#set1(-0.0), self.0)) }
                }
            }

            impl core::ops::Add for W {
                type Output = W;
                #[inline(always)]
                fn add(self, o: W) -> W {
                    unsafe { W(#add(self.0, o.0)) }
                }
            }
            impl core::ops::Sub for W {
                type Output = W;
                #[inline(always)]
                fn sub(self, o: W) -> W {
                    unsafe { W(#sub(self.0, o.0)) }
                }
            }
            impl core::ops::Mul for W {
                type Output = W;
                #[inline(always)]
                fn mul(self, o: W) -> W {
                    unsafe { W(#mul(self.0, o.0)) }
                }
            }
            impl core::ops::Div for W {
                type Output = W;
                #[inline(always)]
                fn div(self, o: W) -> W {
                    unsafe { W(#div(self.0, o.0)) }
                }
            }
            impl core::ops::Neg for W {
                type Output = W;
                #[inline(always)]
                fn neg(self) -> W {
                    unsafe { W(#xor(self.0, #set1(-0.0))) }
                }
            }

            #(#cmps)*

            /// The lanes where `lo < x < hi`.
            #[inline(always)]
            pub fn inside(x: W, lo: W, hi: W) -> u32 {
                lt(lo, x) & lt(x, hi)
            }
            /// The lanes where not `lo < x < hi` (NaN among them).
            #[inline(always)]
            pub fn outside(x: W, lo: W, hi: W) -> u32 {
                not(inside(x, lo, hi))
            }
            /// The lanes not in `m`.
            #[inline(always)]
            pub fn not(m: u32) -> u32 {
                !m & ALL
            }
            /// The lanes holding a NaN.
            #[inline(always)]
            pub fn is_nan(x: W) -> u32 {
                unsafe { #movemask(#unord) as u32 }
            }
            /// The lanes holding a finite value.
            #[inline(always)]
            pub fn is_finite(x: W) -> u32 {
                unsafe {
                    let magnitude = #andnot(#set1(-0.0), x.0);
                    #movemask(#lt_inf) as u32
                }
            }

            #transposes

            /// The L scalars of `c` in one vector.
            #[inline(always)]
            pub fn get1(c: &[#t]) -> W {
                let c = &c[..L];
                unsafe { W(#loadu(c.as_ptr())) }
            }
            /// Vector 3r + k's lanes in entry (r, k) of the L matrices of `c`.
            #[inline(always)]
            pub fn put_mat3(c: &mut [[[#t; 3]; 3]], v: [W; 9]) {
                let c = &mut c[..L];
                for (j, w) in v.iter().enumerate() {
                    let mut lanes = [0.0; L];
                    unsafe { #storeu(lanes.as_mut_ptr(), w.0) };
                    for (e, x) in c.iter_mut().zip(lanes) {
                        e[j / 3][j % 3] = x;
                    }
                }
            }
        }
    };
    syn::parse2(tokens).unwrap_or_else(|e| panic!("quatspec-codegen: module wide: {e}"))
}

/// `get4`, `get3`, `put4` and `put3`: the four components of L quaternions, and the three of L
/// 3-vectors, in one vector each and back, through loads and stores of whole rows and shuffles
/// (where `get` would load every component on its own).
fn transposes(scalar: Scalar) -> proc_macro2::TokenStream {
    match scalar {
        // Four rows [a b c d] transposed with two rounds of unpacking; twelve floats
        // [x0 y0 z0 x1] [y1 z1 x2 y2] [z2 x3 y3 z3] with two shuffles per component.
        Scalar::F32 => transposes_f32(Isa::Sse2),
        Scalar::F64 => quote! {
            /// The components of the L quaternions of `c`, one vector each.
            #[inline(always)]
            pub fn get4(c: &[[f64; 4]]) -> [W; 4] {
                let c = &c[..L];
                unsafe {
                    let (a, b) = (c[0].as_ptr(), c[1].as_ptr());
                    let (a0, a1) = (_mm_loadu_pd(a), _mm_loadu_pd(a.add(2)));
                    let (b0, b1) = (_mm_loadu_pd(b), _mm_loadu_pd(b.add(2)));
                    [
                        W(_mm_unpacklo_pd(a0, b0)),
                        W(_mm_unpackhi_pd(a0, b0)),
                        W(_mm_unpacklo_pd(a1, b1)),
                        W(_mm_unpackhi_pd(a1, b1)),
                    ]
                }
            }
            /// The components of the L 3-vectors of `c`, one vector each.
            #[inline(always)]
            pub fn get3(c: &[[f64; 3]]) -> [W; 3] {
                let c = &c[..L];
                unsafe {
                    let p = c.as_ptr() as *const f64;
                    // (x0, y0), (z0, x1), (y1, z1)
                    let (r0, r1, r2) = (_mm_loadu_pd(p), _mm_loadu_pd(p.add(2)), _mm_loadu_pd(p.add(4)));
                    [
                        W(_mm_shuffle_pd::<0b10>(r0, r1)),
                        W(_mm_shuffle_pd::<0b01>(r0, r2)),
                        W(_mm_shuffle_pd::<0b10>(r1, r2)),
                    ]
                }
            }
            /// The L quaternions of `c` from the vectors of their components.
            #[inline(always)]
            pub fn put4(c: &mut [[f64; 4]], v: [W; 4]) {
                let c = &mut c[..L];
                unsafe {
                    let (a, b) = (c[0].as_mut_ptr(), c[1].as_mut_ptr());
                    _mm_storeu_pd(a, _mm_unpacklo_pd(v[0].0, v[1].0));
                    _mm_storeu_pd(a.add(2), _mm_unpacklo_pd(v[2].0, v[3].0));
                    _mm_storeu_pd(b, _mm_unpackhi_pd(v[0].0, v[1].0));
                    _mm_storeu_pd(b.add(2), _mm_unpackhi_pd(v[2].0, v[3].0));
                }
            }
            /// The L 3-vectors of `c` from the vectors of their components.
            #[inline(always)]
            pub fn put3(c: &mut [[f64; 3]], v: [W; 3]) {
                let c = &mut c[..L];
                unsafe {
                    let (x, y, z) = (v[0].0, v[1].0, v[2].0);
                    let p = c.as_mut_ptr() as *mut f64;
                    // (x0, y0), (z0, x1), (y1, z1)
                    _mm_storeu_pd(p, _mm_unpacklo_pd(x, y));
                    _mm_storeu_pd(p.add(2), _mm_shuffle_pd::<0b10>(z, x));
                    _mm_storeu_pd(p.add(4), _mm_unpackhi_pd(y, z));
                }
            }
        },
    }
}

/// [`transposes`] for AVX: two SSE2 transposes side by side, elements 0-3 in the low 128 bits and
/// 4-7 in the high 128 bits of each vector (`f32`, whose shuffles act on each half alike), and
/// a 4×4 transpose of `f64` across the halves.
fn transposes_avx(scalar: Scalar) -> proc_macro2::TokenStream {
    match scalar {
        Scalar::F32 => transposes_f32(Isa::Avx),
        Scalar::F64 => quote! {
            /// The components of the L quaternions of `c`, one vector each.
            #[inline(always)]
            pub fn get4(c: &[[f64; 4]]) -> [W; 4] {
                let c = &c[..L];
                unsafe {
                    let r = [
                        _mm256_loadu_pd(c[0].as_ptr()),
                        _mm256_loadu_pd(c[1].as_ptr()),
                        _mm256_loadu_pd(c[2].as_ptr()),
                        _mm256_loadu_pd(c[3].as_ptr()),
                    ];
                    let t0 = _mm256_unpacklo_pd(r[0], r[1]);
                    let t1 = _mm256_unpacklo_pd(r[2], r[3]);
                    let t2 = _mm256_unpackhi_pd(r[0], r[1]);
                    let t3 = _mm256_unpackhi_pd(r[2], r[3]);
                    [
                        W(_mm256_permute2f128_pd::<0x20>(t0, t1)),
                        W(_mm256_permute2f128_pd::<0x20>(t2, t3)),
                        W(_mm256_permute2f128_pd::<0x31>(t0, t1)),
                        W(_mm256_permute2f128_pd::<0x31>(t2, t3)),
                    ]
                }
            }
            /// The L quaternions of `c` from the vectors of their components.
            #[inline(always)]
            pub fn put4(c: &mut [[f64; 4]], v: [W; 4]) {
                let c = &mut c[..L];
                unsafe {
                    let t0 = _mm256_permute2f128_pd::<0x20>(v[0].0, v[2].0);
                    let t1 = _mm256_permute2f128_pd::<0x31>(v[0].0, v[2].0);
                    let t2 = _mm256_permute2f128_pd::<0x20>(v[1].0, v[3].0);
                    let t3 = _mm256_permute2f128_pd::<0x31>(v[1].0, v[3].0);
                    _mm256_storeu_pd(c[0].as_mut_ptr(), _mm256_unpacklo_pd(t0, t2));
                    _mm256_storeu_pd(c[1].as_mut_ptr(), _mm256_unpackhi_pd(t0, t2));
                    _mm256_storeu_pd(c[2].as_mut_ptr(), _mm256_unpacklo_pd(t1, t3));
                    _mm256_storeu_pd(c[3].as_mut_ptr(), _mm256_unpackhi_pd(t1, t3));
                }
            }
            /// The components of the L 3-vectors of `c`, one vector each.
            #[inline(always)]
            pub fn get3(c: &[[f64; 3]]) -> [W; 3] {
                let c = &c[..L];
                unsafe {
                    [
                        W(_mm256_setr_pd(c[0][0], c[1][0], c[2][0], c[3][0])),
                        W(_mm256_setr_pd(c[0][1], c[1][1], c[2][1], c[3][1])),
                        W(_mm256_setr_pd(c[0][2], c[1][2], c[2][2], c[3][2])),
                    ]
                }
            }
            /// The L 3-vectors of `c` from the vectors of their components.
            #[inline(always)]
            pub fn put3(c: &mut [[f64; 3]], v: [W; 3]) {
                let c = &mut c[..L];
                for (j, w) in v.iter().enumerate() {
                    let mut lanes = [0.0; L];
                    unsafe { _mm256_storeu_pd(lanes.as_mut_ptr(), w.0) };
                    for (e, x) in c.iter_mut().zip(lanes) {
                        e[j] = x;
                    }
                }
            }
        },
    }
}

/// `get4`, `put4`, `get3` and `put3` of `f32`: the same shuffles on SSE2's one 128-bit register
/// and on each 128-bit half of AVX's, which holds elements 0-3 low and 4-7 high; only the loads
/// and stores differ. Four rows [a b c d] are transposed with two rounds of unpacking; twelve
/// floats [x0 y0 z0 x1] [y1 z1 x2 y2] [z2 x3 y3 z3] with two or three shuffles per component.
fn transposes_f32(isa: Isa) -> proc_macro2::TokenStream {
    let p = match isa {
        Isa::Sse2 => "_mm",
        Isa::Avx => "_mm256",
    };
    let f = |op: &str| format_ident!("{p}_{op}_ps");
    let (lo, hi, shuffle) = (f("unpacklo"), f("unpackhi"), f("shuffle"));
    // The loads and stores of row k: of quaternion k (and k + 4), of the 3-vectors' floats
    // 4k..4k + 4 (and 12 on). Written out for each k: a closure would not be compiled for AVX,
    // and would call its intrinsics out of line.
    let (row4, row3): (Vec<_>, Vec<_>) = (0..4usize)
        .map(|k| {
            let (o, h, oh, k) = (lit(4 * k), lit(k + 4), lit(4 * k + 12), lit(k));
            match isa {
                Isa::Sse2 => (
                    quote! { _mm_loadu_ps(c[#k].as_ptr()) },
                    quote! { _mm_loadu_ps(p.add(#o)) },
                ),
                Isa::Avx => (
                    quote! { _mm256_loadu2_m128(c[#h].as_ptr(), c[#k].as_ptr()) },
                    quote! { _mm256_loadu2_m128(p.add(#oh), p.add(#o)) },
                ),
            }
        })
        .unzip();
    let store4 = |k: usize, r: proc_macro2::TokenStream| {
        let (h, k) = (lit(k + 4), lit(k));
        match isa {
            Isa::Sse2 => quote! { _mm_storeu_ps(c[#k].as_mut_ptr(), #r); },
            Isa::Avx => {
                quote! { _mm256_storeu2_m128(c[#h].as_mut_ptr(), c[#k].as_mut_ptr(), #r); }
            }
        }
    };
    let store3 = |k: usize, r: proc_macro2::TokenStream| {
        let (o, oh) = (lit(4 * k), lit(4 * k + 12));
        match isa {
            Isa::Sse2 => quote! { _mm_storeu_ps(p.add(#o), #r); },
            Isa::Avx => quote! { _mm256_storeu2_m128(p.add(#oh), p.add(#o), #r); },
        }
    };
    let stores4: Vec<_> = [
        (0, 0b01_00_01_00, 0, 1),
        (1, 0b11_10_11_10, 0, 1),
        (2, 0b01_00_01_00, 2, 3),
        (3, 0b11_10_11_10, 2, 3),
    ]
    .iter()
    .map(|&(k, imm, a, b)| {
        let (a, b) = (format_ident!("t{a}"), format_ident!("t{b}"));
        let imm = proc_macro2::Literal::i32_unsuffixed(imm);
        store4(k, quote! { #shuffle::<#imm>(#a, #b) })
    })
    .collect();
    let v3 = [
        store3(
            0,
            quote! { #shuffle::<0b10_00_10_00>(#shuffle::<0b01_00_01_00>(x, y), #shuffle::<0b10_01_01_00>(z, x)) },
        ),
        store3(
            1,
            quote! { #shuffle::<0b10_00_10_00>(#shuffle::<0b10_01_10_01>(y, z), #shuffle::<0b11_10_11_10>(x, y)) },
        ),
        store3(
            2,
            quote! { #shuffle::<0b10_00_10_00>(#shuffle::<0b11_11_11_10>(z, x), #shuffle::<0b11_11_11_11>(y, z)) },
        ),
    ];
    let (r3a, r3b, r3c) = (&row3[0], &row3[1], &row3[2]);
    let paired = (isa == Isa::Avx).then(|| {
        quote! {
            /// The lane of element k of 8 in `get4_paired` and `put4_paired`: 0, 2, 4, 6 in the
            /// low half, 1, 3, 5, 7 in the high one.
            pub const PAIRED_LANE: [u32; 8] = [0, 4, 1, 5, 2, 6, 3, 7];
            /// `get4` with one 256-bit load of each pair of quaternions (2k, 2k + 1) and the
            /// elements in the lanes of `PAIRED_LANE`: for kernels that load and store nothing
            /// but quaternions.
            #[inline(always)]
            pub fn get4_paired(c: &[[f32; 4]]) -> [W; 4] {
                let c = &c[..L];
                unsafe {
                    let p = c.as_ptr() as *const f32;
                    let r = [
                        _mm256_loadu_ps(p),
                        _mm256_loadu_ps(p.add(8)),
                        _mm256_loadu_ps(p.add(16)),
                        _mm256_loadu_ps(p.add(24)),
                    ];
                    let t0 = _mm256_unpacklo_ps(r[0], r[1]);
                    let t1 = _mm256_unpacklo_ps(r[2], r[3]);
                    let t2 = _mm256_unpackhi_ps(r[0], r[1]);
                    let t3 = _mm256_unpackhi_ps(r[2], r[3]);
                    [
                        W(_mm256_shuffle_ps::<0b01_00_01_00>(t0, t1)),
                        W(_mm256_shuffle_ps::<0b11_10_11_10>(t0, t1)),
                        W(_mm256_shuffle_ps::<0b01_00_01_00>(t2, t3)),
                        W(_mm256_shuffle_ps::<0b11_10_11_10>(t2, t3)),
                    ]
                }
            }
            /// `put4` for the lanes of `get4_paired`.
            #[inline(always)]
            pub fn put4_paired(c: &mut [[f32; 4]], v: [W; 4]) {
                let c = &mut c[..L];
                unsafe {
                    let p = c.as_mut_ptr() as *mut f32;
                    let t0 = _mm256_unpacklo_ps(v[0].0, v[1].0);
                    let t1 = _mm256_unpacklo_ps(v[2].0, v[3].0);
                    let t2 = _mm256_unpackhi_ps(v[0].0, v[1].0);
                    let t3 = _mm256_unpackhi_ps(v[2].0, v[3].0);
                    _mm256_storeu_ps(p, _mm256_shuffle_ps::<0b01_00_01_00>(t0, t1));
                    _mm256_storeu_ps(p.add(8), _mm256_shuffle_ps::<0b11_10_11_10>(t0, t1));
                    _mm256_storeu_ps(p.add(16), _mm256_shuffle_ps::<0b01_00_01_00>(t2, t3));
                    _mm256_storeu_ps(p.add(24), _mm256_shuffle_ps::<0b11_10_11_10>(t2, t3));
                }
            }
        }
    });
    quote! {
        /// The components of the L quaternions of `c`, one vector each.
        #[inline(always)]
        pub fn get4(c: &[[f32; 4]]) -> [W; 4] {
            let c = &c[..L];
            unsafe {
                let r = [#(#row4),*];
                let t0 = #lo(r[0], r[1]);
                let t1 = #lo(r[2], r[3]);
                let t2 = #hi(r[0], r[1]);
                let t3 = #hi(r[2], r[3]);
                [
                    W(#shuffle::<0b01_00_01_00>(t0, t1)),
                    W(#shuffle::<0b11_10_11_10>(t0, t1)),
                    W(#shuffle::<0b01_00_01_00>(t2, t3)),
                    W(#shuffle::<0b11_10_11_10>(t2, t3)),
                ]
            }
        }
        /// The L quaternions of `c` from the vectors of their components.
        #[inline(always)]
        pub fn put4(c: &mut [[f32; 4]], v: [W; 4]) {
            let c = &mut c[..L];
            unsafe {
                let t0 = #lo(v[0].0, v[1].0);
                let t1 = #lo(v[2].0, v[3].0);
                let t2 = #hi(v[0].0, v[1].0);
                let t3 = #hi(v[2].0, v[3].0);
                #(#stores4)*
            }
        }
        /// The components of the L 3-vectors of `c`, one vector each.
        #[inline(always)]
        pub fn get3(c: &[[f32; 3]]) -> [W; 3] {
            let c = &c[..L];
            let p = c.as_ptr() as *const f32;
            unsafe {
                let (r0, r1, r2) = (#r3a, #r3b, #r3c);
                let x = #shuffle::<0b10_00_11_00>(r0, #shuffle::<0b00_01_00_10>(r1, r2));
                let y = #shuffle::<0b10_00_10_00>(
                    #shuffle::<0b00_00_00_01>(r0, r1),
                    #shuffle::<0b00_10_00_11>(r1, r2),
                );
                let z = #shuffle::<0b10_00_10_00>(
                    #shuffle::<0b00_01_00_10>(r0, r1),
                    #shuffle::<0b00_11_00_00>(r2, r2),
                );
                [W(x), W(y), W(z)]
            }
        }
        /// The L 3-vectors of `c` from the vectors of their components.
        #[inline(always)]
        pub fn put3(c: &mut [[f32; 3]], v: [W; 3]) {
            let c = &mut c[..L];
            let p = c.as_mut_ptr() as *mut f32;
            unsafe {
                let (x, y, z) = (v[0].0, v[1].0, v[2].0);
                #(#v3)*
            }
        }
        #paired
    }
}

/// An index or offset as the code writes it (`4`, not `4usize`).
fn lit(n: usize) -> proc_macro2::Literal {
    proc_macro2::Literal::usize_unsuffixed(n)
}
