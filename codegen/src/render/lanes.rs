//! SSE2 code of a lane form ([`crate::lanes::LaneForm`]) as syn's syntax tree: the loads and
//! shuffles of its factor vectors, its products and sums, its sign flips, and around them the
//! scalar code of its deepest stage or, for a guarded form, its condition and rare arm.

use std::collections::BTreeMap;

use quote::quote;
use syn::{Expr, Stmt, UnOp};

use quatspec_core::graph::{Graph, Id};
use quatspec_core::layout::Layout;
use quatspec_core::model::{Param, Type};

use crate::lanes::{indices, Guard, LaneForm, Op, Source, Splat, Stage, Tree, Vector};
use crate::{ast, plan, render, Scalar};

impl LaneForm {
    /// The body of an `f32` function computing the form with SSE2, and what it costs: the
    /// scalar code of the deepest stage (if it is one of scalar code), then the vector code.
    pub fn sse2_body(&self, g: &Graph, params: &[Param], layout: Layout) -> (Vec<Stmt>, LaneOps) {
        let w = Writer {
            params,
            stages: &self.stages,
            care: self.care,
            stmts: Vec::new(),
            shuffles: BTreeMap::new(),
            loaded: BTreeMap::new(),
            flipped: BTreeMap::new(),
            splat_trees: &self.splats,
            splats: BTreeMap::new(),
            counter: 0,
            ops: LaneOps::default(),
        };
        match &self.guard {
            Some(guard) => self.guarded_body(guard, w, g, layout),
            None => self.plain_body(w, g, layout),
        }
    }

    /// The body of a form that is not guarded, and what it costs: the scalar code of the
    /// deepest stage, if it is not one of lanes, then the vector code of the other stages and of
    /// the results.
    fn plain_body(&self, mut w: Writer, g: &Graph, layout: Layout) -> (Vec<Stmt>, LaneOps) {
        let params = w.params;
        let mut body = vec![Stmt::Item(ast::item_use(&["core", "arch", "x86_64"], true))];
        let mut scalar_stage = false;
        for (level, stage) in self.stages.iter().enumerate() {
            match &stage.tree {
                Some(tree) => {
                    w.care = stage.care();
                    let v = w.tree(tree, [false; 4]);
                    w.loaded.insert(Source::Computed(level as u8), v);
                }
                None if level == 0 => {
                    let ids: Vec<Id> = stage.values.iter().map(|(id, _)| *id).collect();
                    let plan = plan::plan(g, &ids, params, layout, Scalar::F32);
                    let (pre, exprs) = render::scalar::parts(&plan, Scalar::F32);
                    let mut elems = vec![ast::float("0.0"); 4];
                    for (e, (_, lane)) in exprs.into_iter().zip(&stage.values) {
                        elems[*lane as usize] = e;
                    }
                    body.extend(pre);
                    let ty = ast::ty_array(ast::ty("f32"), 4);
                    body.push(ast::let_typed("computed", ty, ast::array(elems)));
                    scalar_stage = true;
                }
                None => panic!(
                    "quatspec-codegen: stage {level} of a lane form has no tree, and only the \
                     deepest may be scalar code"
                ),
            }
        }
        w.care = self.care;
        let v = w.tree(&self.tree, [false; 4]);
        // The scalar prelude reads or discards every parameter; without one, those not loaded
        // are discarded here.
        for (i, p) in params.iter().enumerate() {
            if !scalar_stage && !w.loaded.contains_key(&Source::Param(i as u16)) {
                body.push(ast::let_stmt(ast::pat_wild(), ast::var(&p.name)));
            }
        }
        let result = if self.care[3] {
            ast::var("out")
        } else {
            ast::array((0..3).map(|i| ast::index(ast::var("out"), i)).collect())
        };
        let ops = w.ops;
        body.extend(store(w.stmts, v, result));
        (body, ops)
    }

    /// The SSE2 body of a guarded form: the sums of four lanes that its splats need, the
    /// condition (scalar code reading those sums from lane 0), the rare arm as a call of the
    /// scalar code out of line, and the vector code of the likely arm. The rare arm returns a
    /// tuple, made an array by the caller: where it returned the array itself, the compiler
    /// had it write into the result's place, and the likely arm then stored its vector there
    /// and loaded it back before storing it where the caller wanted it.
    fn guarded_body(
        &self,
        guard: &Guard,
        mut w: Writer,
        g: &Graph,
        layout: Layout,
    ) -> (Vec<Stmt>, LaneOps) {
        let params = w.params;
        let mut sums = Vec::new();
        self.tree.vectors(&mut |v| {
            if let Some(s) = match v.0 {
                Source::Splat(id) => self.splats.get(&id),
                _ => None,
            } {
                s.sums(&mut sums);
            }
        });
        let bound: Vec<(Id, plan::Name)> = sums
            .iter()
            .enumerate()
            .map(|(k, s)| (s.id(), plan::Name::from(format!("simd_sum{k}"))))
            .collect();
        let vectors: Vec<String> = sums.iter().map(|s| w.splat(s)).collect();
        let cond = plan::plan_bound(g, &[guard.cond], params, layout, Scalar::F32, &bound);
        // The rare arm reads the parameters; the condition does not discard them.
        let (cstmts, cexpr) = render::scalar::condition(&cond, Scalar::F32);
        let mut stmts = std::mem::take(&mut w.stmts);
        for ((_, name), v) in bound.iter().zip(&vectors) {
            if cond.reads(name) {
                let lane0 = ast::call(ast::path(&["_mm_cvtss_f32"]), vec![ast::var(v)]);
                stmts.push(ast::let_stmt(ast::pat_var(name), lane0));
                w.ops.lane_sums_read += 1;
            }
        }
        stmts.extend(cstmts);
        // if cond { let values = cold_arm(..); return [values.0, .., values.3]; }
        let args = params.iter().map(|p| ast::var(&p.name)).collect();
        let call = ast::call(ast::var("cold_arm"), args);
        let values = (0..4).map(|i| ast::field(ast::var("values"), i)).collect();
        let rare = vec![
            ast::let_stmt(ast::pat_var("values"), call),
            ast::semi(ast::ret(ast::array(values))),
        ];
        stmts.push(ast::expr_stmt(ast::if_then(cexpr, rare)));
        let v = w.tree(&self.tree, [false; 4]);
        stmts.append(&mut w.stmts);
        let cold = plan::plan(g, &guard.then, params, layout, Scalar::F32);
        let mut attrs = render::out_of_line();
        attrs.extend(render::negated_comparison_allow(cold.negated_comparison()));
        if params.len() > 7 {
            attrs.push(ast::attr_list(
                "allow",
                quote! { clippy::too_many_arguments },
            ));
        }
        let (cold_stmts, cold_values) = render::scalar::parts(&cold, Scalar::F32);
        let sig = ast::Signature {
            public: false,
            name: "cold_arm",
            params: params
                .iter()
                .map(|p| (p.name.clone(), render::rust_type(p.ty, Scalar::F32)))
                .collect(),
            ret: ast::ty_tuple(vec![ast::ty("f32"); 4]),
        };
        let cold_fn = ast::item_fn(
            attrs,
            sig,
            ast::block(cold_stmts, ast::tuple(cold_values)).stmts,
        );
        let mut body = vec![
            Stmt::Item(ast::item_use(&["core", "arch", "x86_64"], true)),
            Stmt::Item(cold_fn),
        ];
        body.extend(store(stmts, v, ast::var("out")));
        (body, w.ops)
    }
}

/// What a lane form costs, as instructions.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LaneOps {
    pub shuffles: usize,
    pub products: usize,
    pub sums: usize,
    pub sign_flips: usize,
    pub divisions: usize,
    pub square_roots: usize,
    /// The sums of four lanes (`HSum`), two of `sums` each.
    pub lane_sums: usize,
    /// Of those, the ones the condition of a guarded form reads.
    pub lane_sums_read: usize,
    /// The 3-vector parameters set into vectors (`_mm_set_ps`, z twice).
    pub vec3_sets: usize,
}

impl LaneOps {
    /// The sentence of a function's doc that tells what its SSE2 body does and costs: for a
    /// guarded form (`guarded`: its likely arm) or not, whose results are a 3-vector (`vec3`)
    /// or a quaternion.
    pub fn doc(&self, guarded: bool, vec3: bool) -> String {
        let set = if self.vec3_sets > 0 {
            " A 3-vector operand is set into a vector with its z twice."
        } else {
            ""
        };
        if !guarded {
            let (what, how, after, loads) = if vec3 {
                (
                    "the three components are computed at once with SSE2, in three lanes of four",
                    "",
                    ", the fourth lane's value unread",
                    "loads",
                )
            } else {
                (
                    "the four components are computed at once with SSE2",
                    ", by `xorps` or by a product by ±1",
                    "",
                    "loads from",
                )
            };
            return format!(
                "On x86-64 {what} ({} shuffles, {} products, {} sums and differences, {} sign \
                 flips{how}){after}: the same products summed in the same order as the scalar \
                 form used elsewhere, so the same results, bit for bit (`codegen/src/lanes/`).\
                 {set} Its `unsafe` block is the {loads} and the store to `[f32; 4]` that SSE2 \
                 intrinsics take.",
                self.shuffles, self.products, self.sums, self.sign_flips
            );
        }
        let n =
            |k: usize, one: &str, many: &str| format!("{k} {}", if k == 1 { one } else { many });
        let sums = match (self.lane_sums, self.lane_sums_read) {
            (0, _) => String::new(),
            (k, read) => format!(
                ", {} in every lane (one shuffle to add each lane's partner, one to add the other \
                 pair){}",
                if k == 1 {
                    "the sum of four terms".to_string()
                } else {
                    format!("{k} sums of four terms")
                },
                match read {
                    0 => "",
                    1 if k == 1 => ", which the condition reads from the first lane",
                    _ => ", which the condition reads from the first lanes",
                }
            ),
        };
        format!(
            "On x86-64 the likely arm computes the four components at once with SSE2 ({}, {}, {}, \
             {}, {}, {}){sums}; the `unlikely` arm is the scalar code, out of line: the same \
             operations in the same order as the scalar form used elsewhere, so the same results, \
             bit for bit (`codegen/src/lanes/`). Its `unsafe` block is the loads from and the \
             store to `[f32; 4]` that SSE2 intrinsics take.",
            n(self.shuffles, "shuffle", "shuffles"),
            n(self.products, "product", "products"),
            n(self.sums, "sum or difference", "sums and differences"),
            n(self.square_roots, "square root", "square roots"),
            n(self.divisions, "division", "divisions"),
            n(self.sign_flips, "sign flip", "sign flips"),
        )
    }
}

/// `let mut out = [0.0f32; 4]; unsafe { stmts.. _mm_storeu_ps(out.as_mut_ptr(), v); } result`.
fn store(mut stmts: Vec<Stmt>, v: String, result: Expr) -> Vec<Stmt> {
    let ptr = ast::method(ast::var("out"), "as_mut_ptr", Vec::new());
    stmts.push(ast::semi(ast::call(
        ast::path(&["_mm_storeu_ps"]),
        vec![ptr, ast::var(&v)],
    )));
    vec![
        ast::let_mut("out", ast::repeat(ast::float("0.0f32"), 4)),
        ast::expr_stmt(ast::unsafe_block(stmts)),
        ast::expr_stmt(result),
    ]
}

/// `-x` for a float literal written `x`, as syn reads `-1.0`.
fn negative(x: &str) -> Expr {
    ast::unary(UnOp::Neg(Default::default()), ast::float(x))
}

/// The writer of a form's vector code: each vector a `let` of its own, named `simd0`, `simd1`,
/// .., made once however often it is read.
struct Writer<'a> {
    params: &'a [Param],
    stages: &'a [Stage],
    /// The lanes whose values the tree being written is for: the others' sign flips are left
    /// out, and they do not vote on a node's operation.
    care: [bool; 4],
    stmts: Vec<Stmt>,
    shuffles: BTreeMap<(Source, [u16; 4]), String>,
    loaded: BTreeMap<Source, String>,
    /// The sign flips made, by vector and mask.
    flipped: BTreeMap<(String, [bool; 4]), String>,
    /// The computations of the splats the form reads, by node.
    splat_trees: &'a BTreeMap<Id, Splat>,
    /// The splats computed, by node.
    splats: BTreeMap<Id, String>,
    counter: usize,
    ops: LaneOps,
}

impl Writer<'_> {
    /// `let simdN = value;`, and its name.
    fn bind(&mut self, value: Expr) -> String {
        let out = format!("simd{}", self.counter);
        self.counter += 1;
        self.stmts.push(ast::let_stmt(ast::pat_var(&out), value));
        out
    }

    /// `let simdN = f(args..);`, and its name.
    fn op(&mut self, f: &str, args: Vec<Expr>) -> String {
        self.bind(ast::call(ast::path(&[f]), args))
    }

    /// `f(a, b)` of two vectors.
    fn op2(&mut self, f: &str, a: &str, b: &str) -> String {
        self.op(f, vec![ast::var(a), ast::var(b)])
    }

    fn load(&mut self, src: Source) -> String {
        if let Some(v) = self.loaded.get(&src) {
            return v.clone();
        }
        let scalar_stage =
            |level: u8| level == 0 && self.stages.first().is_some_and(|s| s.tree.is_none());
        let (name, vec3) = match src {
            Source::Param(p) => {
                let param = &self.params[p as usize];
                (param.name.as_str(), param.ty == Type::Vec3)
            }
            Source::Computed(level) if scalar_stage(level) => ("computed", false),
            // A stage of lanes is in `loaded` before any tree reads it; a splat is no vector
            // to load.
            Source::Computed(_) | Source::Splat(_) => {
                panic!("quatspec-codegen: a lane form reads {src:?}, which nothing computed")
            }
        };
        let v = format!("{name}_v");
        // A 3-vector's lane 3 repeats its z: a value like the others, for the lane nothing
        // reads.
        self.ops.vec3_sets += usize::from(vec3);
        let value = if vec3 {
            let z = || ast::index(ast::var(name), 2);
            let lanes = vec![
                z(),
                z(),
                ast::index(ast::var(name), 1),
                ast::index(ast::var(name), 0),
            ];
            ast::call(ast::path(&["_mm_set_ps"]), lanes)
        } else {
            let ptr = ast::method(ast::var(name), "as_ptr", Vec::new());
            ast::call(ast::path(&["_mm_loadu_ps"]), vec![ptr])
        };
        self.stmts.push(ast::let_stmt(ast::pat_var(&v), value));
        self.loaded.insert(src, v.clone());
        v
    }

    /// The vector whose lane k is factor k of `v`.
    fn vector(&mut self, v: &Vector) -> String {
        if let Source::Splat(id) = v.0 {
            let trees = self.splat_trees;
            let s = trees.get(&id).unwrap_or_else(|| {
                panic!(
                    "quatspec-codegen: a lane form reads splat {} without its computation",
                    id.0
                )
            });
            return self.splat(s);
        }
        let Some(idx) = indices(v, self.stages) else {
            panic!("quatspec-codegen: a lane form reads a computed value its stage does not place")
        };
        let base = self.load(v.0);
        if idx == [0, 1, 2, 3] {
            return base;
        }
        if let Some(v) = self.shuffles.get(&(v.0, idx)) {
            return v.clone();
        }
        let out = self.shuffle(&base, idx);
        self.shuffles.insert((v.0, idx), out.clone());
        out
    }

    /// The vector whose lane k is lane `idx[k]` of `base`.
    fn shuffle(&mut self, base: &str, idx: [u16; 4]) -> String {
        // Two bits per lane, lane 3 first: `0b11_11_11_11` broadcasts element 3.
        let [i0, i1, i2, i3] = idx;
        let imm = ast::int_written(&format!("0b{i3:02b}_{i2:02b}_{i1:02b}_{i0:02b}"));
        let value = ast::call_generic("_mm_shuffle_ps", imm, vec![ast::var(base), ast::var(base)]);
        self.ops.shuffles += 1;
        self.bind(value)
    }

    /// The vector of splat `s` in all four lanes, computed once.
    fn splat(&mut self, s: &Splat) -> String {
        if let Some(v) = self.splats.get(&s.id()) {
            return v.clone();
        }
        let out = match s {
            Splat::Sum(_, h) => {
                let terms = self.tree(&h.terms, [false; 4]);
                let swapped = self.shuffle(&terms, h.partner);
                let pairs = self.op2("_mm_add_ps", &terms, &swapped);
                // Each lane takes the other pair's sum (from its lowest lane).
                let other = [0u16, 1, 2, 3].map(|k| {
                    (0..4u16)
                        .find(|&m| m != k && m != h.partner[k as usize])
                        .unwrap_or(0)
                });
                let crossed = self.shuffle(&pairs, other);
                self.ops.sums += 2;
                self.ops.lane_sums += 1;
                self.op2("_mm_add_ps", &pairs, &crossed)
            }
            Splat::Const(_, c) => {
                let text = format!("{:?}", c.abs());
                let lit = if c.is_sign_negative() {
                    negative(&text)
                } else {
                    ast::float(&text)
                };
                self.op("_mm_set1_ps", vec![lit])
            }
            Splat::Sqrt(_, a) => {
                let a = self.splat(a);
                self.ops.square_roots += 1;
                self.op("_mm_sqrt_ps", vec![ast::var(&a)])
            }
            Splat::Neg(_, a) => {
                let a = self.splat(a);
                self.ops.sign_flips += 1;
                let sign = ast::call(ast::path(&["_mm_set1_ps"]), vec![negative("0.0")]);
                self.op("_mm_xor_ps", vec![ast::var(&a), sign])
            }
            Splat::Bin(_, op, a, b) => {
                let (x, y) = (self.splat(a), self.splat(b));
                match op {
                    Op::Add | Op::Sub => self.ops.sums += 1,
                    Op::Mul => self.ops.products += 1,
                    Op::Div => self.ops.divisions += 1,
                }
                let f = match op {
                    Op::Add => "_mm_add_ps",
                    Op::Sub => "_mm_sub_ps",
                    Op::Mul => "_mm_mul_ps",
                    Op::Div => "_mm_div_ps",
                };
                self.op2(f, &x, &y)
            }
        };
        self.splats.insert(s.id(), out.clone());
        out
    }

    /// `v` with the sign bit of the lanes in `mask` flipped (itself if none), once per vector
    /// and mask however often it is asked for: by `xorps`, or, for a vector of a parameter
    /// (`param`) in a form of parameters only, as the product by ±1 (-x = (-1) x exactly, NaN
    /// aside). `xorps` takes one cycle but may run on the port that every shuffle needs, and a
    /// form of parameters only waits for nothing but its shuffles: there a product, which runs
    /// beside them, is faster. Where computed values come after a call (`step`), the products
    /// after it are on the path to the result, and the flips by product are slower: `xorps`
    /// there.
    fn flip(&mut self, v: String, mask: [bool; 4], param: bool) -> String {
        let mask = and(mask, self.care);
        if !mask.iter().any(|&m| m) {
            return v;
        }
        let by_product = param && self.stages.is_empty();
        if let Some(f) = self.flipped.get(&(v.clone(), mask)) {
            return f.clone();
        }
        let lit = |m: bool| match (m, by_product) {
            (true, true) => negative("1.0"),
            (false, true) => ast::float("1.0"),
            (true, false) => negative("0.0"),
            (false, false) => ast::float("0.0"),
        };
        // `_mm_set_ps` takes the lanes from the highest down.
        let [m0, m1, m2, m3] = mask.map(lit);
        let signs = ast::call(ast::path(&["_mm_set_ps"]), vec![m3, m2, m1, m0]);
        let f = if by_product {
            "_mm_mul_ps"
        } else {
            "_mm_xor_ps"
        };
        let out = self.op(f, vec![ast::var(&v), signs]);
        self.ops.sign_flips += 1;
        self.flipped.insert((v, mask), out.clone());
        out
    }

    /// The value of `t` with the lanes in `extra` negated.
    ///
    /// A product's negation goes to one of its factor vectors ((-x) y = -(x y), bit for bit),
    /// preferably one from a parameter: that one is loaded on entry, so its sign flip runs
    /// while the computed values are still on their way, instead of after the product on the
    /// path to the result. A sum's negation stays after it: -(x + y) and (-x) + (-y) differ in
    /// the sign of a zero result. A right operand's negation joins the sign flip its parent
    /// needs where lanes differ in their operation (x - (-y) = x + y), so the two cost one
    /// `xorps` or none.
    fn tree(&mut self, t: &Tree, extra: [bool; 4]) -> String {
        match t {
            Tree::Leaf {
                x, y: None, neg, ..
            } => {
                let v = self.vector(x);
                self.flip(v, xor(*neg, extra), matches!(x.0, Source::Param(_)))
            }
            Tree::Leaf {
                x,
                y: Some(y),
                div,
                neg,
            } => {
                let mask = and(xor(*neg, extra), self.care);
                let (mut a, mut b) = (self.vector(x), self.vector(y));
                let flipped = |w: &Self, v: &String| w.flipped.contains_key(&(v.clone(), mask));
                let param = |v: &Vector| matches!(v.0, Source::Param(_));
                // The factor already flipped so, else one from a parameter, else the first.
                let second = !flipped(self, &a) && (flipped(self, &b) || (param(y) && !param(x)));
                if second {
                    b = self.flip(b, mask, param(y));
                } else {
                    a = self.flip(a, mask, param(x));
                }
                if *div {
                    self.ops.divisions += 1;
                    self.op2("_mm_div_ps", &a, &b)
                } else {
                    self.ops.products += 1;
                    self.op2("_mm_mul_ps", &a, &b)
                }
            }
            Tree::Bin { l, r, sub, neg } => {
                let a = self.tree(l, [false; 4]);
                // One operation for all lanes; the others get the right operand's sign flipped
                // (x - y = x + (-y), x + y = x - (-y)). Taken with the operand's own negation,
                // lane k subtracts the operand's unnegated value where `sub` and `neg` differ:
                // the operation most lanes then need leaves the fewest lanes to flip.
                let wants = and(xor(*sub, r.neg()), self.care);
                let cared = self.care.iter().filter(|&&c| c).count();
                let as_sub = 2 * wants.iter().filter(|&&s| s).count() > cared;
                let b = self.tree(r, sub.map(|s| s != as_sub));
                self.ops.sums += 1;
                let v = if as_sub {
                    self.op2("_mm_sub_ps", &a, &b)
                } else {
                    self.op2("_mm_add_ps", &a, &b)
                };
                self.flip(v, xor(*neg, extra), false)
            }
        }
    }
}

/// Lane by lane, a != b.
fn xor(a: [bool; 4], b: [bool; 4]) -> [bool; 4] {
    [a[0] != b[0], a[1] != b[1], a[2] != b[2], a[3] != b[3]]
}

/// Lane by lane, a and b.
fn and(a: [bool; 4], b: [bool; 4]) -> [bool; 4] {
    [a[0] && b[0], a[1] && b[1], a[2] && b[2], a[3] && b[3]]
}
