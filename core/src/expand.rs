//! Expansion: an entry of the typed model, for one layout, becomes one scalar expression per
//! output component over the input components.
//!
//! Values are held in mathematical order (`(s, x, y, z)`); the layout is applied only where a
//! parameter is read and where the result is stored.

use crate::graph::{Graph, Id};
use crate::layout::Layout;
use crate::model::*;
use crate::rational::Rational;

/// A value during expansion: node ids in mathematical order.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    S(Id),
    V([Id; 3]),
    R([Id; 3]),
    Q([Id; 4]),
    M3([[Id; 3]; 3]),
    M4([[Id; 4]; 4]),
    B(Id),
}

impl Value {
    /// The components in mathematical order (row-major for matrices).
    pub fn flat(&self) -> Vec<Id> {
        match self {
            Value::S(a) | Value::B(a) => vec![*a],
            Value::V(v) | Value::R(v) => v.to_vec(),
            Value::Q(q) => q.to_vec(),
            Value::M3(m) => m.iter().flatten().copied().collect(),
            Value::M4(m) => m.iter().flatten().copied().collect(),
        }
    }

    /// Rebuilds a value of the same shape from components.
    pub fn with_flat(&self, ids: &[Id]) -> Value {
        let a3 = |o: usize| [ids[o], ids[o + 1], ids[o + 2]];
        match self {
            Value::S(_) => Value::S(ids[0]),
            Value::B(_) => Value::B(ids[0]),
            Value::V(_) => Value::V(a3(0)),
            Value::R(_) => Value::R(a3(0)),
            Value::Q(_) => Value::Q([ids[0], ids[1], ids[2], ids[3]]),
            Value::M3(_) => Value::M3([a3(0), a3(3), a3(6)]),
            Value::M4(_) => {
                let r = |o: usize| [ids[o], ids[o + 1], ids[o + 2], ids[o + 3]];
                Value::M4([r(0), r(4), r(8), r(12)])
            }
        }
    }

    fn scalar(&self) -> Id {
        match self {
            Value::S(a) | Value::B(a) => *a,
            other => other.flat()[0],
        }
    }
}

/// The expansion of one entry for one layout.
#[derive(Clone, Debug)]
pub struct Expanded {
    pub layout: Layout,
    pub graph: Graph,
    /// The result components in storage order (row-major, layout order for Mat4).
    pub outputs: Vec<Id>,
}

/// The input value of a parameter, reading storage through the layout.
pub fn param_value(g: &mut Graph, layout: Layout, index: usize, ty: Type) -> Value {
    match ty {
        Type::Scalar => Value::S(g.input(index, 0)),
        Type::Bool => Value::B(g.input(index, 0)),
        Type::Vec3 => Value::V([g.input(index, 0), g.input(index, 1), g.input(index, 2)]),
        Type::Row3 => Value::R([g.input(index, 0), g.input(index, 1), g.input(index, 2)]),
        Type::Quat => {
            let q: Vec<Id> = (0..4)
                .map(|c| g.input(index, layout.storage_of(c)))
                .collect();
            Value::Q([q[0], q[1], q[2], q[3]])
        }
        Type::Mat3 => {
            let mut m = [[Id(0); 3]; 3];
            for (i, row) in m.iter_mut().enumerate() {
                for (j, e) in row.iter_mut().enumerate() {
                    *e = g.input(index, i * 3 + j);
                }
            }
            Value::M3(m)
        }
        Type::Mat4 => {
            let mut m = [[Id(0); 4]; 4];
            for (i, row) in m.iter_mut().enumerate() {
                for (j, e) in row.iter_mut().enumerate() {
                    *e = g.input(index, layout.storage_of(i) * 4 + layout.storage_of(j));
                }
            }
            Value::M4(m)
        }
    }
}

/// The components of a value in storage order.
pub fn store(layout: Layout, v: &Value) -> Vec<Id> {
    match v {
        Value::Q(q) => (0..4).map(|i| q[layout.component_at(i)]).collect(),
        Value::M4(m) => {
            let mut out = Vec::with_capacity(16);
            for i in 0..4 {
                for j in 0..4 {
                    out.push(m[layout.component_at(i)][layout.component_at(j)]);
                }
            }
            out
        }
        other => other.flat(),
    }
}

/// Expands the generated function of entry `idx` of `spec` for `layout`: the body of its
/// implementation where it has one ([`Spec::effective`]), else its own.
pub fn expand_entry(spec: &Spec, idx: usize, layout: Layout) -> Expanded {
    expand_body(spec, spec.effective(idx), layout)
}

/// Expands entry `idx`'s own body for `layout`: for a public entry with an implementation, its
/// definition.
pub fn expand_body(spec: &Spec, idx: usize, layout: Layout) -> Expanded {
    expand_with(spec, idx, layout, &spec.entries[idx].body)
}

/// Expands an expression in the parameter scope of entry `idx` (its body, a claim or a guard).
pub fn expand_with(spec: &Spec, idx: usize, layout: Layout, expr: &TExpr) -> Expanded {
    let e = &spec.entries[idx];
    let mut g = Graph::new();
    let args: Vec<Value> = e
        .params
        .iter()
        .enumerate()
        .map(|(i, p)| param_value(&mut g, layout, i, p.ty))
        .collect();
    let mut x = Expander {
        spec,
        g: &mut g,
        vars: crate::diff::VARIABLES,
    };
    let v = x.eval_in(idx, args, expr);
    let outputs = store(layout, &v);
    Expanded {
        layout,
        graph: g,
        outputs,
    }
}

/// Expands entry `idx`'s function with its Jacobians (`#[jacobians(..)]`) into one graph: the
/// outputs are the value's components, then those of `jacobian(f(..), p)` for each parameter
/// `p` named, in order, each in storage order; with the type of each part. A Jacobian with an
/// implementation (`#[implements_jacobian(f, p)]`) is that entry's body, which the audit proves
/// equal to the derived one, and so is the value where an entry gives it
/// (`#[jacobians_value(f)]`).
pub fn expand_with_jacobians(spec: &Spec, idx: usize, layout: Layout) -> (Expanded, Vec<Type>) {
    let e = &spec.entries[idx];
    let local = |i: usize| TExpr {
        ty: e.params[i].ty,
        pos: e.pos,
        kind: TKind::Local(i),
    };
    let call = TExpr {
        ty: e.ret,
        pos: e.pos,
        kind: TKind::Call(idx, (0..e.params.len()).map(local).collect()),
    };
    let mut types = vec![e.ret];
    let value = match e.jacobians_value {
        Some(v) => TExpr {
            ty: e.ret,
            pos: e.pos,
            kind: TKind::Call(v, (0..e.params.len()).map(local).collect()),
        },
        None => call.clone(),
    };
    let mut exprs = vec![value];
    for &p in &e.jacobians {
        let ty = e
            .ret
            .jacobian(e.params[p].ty)
            .unwrap_or_else(|| panic!("expansion: `{}` has a Jacobian the check refuses", e.name));
        types.push(ty);
        let by_entry = e.jacobian_implementations.iter().find(|(q, _)| *q == p);
        let kind = match by_entry {
            Some(&(_, j)) => TKind::Call(j, (0..e.params.len()).map(local).collect()),
            None => TKind::Builtin(Builtin::Jacobian, vec![call.clone(), local(p)]),
        };
        exprs.push(TExpr {
            ty,
            pos: e.pos,
            kind,
        });
    }
    let with: Vec<(usize, &TExpr)> = exprs.iter().map(|x| (idx, x)).collect();
    let (graph, outs) = expand_many(spec, layout, &with);
    let expanded = Expanded {
        layout,
        graph,
        outputs: outs.concat(),
    };
    (expanded, types)
}

/// Expands several expressions into one graph over the same inputs, so that equal
/// subexpressions of different expressions are one node: each `(idx, expr)` is evaluated in the
/// scope of entry `idx`, and the entries take parameters of the same types (an entry and its
/// claims, or a definition and its implementation). Returns the graph and each expression's
/// outputs in storage order.
pub fn expand_many(
    spec: &Spec,
    layout: Layout,
    exprs: &[(usize, &TExpr)],
) -> (Graph, Vec<Vec<Id>>) {
    let mut g = Graph::new();
    let Some(&(first, _)) = exprs.first() else {
        return (g, Vec::new());
    };
    let args: Vec<Value> = spec.entries[first]
        .params
        .iter()
        .enumerate()
        .map(|(i, p)| param_value(&mut g, layout, i, p.ty))
        .collect();
    let mut outs = Vec::new();
    for &(idx, expr) in exprs {
        let mut x = Expander {
            spec,
            g: &mut g,
            vars: crate::diff::VARIABLES,
        };
        let v = x.eval_in(idx, args.clone(), expr);
        outs.push(store(layout, &v));
    }
    (g, outs)
}

struct Expander<'a> {
    spec: &'a Spec,
    g: &'a mut Graph,
    /// The parameter index of the variables the next `jacobian` takes ([`crate::diff`]).
    vars: u16,
}

fn zip3<T>(mut f: impl FnMut(usize) -> T) -> [T; 3] {
    [f(0), f(1), f(2)]
}

impl Expander<'_> {
    fn eval_in(&mut self, idx: usize, args: Vec<Value>, expr: &TExpr) -> Value {
        let entry = &self.spec.entries[idx];
        let mut env: Vec<Option<Value>> = vec![None; entry.locals.len()];
        for (i, a) in args.into_iter().enumerate() {
            env[i] = Some(a);
        }
        self.eval(&mut env, expr)
    }

    fn map(&mut self, v: &Value, f: impl Fn(&mut Graph, Id) -> Id) -> Value {
        let ids: Vec<Id> = v.flat().into_iter().map(|i| f(self.g, i)).collect();
        v.with_flat(&ids)
    }

    fn zip(&mut self, a: &Value, b: &Value, f: impl Fn(&mut Graph, Id, Id) -> Id) -> Value {
        let ids: Vec<Id> = a
            .flat()
            .into_iter()
            .zip(b.flat())
            .map(|(x, y)| f(self.g, x, y))
            .collect();
        a.with_flat(&ids)
    }

    /// Sum of products, folded left to right: `a0 b0 + a1 b1 + ..`.
    fn dot(&mut self, a: &[Id], b: &[Id]) -> Id {
        let mut acc = self.g.mul(a[0], b[0]);
        for k in 1..a.len() {
            let p = self.g.mul(a[k], b[k]);
            acc = self.g.add(acc, p);
        }
        acc
    }

    fn eval(&mut self, env: &mut Vec<Option<Value>>, e: &TExpr) -> Value {
        match &e.kind {
            TKind::Num(r) => Value::S(self.g.constant(*r)),
            TKind::Local(slot) => env[*slot].clone().unwrap_or_else(|| {
                panic!(
                    "expansion: local slot {slot} read before it is bound (line {})",
                    e.pos.line
                )
            }),
            TKind::Neg(x) => {
                let v = self.eval(env, x);
                self.map(&v, |g, a| g.neg(a))
            }
            TKind::Add(a, b) => {
                let (x, y) = (self.eval(env, a), self.eval(env, b));
                self.zip(&x, &y, |g, p, q| g.add(p, q))
            }
            TKind::Sub(a, b) => {
                let (x, y) = (self.eval(env, a), self.eval(env, b));
                self.zip(&x, &y, |g, p, q| g.sub(p, q))
            }
            TKind::ScalarMat {
                sub,
                scalar_left,
                s,
                m,
            } => {
                let s = self.eval(env, s).scalar();
                let mv = self.eval(env, m);
                let n = if matches!(mv, Value::M3(_)) { 3 } else { 4 };
                let flat = mv.flat();
                let mut out = Vec::with_capacity(flat.len());
                for (k, &x) in flat.iter().enumerate() {
                    let diag = k / n == k % n;
                    out.push(match (diag, *sub, *scalar_left) {
                        (true, false, true) => self.g.add(s, x),
                        (true, false, false) => self.g.add(x, s),
                        (true, true, true) => self.g.sub(s, x),
                        (true, true, false) => self.g.sub(x, s),
                        (false, true, true) => self.g.neg(x),
                        (false, _, _) => x,
                    });
                }
                mv.with_flat(&out)
            }
            TKind::Scale { scalar_left, s, x } => {
                let (sv, xv) = if *scalar_left {
                    let sv = self.eval(env, s);
                    (sv, self.eval(env, x))
                } else {
                    let xv = self.eval(env, x);
                    (self.eval(env, s), xv)
                };
                let s = sv.scalar();
                let left = *scalar_left;
                self.map(&xv, |g, a| if left { g.mul(s, a) } else { g.mul(a, s) })
            }
            TKind::Div(a, b) => {
                let x = self.eval(env, a);
                let d = self.eval(env, b).scalar();
                self.map(&x, |g, p| g.div(p, d))
            }
            TKind::Product(a, b) => {
                let (x, y) = (self.eval(env, a), self.eval(env, b));
                self.product(&x, &y)
            }
            TKind::Cmp(op, a, b) => {
                let (x, y) = (self.eval(env, a).scalar(), self.eval(env, b).scalar());
                Value::B(self.g.cmp(*op, x, y))
            }
            TKind::And(a, b) => {
                let (x, y) = (self.eval(env, a).scalar(), self.eval(env, b).scalar());
                Value::B(self.g.and(x, y))
            }
            TKind::Or(a, b) => {
                let (x, y) = (self.eval(env, a).scalar(), self.eval(env, b).scalar());
                Value::B(self.g.or(x, y))
            }
            TKind::Not(a) => {
                let x = self.eval(env, a).scalar();
                Value::B(self.g.not(x))
            }
            TKind::Builtin(Builtin::Jacobian, args) => self.jacobian(env, &args[0], &args[1]),
            TKind::Builtin(bi, args) => {
                let vals: Vec<Value> = args.iter().map(|a| self.eval(env, a)).collect();
                self.builtin(*bi, &vals)
            }
            TKind::Call(idx, args) => {
                let vals: Vec<Value> = args.iter().map(|a| self.eval(env, a)).collect();
                let callee = self.spec.effective(*idx);
                let body = &self.spec.entries[callee].body;
                self.eval_in(callee, vals, body)
            }
            TKind::Field(x, f) => {
                let v = self.eval(env, x);
                match (v, f) {
                    (Value::Q(q), Field::S) => Value::S(q[0]),
                    (Value::Q(q), Field::V) => Value::V([q[1], q[2], q[3]]),
                    (Value::V(a) | Value::R(a), Field::Comp(i)) => Value::S(a[*i]),
                    (Value::M3(m), Field::Entry(i, j)) => Value::S(m[*i][*j]),
                    (other, f) => panic!(
                        "expansion: field {f:?} of a {other:?} (line {}): the check let through \
                         a field its type has not",
                        e.pos.line
                    ),
                }
            }
            TKind::MakeQuat(s, v) => {
                let s = self.eval(env, s).scalar();
                let v = self.eval(env, v).flat();
                Value::Q([s, v[0], v[1], v[2]])
            }
            TKind::MakeVec(xs) => {
                let ids: Vec<Id> = xs.iter().map(|x| self.eval(env, x).scalar()).collect();
                Value::V([ids[0], ids[1], ids[2]])
            }
            TKind::MakeMat3(xs) => {
                let ids: Vec<Id> = xs.iter().map(|x| self.eval(env, x).scalar()).collect();
                Value::M3([0, 3, 6].map(|o| [ids[o], ids[o + 1], ids[o + 2]]))
            }
            TKind::MakeMat4(s, r, c, m) => {
                let s = self.eval(env, s).scalar();
                let r = self.eval(env, r).flat();
                let c = self.eval(env, c).flat();
                let m = self.eval(env, m).flat();
                Value::M4([
                    [s, r[0], r[1], r[2]],
                    [c[0], m[0], m[1], m[2]],
                    [c[1], m[3], m[4], m[5]],
                    [c[2], m[6], m[7], m[8]],
                ])
            }
            TKind::If(c, t, f) => {
                // `if unlikely(c)`: the `then` arm is the cold one.
                let cold = matches!(&c.kind, TKind::Builtin(Builtin::Unlikely, _));
                let cond = self.eval(env, c).scalar();
                match self.g.as_bool(cond) {
                    Some(true) => self.eval(env, t),
                    Some(false) => self.eval(env, f),
                    None => {
                        let tv = self.eval(env, t);
                        let fv = self.eval(env, f);
                        let ids = self.g.branch_marked(cond, tv.flat(), fv.flat(), cold);
                        tv.with_flat(&ids)
                    }
                }
            }
            TKind::Let(pat, value, body) => {
                let v = self.eval(env, value);
                match pat {
                    LetPat::Bind(slot) => env[*slot] = Some(v),
                    LetPat::Parts(s, vs) => {
                        let q = v.flat();
                        env[*s] = Some(Value::S(q[0]));
                        env[*vs] = Some(Value::V([q[1], q[2], q[3]]));
                    }
                }
                self.eval(env, body)
            }
        }
    }

    /// `jacobian(e, p)` ([`Builtin::Jacobian`]): `p` moved by variables δ of its own, to first
    /// order `p ⊗ exp(δ/2) = p ⊗ (1, δ/2)` for a quaternion and `p + δ` otherwise, `e` expanded
    /// over the moved `p`, and its derivatives at δ = 0 ([`crate::diff::at_origin`]) in
    /// coordinates: `2 vec(y* ⊗ dy)` for a quaternion `y` (the derivative of
    /// `to_rotation_vector(y* ⊗ y')` at `y' = y` for unit `y`), `dy` otherwise.
    fn jacobian(&mut self, env: &mut [Option<Value>], e: &TExpr, p: &TExpr) -> Value {
        let TKind::Local(slot) = p.kind else {
            panic!(
                "expansion: `jacobian` of a non-parameter (line {}), which the check refuses",
                p.pos.line
            )
        };
        let at = env[slot].clone().unwrap_or_else(|| {
            panic!(
                "expansion: `jacobian` of an unbound slot (line {})",
                p.pos.line
            )
        });
        let vars = self.vars;
        let n = if matches!(at, Value::S(_)) { 1 } else { 3 };
        let d: Vec<Id> = (0..n).map(|k| self.g.input(vars as usize, k)).collect();
        let moved = match &at {
            Value::Q(q) => {
                let half = self.g.constant(Rational::new(1, 2).expect("1/2"));
                let h: Vec<Id> = d.iter().map(|x| self.g.mul(half, *x)).collect();
                let v = [q[1], q[2], q[3]];
                let vh = self.dot(&v, &h);
                let s = self.g.sub(q[0], vh);
                let c = self.cross(&v, &h);
                let out = zip3(|i| {
                    let sh = self.g.mul(q[0], h[i]);
                    let a = self.g.add(sh, v[i]);
                    self.g.add(a, c[i])
                });
                Value::Q([s, out[0], out[1], out[2]])
            }
            Value::V(v) => Value::V(zip3(|i| self.g.add(v[i], d[i]))),
            Value::S(x) => Value::S(self.g.add(*x, d[0])),
            other => panic!("expansion: `jacobian` with respect to {other:?}"),
        };
        let mut local = env.to_vec();
        local[slot] = Some(moved);
        self.vars = vars - 1;
        let y = self.eval(&mut local, e);
        self.vars = vars;
        let (y0, t) = crate::diff::at_origin(self.g, &y.flat(), vars, n);
        let cols: Vec<Vec<Id>> = t
            .iter()
            .map(|tk| match y {
                Value::Q(_) => {
                    // vec(y* ⊗ t) = s t_v - t_s v - v × t_v, doubled.
                    let (s, v, ts, tv) = (y0[0], &y0[1..], tk[0], &tk[1..]);
                    let c = self.cross(v, tv);
                    let two = self.g.int(2);
                    (0..3)
                        .map(|i| {
                            let a = self.g.mul(s, tv[i]);
                            let b = self.g.mul(ts, v[i]);
                            let ab = self.g.sub(a, b);
                            let r = self.g.sub(ab, c[i]);
                            self.g.mul(two, r)
                        })
                        .collect()
                }
                _ => tk.clone(),
            })
            .collect();
        match (cols[0].len(), n) {
            (3, 3) => Value::M3(zip3(|i| zip3(|j| cols[j][i]))),
            (3, 1) => Value::V(zip3(|i| cols[0][i])),
            (1, 3) => Value::R(zip3(|j| cols[j][0])),
            (1, 1) => Value::S(cols[0][0]),
            (r, c) => panic!("expansion: a {r}x{c} jacobian, which the check refuses"),
        }
    }

    /// `a × b`.
    fn cross(&mut self, a: &[Id], b: &[Id]) -> [Id; 3] {
        let mut c = |i: usize, j: usize| {
            let p = self.g.mul(a[i], b[j]);
            let q = self.g.mul(a[j], b[i]);
            self.g.sub(p, q)
        };
        [c(1, 2), c(2, 0), c(0, 1)]
    }

    fn product(&mut self, a: &Value, b: &Value) -> Value {
        match (a, b) {
            (Value::M3(m), Value::V(v)) => Value::V(zip3(|i| self.dot(&m[i], v))),
            (Value::R(r), Value::V(v)) => Value::S(self.dot(r, v)),
            (Value::V(c), Value::R(r)) => Value::M3(zip3(|i| zip3(|j| self.g.mul(c[i], r[j])))),
            (Value::R(r), Value::M3(m)) => Value::R(zip3(|j| {
                let col = [m[0][j], m[1][j], m[2][j]];
                self.dot(r, &col)
            })),
            (Value::M3(x), Value::M3(y)) => Value::M3(zip3(|i| {
                zip3(|j| {
                    let col = [y[0][j], y[1][j], y[2][j]];
                    self.dot(&x[i], &col)
                })
            })),
            (Value::M4(m), Value::Q(q)) => {
                let r: Vec<Id> = (0..4).map(|i| self.dot(&m[i], q)).collect();
                Value::Q([r[0], r[1], r[2], r[3]])
            }
            (Value::M4(x), Value::M4(y)) => {
                let mut out = [[Id(0); 4]; 4];
                for (i, row) in out.iter_mut().enumerate() {
                    for (j, e) in row.iter_mut().enumerate() {
                        let col = [y[0][j], y[1][j], y[2][j], y[3][j]];
                        *e = self.dot(&x[i], &col);
                    }
                }
                Value::M4(out)
            }
            (a, b) => {
                panic!("expansion: product of {a:?} and {b:?}, which the check should have refused")
            }
        }
    }

    fn builtin(&mut self, bi: Builtin, args: &[Value]) -> Value {
        match (bi, args) {
            (Builtin::Scalar(f), _) => {
                let ids = args.iter().map(|a| a.scalar()).collect();
                Value::S(self.g.call(f, ids))
            }
            (Builtin::Dot, [a, b]) => Value::S(self.dot(&a.flat(), &b.flat())),
            (Builtin::Cross, [Value::V(a), Value::V(b)]) => Value::V(self.cross(a, b)),
            (Builtin::Skew, [Value::V(v)]) => {
                let z = self.g.int(0);
                let n = [self.g.neg(v[0]), self.g.neg(v[1]), self.g.neg(v[2])];
                Value::M3([[z, n[2], v[1]], [v[2], z, n[0]], [n[1], v[0], z]])
            }
            (Builtin::Norm, [a]) => {
                let f = a.flat();
                let d = self.dot(&f, &f);
                Value::S(self.g.call(Func::Sqrt, vec![d]))
            }
            (Builtin::Transpose, [v]) => match v {
                Value::V(x) => Value::R(*x),
                Value::R(x) => Value::V(*x),
                Value::M3(m) => Value::M3(zip3(|i| zip3(|j| m[j][i]))),
                Value::M4(m) => {
                    let mut out = [[Id(0); 4]; 4];
                    for (i, row) in out.iter_mut().enumerate() {
                        for (j, e) in row.iter_mut().enumerate() {
                            *e = m[j][i];
                        }
                    }
                    Value::M4(out)
                }
                other => panic!("expansion: transpose of {other:?}"),
            },
            (Builtin::IsFinite, [a]) => Value::B(self.g.is_finite(a.scalar())),
            (Builtin::TypeConst(c), _) => Value::S(self.g.type_const(c)),
            (Builtin::Unlikely, [a]) => a.clone(),
            (bi, args) => panic!(
                "expansion: built-in {bi:?} of {args:?}, which the check should have refused"
            ),
        }
    }
}
