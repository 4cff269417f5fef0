//! Exact proofs: both sides of a claim expanded to polynomials (or quotients of polynomials) in
//! the input components with exact rational coefficients, and compared. Where a parameter is a
//! unit quaternion, polynomials are reduced modulo s² + x² + y² + z² = 1 by substituting for s²
//! (for a unit vector, for x²); one polynomial is its own Gröbner basis, so the reduced form is
//! canonical and a claim holds on the unit sphere exactly when the reduced difference is zero.
//!
//! Calls of scalar functions (sin, cos, sqrt, ...) are kept as opaque atoms, shared between the
//! two sides, with the relations the proofs need as further substitutions: cos(a)² = 1 - sin(a)²
//! and sqrt(p)² = p (so a claim with a square root holds where its argument is not negative);
//! `sqrt` of an argument that reduces to 1 is 1. Every rule replaces the square of a variable of
//! its own, and atoms rank above inputs, so the leading monomials are pairwise coprime and the
//! rules stay a Gröbner basis: reduction is still canonical. A claim whose sides contain a branch
//! is proved path by path: for every choice of arm at every branch (at most 2^10 paths) the two
//! sides must agree, which shows the claim whatever the conditions decide; such a claim is never
//! reported false here, since a path may be one no input takes (the numeric checks cover it).

use std::collections::{BTreeMap, HashMap};

use quatspec_core::graph::{Graph, Id, Node};
use quatspec_core::model::{Func, Type};
use quatspec_core::rational::Rational;
use quatspec_core::Layout;

/// A variable: an input component or an atom.
type Var = u32;

/// A monomial: sorted (variable, exponent) pairs, exponents at least 1.
type Mono = Vec<(Var, u32)>;

/// A polynomial with exact rational coefficients.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Poly(BTreeMap<Mono, Rational>);

/// The largest polynomial a proof builds before it gives up.
const MAX_TERMS: usize = 100_000;

/// Why a proof was not completed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Inconclusive {
    /// A side contains a branch or a comparison.
    NotPolynomial,
    /// Coefficients or sizes grew past the limits.
    TooLarge,
    /// A side divides by an expression that is zero (modulo the unit constraints), so
    /// cross-multiplying the two sides would prove anything.
    ZeroDenominator,
}

type R<T> = Result<T, Inconclusive>;

fn mono_mul(a: &Mono, b: &Mono) -> Mono {
    let mut out: Mono = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() || j < b.len() {
        if j == b.len() || (i < a.len() && a[i].0 < b[j].0) {
            out.push(a[i]);
            i += 1;
        } else if i == a.len() || b[j].0 < a[i].0 {
            out.push(b[j]);
            j += 1;
        } else {
            out.push((a[i].0, a[i].1 + b[j].1));
            i += 1;
            j += 1;
        }
    }
    out
}

impl Poly {
    pub fn zero() -> Poly {
        Poly(BTreeMap::new())
    }

    pub fn constant(c: Rational) -> Poly {
        let mut m = BTreeMap::new();
        if !c.is_zero() {
            m.insert(Vec::new(), c);
        }
        Poly(m)
    }

    pub fn var(v: Var) -> Poly {
        let mut m = BTreeMap::new();
        m.insert(vec![(v, 1)], Rational::ONE);
        Poly(m)
    }

    pub fn is_zero(&self) -> bool {
        self.0.is_empty()
    }

    pub fn terms(&self) -> usize {
        self.0.len()
    }

    /// The constant value, if the polynomial is one.
    pub fn as_constant(&self) -> Option<Rational> {
        match self.0.len() {
            0 => Some(Rational::ZERO),
            1 => self.0.get(&Vec::new()).copied(),
            _ => None,
        }
    }

    fn add_term(&mut self, m: Mono, c: Rational) -> R<()> {
        if c.is_zero() {
            return Ok(());
        }
        let sum = match self.0.get(&m) {
            Some(old) => old.checked_add(c).ok_or(Inconclusive::TooLarge)?,
            None => c,
        };
        if sum.is_zero() {
            self.0.remove(&m);
        } else {
            self.0.insert(m, sum);
        }
        Ok(())
    }

    pub fn add(&self, o: &Poly) -> R<Poly> {
        let mut out = self.clone();
        for (m, c) in &o.0 {
            out.add_term(m.clone(), *c)?;
        }
        Ok(out)
    }

    pub fn neg(&self) -> R<Poly> {
        let mut out = BTreeMap::new();
        for (m, c) in &self.0 {
            out.insert(m.clone(), c.checked_neg().ok_or(Inconclusive::TooLarge)?);
        }
        Ok(Poly(out))
    }

    pub fn sub(&self, o: &Poly) -> R<Poly> {
        self.add(&o.neg()?)
    }

    pub fn mul(&self, o: &Poly) -> R<Poly> {
        if self.0.len().saturating_mul(o.0.len()) > 50 * MAX_TERMS {
            return Err(Inconclusive::TooLarge);
        }
        let mut out = Poly::zero();
        for (ma, ca) in &self.0 {
            for (mb, cb) in &o.0 {
                out.add_term(
                    mono_mul(ma, mb),
                    ca.checked_mul(*cb).ok_or(Inconclusive::TooLarge)?,
                )?;
            }
        }
        if out.0.len() > MAX_TERMS {
            return Err(Inconclusive::TooLarge);
        }
        Ok(out)
    }

    /// Substitutes `rep` for `v²` until every exponent of `v` is below 2.
    pub fn reduce_square(&self, v: Var, rep: &Poly) -> R<Poly> {
        let mut out = Poly::zero();
        let mut powers: Vec<Poly> = vec![Poly::constant(Rational::ONE)];
        for (m, c) in &self.0 {
            let e = m.iter().find(|(x, _)| *x == v).map_or(0, |t| t.1);
            if e < 2 {
                out.add_term(m.clone(), *c)?;
                continue;
            }
            let k = (e / 2) as usize;
            while powers.len() <= k {
                let next = powers[powers.len() - 1].mul(rep)?;
                powers.push(next);
            }
            let mut rest: Mono = m.iter().filter(|(x, _)| *x != v).copied().collect();
            if e % 2 == 1 {
                rest = mono_mul(&rest, &vec![(v, 1)]);
            }
            let term = Poly(BTreeMap::from([(rest, *c)]));
            out = out.add(&term.mul(&powers[k])?)?;
        }
        Ok(out)
    }
}

/// A quotient of polynomials.
#[derive(Clone, Debug)]
struct Frac {
    num: Poly,
    den: Poly,
}

impl Frac {
    fn poly(p: Poly) -> Frac {
        Frac {
            num: p,
            den: Poly::constant(Rational::ONE),
        }
    }

    fn add(&self, o: &Frac, sub: bool) -> R<Frac> {
        let onum = if sub { o.num.neg()? } else { o.num.clone() };
        if self.den == o.den {
            return Ok(Frac {
                num: self.num.add(&onum)?,
                den: self.den.clone(),
            });
        }
        Ok(Frac {
            num: self.num.mul(&o.den)?.add(&onum.mul(&self.den)?)?,
            den: self.den.mul(&o.den)?,
        })
    }

    fn mul(&self, o: &Frac) -> R<Frac> {
        Ok(Frac {
            num: self.num.mul(&o.num)?,
            den: self.den.mul(&o.den)?,
        })
    }

    fn div(&self, o: &Frac) -> R<Frac> {
        Ok(Frac {
            num: self.num.mul(&o.den)?,
            den: self.den.mul(&o.num)?,
        })
    }
}

/// The unit constraints of a claim: for each, the variable whose square is replaced.
pub struct UnitRules(Vec<(Var, Poly)>);

fn input_var(param: usize, index: usize) -> Var {
    (param * 16 + index) as Var
}

impl UnitRules {
    /// `s² = 1 - x² - y² - z²` for each unit quaternion, `x² = 1 - y² - z²` for each unit vector.
    pub fn new(params: &[(Type, bool)], layout: Layout) -> R<UnitRules> {
        let mut rules = Vec::new();
        for (i, &(ty, unit)) in params.iter().enumerate() {
            if !unit {
                continue;
            }
            let comps: Vec<Var> = match ty {
                Type::Quat => (0..4).map(|c| input_var(i, layout.storage_of(c))).collect(),
                Type::Vec3 => (0..3).map(|c| input_var(i, c)).collect(),
                _ => continue,
            };
            let mut rep = Poly::constant(Rational::ONE);
            for &c in &comps[1..] {
                rep = rep.sub(&Poly::var(c).mul(&Poly::var(c))?)?;
            }
            rules.push((comps[0], rep));
        }
        Ok(UnitRules(rules))
    }

    /// Reduces by every rule until no square of a ruled variable is left.
    pub fn reduce(&self, p: &Poly) -> R<Poly> {
        let mut out = p.clone();
        for _ in 0..16 {
            let before = out.clone();
            for (v, rep) in &self.0 {
                out = out.reduce_square(*v, rep)?;
            }
            if out == before {
                return Ok(out);
            }
        }
        Err(Inconclusive::TooLarge)
    }
}

/// Converts graph nodes to quotients of polynomials, atoms for function calls.
struct Converter<'g> {
    g: &'g Graph,
    rules: UnitRules,
    memo: HashMap<Id, Frac>,
    /// sin and cos atoms by argument node.
    trig: HashMap<(bool, Id), Var>,
    /// The arm taken at each branch on the path being proved (true: `then`).
    path: HashMap<Id, bool>,
}

const ATOM_BASE: Var = 1 << 20;

impl Converter<'_> {
    fn frac(&mut self, id: Id) -> R<Frac> {
        if let Some(f) = self.memo.get(&id) {
            return Ok(f.clone());
        }
        let f = match self.g.node(id).clone() {
            Node::Const(r) => Frac::poly(Poly::constant(r)),
            Node::Input { param, index } => {
                Frac::poly(Poly::var(input_var(param as usize, index as usize)))
            }
            Node::TypeConst(_) => Frac::poly(Poly::var(ATOM_BASE + id.0)),
            Node::Neg(a) => {
                let x = self.frac(a)?;
                Frac {
                    num: x.num.neg()?,
                    den: x.den,
                }
            }
            Node::Add(a, b) => self.frac(a)?.add(&self.frac(b)?, false)?,
            Node::Sub(a, b) => self.frac(a)?.add(&self.frac(b)?, true)?,
            Node::Mul(a, b) => self.frac(a)?.mul(&self.frac(b)?)?,
            Node::Div(a, b) => self.frac(a)?.div(&self.frac(b)?)?,
            Node::Call(Func::Sqrt, args) => {
                let x = self.frac(args[0])?;
                let n = self.rules.reduce(&x.num)?;
                let d = self.rules.reduce(&x.den)?;
                if n == d && !n.is_zero() {
                    Frac::poly(Poly::constant(Rational::ONE))
                } else {
                    let atom = ATOM_BASE + id.0;
                    if d.as_constant() == Some(Rational::ONE) {
                        self.rules.0.push((atom, n));
                    }
                    Frac::poly(Poly::var(atom))
                }
            }
            Node::Call(f @ (Func::Sin | Func::Cos), args) => {
                let atom = ATOM_BASE + id.0;
                let is_cos = f == Func::Cos;
                self.trig.insert((is_cos, args[0]), atom);
                if let Some(&other) = self.trig.get(&(!is_cos, args[0])) {
                    let (c, sn) = if is_cos { (atom, other) } else { (other, atom) };
                    let rep =
                        Poly::constant(Rational::ONE).sub(&Poly::var(sn).mul(&Poly::var(sn))?)?;
                    self.rules.0.push((c, rep));
                }
                Frac::poly(Poly::var(atom))
            }
            Node::Call(..) => Frac::poly(Poly::var(ATOM_BASE + id.0)),
            Node::Proj(b, i) => match (self.g.node(b), self.path.get(&b)) {
                (Node::Branch { then, .. }, Some(true)) => self.frac(then[i as usize])?,
                (Node::Branch { els, .. }, Some(false)) => self.frac(els[i as usize])?,
                _ => return Err(Inconclusive::NotPolynomial),
            },
            _ => return Err(Inconclusive::NotPolynomial),
        };
        self.memo.insert(id, f.clone());
        Ok(f)
    }
}

/// The outcome of an exact comparison.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Exact {
    /// The two sides are equal as rational functions (modulo the unit constraints).
    Proved,
    /// They differ as rational functions of the inputs and atoms; with atoms present this does
    /// not disprove the claim (the atoms have relations of their own), without them it does.
    Differs {
        atoms: bool,
    },
    Inconclusive(Inconclusive),
}

/// Compares `lhs` and `rhs`, outputs of one graph, componentwise, on every path.
pub fn compare(
    g: &Graph,
    lhs: &[Id],
    rhs: &[Id],
    params: &[(Type, bool)],
    layout: Layout,
) -> Exact {
    let mut roots: Vec<Id> = lhs.to_vec();
    roots.extend_from_slice(rhs);
    let reach = g.reachable(&roots);
    let branches: Vec<Id> = g
        .nodes()
        .iter()
        .enumerate()
        .filter(|(i, n)| reach[*i] && matches!(n, Node::Branch { .. }))
        .map(|(i, _)| Id(i as u32))
        .collect();
    if branches.len() > 10 {
        return Exact::Inconclusive(Inconclusive::TooLarge);
    }
    for choice in 0u32..(1 << branches.len()) {
        let path: HashMap<Id, bool> = branches
            .iter()
            .enumerate()
            .map(|(k, b)| (*b, choice & (1 << k) != 0))
            .collect();
        match compare_path(g, lhs, rhs, params, layout, path) {
            Exact::Proved => {}
            Exact::Differs { .. } if !branches.is_empty() => {
                return Exact::Inconclusive(Inconclusive::NotPolynomial)
            }
            other => return other,
        }
    }
    Exact::Proved
}

fn compare_path(
    g: &Graph,
    lhs: &[Id],
    rhs: &[Id],
    params: &[(Type, bool)],
    layout: Layout,
    path: HashMap<Id, bool>,
) -> Exact {
    let rules = match UnitRules::new(params, layout) {
        Ok(r) => r,
        Err(e) => return Exact::Inconclusive(e),
    };
    let mut conv = Converter {
        g,
        rules,
        memo: HashMap::new(),
        trig: HashMap::new(),
        path,
    };
    let mut atoms = false;
    for (&a, &b) in lhs.iter().zip(rhs) {
        let r = (|| -> R<Poly> {
            let x = conv.frac(a)?;
            let y = conv.frac(b)?;
            for den in [&x.den, &y.den] {
                if conv.rules.reduce(den)?.is_zero() {
                    return Err(Inconclusive::ZeroDenominator);
                }
            }
            let diff = x.num.mul(&y.den)?.sub(&y.num.mul(&x.den)?)?;
            conv.rules.reduce(&diff)
        })();
        match r {
            Ok(p) if p.is_zero() => {}
            Ok(p) => {
                atoms |= p.0.keys().any(|m| m.iter().any(|(v, _)| *v >= ATOM_BASE));
                return Exact::Differs { atoms };
            }
            Err(e) => return Exact::Inconclusive(e),
        }
    }
    Exact::Proved
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_reduction_is_canonical() {
        // s² + x² + y² + z² reduces to 1 on the unit sphere.
        let params = [(Type::Quat, true)];
        let rules = UnitRules::new(&params, Layout::Sv).unwrap();
        let mut p = Poly::zero();
        for c in 0..4 {
            let v = Poly::var(input_var(0, c));
            p = p.add(&v.mul(&v).unwrap()).unwrap();
        }
        assert_eq!(rules.reduce(&p).unwrap(), Poly::constant(Rational::ONE));
        // s⁴ = (1 - x² - y² - z²)², not s⁴ itself.
        let s = Poly::var(input_var(0, 0));
        let s4 = s.mul(&s).unwrap().mul(&s.mul(&s).unwrap()).unwrap();
        let r = rules.reduce(&s4).unwrap();
        assert!(r
            .0
            .keys()
            .all(|m| m.iter().all(|(v, e)| *v != input_var(0, 0) || *e < 2)));
        assert_eq!(r.terms(), 10);
    }

    /// 1/d and 2/d with d = ‖q‖² - 1, zero on the unit sphere: cross-multiplied they agree,
    /// but neither side is defined, so nothing is proved.
    #[test]
    fn a_zero_denominator_proves_nothing() {
        let mut g = Graph::new();
        let mut d = g.int(-1);
        for c in 0..4 {
            let v = g.input(0, c);
            let sq = g.mul(v, v);
            d = g.add(d, sq);
        }
        let (one, two) = (g.int(1), g.int(2));
        let lhs = g.div(one, d);
        let rhs = g.div(two, d);
        let params = [(Type::Quat, true)];
        assert_eq!(
            compare(&g, &[lhs], &[rhs], &params, Layout::Sv),
            Exact::Inconclusive(Inconclusive::ZeroDenominator)
        );
        // Off the sphere the same sides differ.
        let free = [(Type::Quat, false)];
        assert_eq!(
            compare(&g, &[lhs], &[rhs], &free, Layout::Sv),
            Exact::Differs { atoms: false }
        );
    }
}
