//! Open-range tests: `x > lo & x < hi` for constant bounds that a test on the bits decides in
//! one unsigned comparison.

use quatspec_core::graph::{Id, Node};
use quatspec_core::model::CmpOp;

use super::Planner;
use crate::Scalar;

impl Planner<'_> {
    /// `x > lo && x < hi` (either comparison written either way round, in either order) for a
    /// non-constant x and constants 0 <= lo < hi < ∞ of the scalar type: `(x, lo, hi)`.
    ///
    /// For such bounds the test is one unsigned comparison of the bits (`PExpr::InRange`),
    /// where two float comparisons take two comparisons and two jumps. Non-negative floats
    /// order as their bits do, and every other x (negative, -0, NaN of either sign) has bits
    /// outside the range: at least 0x8000_0000 (sign set) or above those of ∞. The bounds are
    /// taken at the values the code computes (`Constants`): lo is +0 or positive, hi finite
    /// and at least two floats above lo (so that hi's bits less lo's, less one, is at least 1,
    /// and no subtraction of the test wraps).
    pub(super) fn open_range(&self, id: Id) -> Option<(Id, Id, Id)> {
        let Node::And(a, b) = self.g.node(id) else {
            return None;
        };
        // A comparison of x with a constant as (x, bound, is a lower bound).
        let bound = |c: Id| -> Option<(Id, Id, bool)> {
            let (op, l, r) = match self.g.node(c) {
                Node::Cmp(op, l, r) => (*op, *l, *r),
                _ => return None,
            };
            match (op, self.is_constant(l), self.is_constant(r)) {
                (CmpOp::Gt, false, true) => Some((l, r, true)),
                (CmpOp::Lt, true, false) => Some((r, l, true)),
                (CmpOp::Lt, false, true) => Some((l, r, false)),
                (CmpOp::Gt, true, false) => Some((r, l, false)),
                _ => None,
            }
        };
        let ((x1, b1, low1), (x2, b2, low2)) = (bound(*a)?, bound(*b)?);
        if x1 != x2 || low1 == low2 {
            return None;
        }
        let (lo, hi) = if low1 { (b1, b2) } else { (b2, b1) };
        let (l, h) = (self.constant_value(lo)?, self.constant_value(hi)?);
        let bits = |v: f64| match self.scalar {
            Scalar::F32 => u64::from((v as f32).to_bits()),
            Scalar::F64 => v.to_bits(),
        };
        let non_negative = |v: f64| v.is_finite() && v.is_sign_positive();
        let apart = bits(h).checked_sub(bits(l)).is_some_and(|d| d >= 2);
        (non_negative(l) && non_negative(h) && apart).then_some((x1, lo, hi))
    }

    /// The comparisons an open-range test counts, as `&` of its two comparisons would: its
    /// own, and each comparison's not bound already.
    pub(super) fn comparisons_of_range(&self, id: Id) -> usize {
        let Node::And(a, b) = self.g.node(id) else {
            return 0;
        };
        1 + usize::from(!self.bound(*a)) + usize::from(!self.bound(*b))
    }
}
