//! Lane forms: four results computed four lanes at a time (SSE2), when they are one tree.
//!
//! A function whose four results (a quaternion, in storage order) are the same tree of sums
//! and differences, with leaves that are products of two quaternion parameters' components,
//! is a *lane form*: each leaf position is one vector product of two shuffled parameters, and
//! each node one vector sum or difference. The Hamilton product is one: scalar code compiled
//! from its four sums needs eleven shuffles, since where one lane subtracts while another adds
//! the compiler blends both results (SSE2 has no `addsubps`); the lane form needs one shuffle
//! per factor vector and flips signs with `xorps`.
//!
//! The lane form computes what the scalar code computes, bit for bit: the same products of the
//! same operands (a product's operands may swap: `x * y = y * x`), summed in the same tree, and
//! where lanes differ in a node's operation, `x - y` is computed as `x + (-y)` (the definition
//! of subtraction in IEEE 754) or `x + y` as `x - (-y)`, the negation by flipping the sign bit.
//! Negations in the tree become sign flips of the lanes they apply to. (NaN results may differ
//! in their sign bit, which nothing defines.)

use std::collections::BTreeMap;

use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

use quatspec_core::graph::{Graph, Id, Node};
use quatspec_core::model::{Param, Type};

/// A component of a parameter: (parameter, storage index).
type Input = (u16, u16);

/// One lane's tree.
enum Lane {
    Mul(Input, Input),
    Add(Box<Lane>, Box<Lane>),
    Sub(Box<Lane>, Box<Lane>),
    Neg(Box<Lane>),
}

/// The four lanes' trees merged: per node, which lanes negate its value.
enum Tree {
    /// A product of two factor vectors, each a shuffle of one parameter.
    Leaf {
        x: (u16, [u16; 4]),
        y: (u16, [u16; 4]),
        neg: [bool; 4],
    },
    /// `l + r` in the lanes where `sub` is false, `l - r` where it is true.
    Bin {
        l: Box<Tree>,
        r: Box<Tree>,
        sub: [bool; 4],
        neg: [bool; 4],
    },
}

/// What a lane form costs, as instructions.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LaneOps {
    pub shuffles: usize,
    pub products: usize,
    pub sums: usize,
    pub sign_flips: usize,
}

/// A function's results as one tree over four lanes.
pub struct LaneForm {
    tree: Tree,
}

fn lane(g: &Graph, id: Id, params: &[Param], depth: usize) -> Option<Lane> {
    // The trees of interest are small; a deep one is not a lane form worth the shuffles.
    if depth > 8 {
        return None;
    }
    // A component, possibly negated: (-x) y = -(x y), bit for bit.
    let input = |mut id: Id| {
        let mut neg = false;
        while let Node::Neg(inner) = g.node(id) {
            neg = !neg;
            id = *inner;
        }
        match g.node(id) {
            Node::Input { param, index } if params.get(*param as usize)?.ty == Type::Quat => {
                Some(((*param, *index), neg))
            }
            _ => None,
        }
    };
    let sub = |a: Id| lane(g, a, params, depth + 1).map(Box::new);
    Some(match g.node(id) {
        Node::Mul(a, b) => {
            let ((x, nx), (y, ny)) = (input(*a)?, input(*b)?);
            let m = Lane::Mul(x, y);
            if nx != ny {
                Lane::Neg(Box::new(m))
            } else {
                m
            }
        }
        Node::Add(a, b) => Lane::Add(sub(*a)?, sub(*b)?),
        Node::Sub(a, b) => Lane::Sub(sub(*a)?, sub(*b)?),
        Node::Neg(a) => Lane::Neg(sub(*a)?),
        _ => return None,
    })
}

/// Strips the negations around a lane's node: the node and whether its value is negated.
fn strip(mut l: &Lane) -> (&Lane, bool) {
    let mut neg = false;
    while let Lane::Neg(inner) = l {
        neg = !neg;
        l = inner;
    }
    (l, neg)
}

fn merge(lanes: [&Lane; 4]) -> Option<Tree> {
    let stripped = lanes.map(strip);
    let neg = stripped.map(|(_, n)| n);
    let nodes = stripped.map(|(l, _)| l);
    match nodes[0] {
        Lane::Mul(x0, y0) => {
            let (px, py) = (x0.0, y0.0);
            let mut x = [0u16; 4];
            let mut y = [0u16; 4];
            for (k, node) in nodes.iter().enumerate() {
                let Lane::Mul(a, b) = node else { return None };
                // x * y = y * x: take each lane's factors in the order of lane 0's parameters.
                let (a, b) = if (a.0, b.0) == (px, py) {
                    (a, b)
                } else if (b.0, a.0) == (px, py) {
                    (b, a)
                } else {
                    return None;
                };
                x[k] = a.1;
                y[k] = b.1;
            }
            Some(Tree::Leaf {
                x: (px, x),
                y: (py, y),
                neg,
            })
        }
        Lane::Add(..) | Lane::Sub(..) => {
            let mut sub = [false; 4];
            let mut ls: Vec<&Lane> = Vec::new();
            let mut rs: Vec<&Lane> = Vec::new();
            for (k, node) in nodes.iter().enumerate() {
                let (l, r, s) = match node {
                    Lane::Add(l, r) => (l, r, false),
                    Lane::Sub(l, r) => (l, r, true),
                    _ => return None,
                };
                sub[k] = s;
                ls.push(l);
                rs.push(r);
            }
            let l = merge([ls[0], ls[1], ls[2], ls[3]])?;
            let r = merge([rs[0], rs[1], rs[2], rs[3]])?;
            Some(Tree::Bin {
                l: Box::new(l),
                r: Box::new(r),
                sub,
                neg,
            })
        }
        Lane::Neg(_) => None,
    }
}

/// The lane form of `outputs`, if the four are one tree with at least two products.
pub fn recognize(g: &Graph, outputs: &[Id], params: &[Param]) -> Option<LaneForm> {
    if outputs.len() != 4 {
        return None;
    }
    let lanes: Vec<Lane> = outputs
        .iter()
        .map(|&o| lane(g, o, params, 0))
        .collect::<Option<_>>()?;
    let tree = merge([&lanes[0], &lanes[1], &lanes[2], &lanes[3]])?;
    matches!(tree, Tree::Bin { .. }).then_some(LaneForm { tree })
}

struct Writer<'a> {
    params: &'a [Param],
    stmts: Vec<TokenStream>,
    shuffles: BTreeMap<(u16, [u16; 4]), Ident>,
    loaded: BTreeMap<u16, Ident>,
    counter: usize,
    ops: LaneOps,
}

impl Writer<'_> {
    fn fresh(&mut self) -> Ident {
        let id = format_ident!("v{}", self.counter);
        self.counter += 1;
        id
    }

    fn load(&mut self, p: u16) -> Ident {
        if let Some(v) = self.loaded.get(&p) {
            return v.clone();
        }
        let name = format_ident!("{}", self.params[p as usize].name);
        let v = format_ident!("{}_v", self.params[p as usize].name);
        self.stmts
            .push(quote! { let #v = _mm_loadu_ps(#name.as_ptr()); });
        self.loaded.insert(p, v.clone());
        v
    }

    /// The vector whose lane k is component `idx[k]` of parameter `p`.
    fn factor(&mut self, (p, idx): (u16, [u16; 4])) -> Ident {
        let base = self.load(p);
        if idx == [0, 1, 2, 3] {
            return base;
        }
        if let Some(v) = self.shuffles.get(&(p, idx)) {
            return v.clone();
        }
        // Two bits per lane, lane 3 first: `0b11_11_11_11` broadcasts component 3.
        let [i0, i1, i2, i3] = idx;
        let imm = syn::LitInt::new(
            &format!("0b{i3:02b}_{i2:02b}_{i1:02b}_{i0:02b}"),
            proc_macro2::Span::call_site(),
        );
        let v = self.fresh();
        self.stmts
            .push(quote! { let #v = _mm_shuffle_ps::<#imm>(#base, #base); });
        self.ops.shuffles += 1;
        self.shuffles.insert((p, idx), v.clone());
        v
    }

    /// `v` with the sign bit of the lanes in `mask` flipped (itself if none).
    fn flip(&mut self, v: Ident, mask: [bool; 4]) -> Ident {
        if !mask.iter().any(|&m| m) {
            return v;
        }
        let lit = |m: bool| {
            if m {
                quote! { -0.0 }
            } else {
                quote! { 0.0 }
            }
        };
        // `_mm_set_ps` takes the lanes from the highest down.
        let [m0, m1, m2, m3] = mask.map(lit);
        let out = self.fresh();
        self.stmts
            .push(quote! { let #out = _mm_xor_ps(#v, _mm_set_ps(#m3, #m2, #m1, #m0)); });
        self.ops.sign_flips += 1;
        out
    }

    fn tree(&mut self, t: &Tree) -> Ident {
        match t {
            Tree::Leaf { x, y, neg } => {
                let (a, b) = (self.factor(*x), self.factor(*y));
                let v = self.fresh();
                self.stmts.push(quote! { let #v = _mm_mul_ps(#a, #b); });
                self.ops.products += 1;
                self.flip(v, *neg)
            }
            Tree::Bin { l, r, sub, neg } => {
                let a = self.tree(l);
                let b = self.tree(r);
                // One operation for all lanes: the one most lanes have; the others get the
                // right operand's sign flipped (x - y = x + (-y), x + y = x - (-y)).
                let subs = sub.iter().filter(|&&s| s).count();
                let as_sub = subs > 2;
                let b = self.flip(b, sub.map(|s| s != as_sub));
                let v = self.fresh();
                self.stmts.push(if as_sub {
                    quote! { let #v = _mm_sub_ps(#a, #b); }
                } else {
                    quote! { let #v = _mm_add_ps(#a, #b); }
                });
                self.ops.sums += 1;
                self.flip(v, *neg)
            }
        }
    }
}

impl LaneForm {
    /// The body of an `f32` function computing the form with SSE2, and what it costs.
    pub fn sse2_body(&self, params: &[Param]) -> (TokenStream, LaneOps) {
        let mut w = Writer {
            params,
            stmts: Vec::new(),
            shuffles: BTreeMap::new(),
            loaded: BTreeMap::new(),
            counter: 0,
            ops: LaneOps::default(),
        };
        let v = w.tree(&self.tree);
        let stmts = w.stmts;
        let unused: Vec<TokenStream> = params
            .iter()
            .enumerate()
            .filter(|(i, _)| !w.loaded.contains_key(&(*i as u16)))
            .map(|(_, p)| {
                let n = format_ident!("{}", p.name);
                quote! { let _ = #n; }
            })
            .collect();
        let body = quote! {
            use core::arch::x86_64::*;
            #(#unused)*
            let mut out = [0.0f32; 4];
            unsafe {
                #(#stmts)*
                _mm_storeu_ps(out.as_mut_ptr(), #v);
            }
            out
        };
        (body, w.ops)
    }
}
