//! Running a check: its definition ([`Def`]), its hard and random cases, the shrinking of a
//! failing random case with proptest's `ValueTree`, and the seed of its random cases.

use std::fmt::Debug;
use std::marker::PhantomData;

use proptest::strategy::{BoxedStrategy, Strategy, ValueTree};
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use quatspec_core::{Layout, Type};

use super::api::{self, Api};
use super::error_model::Compared;
use crate::{Check, Counterexample, Input, Options, Scalar, Status, Subject};

/// An argument of a check, for the counterexample.
pub(super) trait Arg {
    fn typed(&self) -> (Type, Vec<f64>);
}

impl Arg for [f64; 4] {
    fn typed(&self) -> (Type, Vec<f64>) {
        (Type::Quat, self.to_vec())
    }
}

impl Arg for [f64; 3] {
    fn typed(&self) -> (Type, Vec<f64>) {
        (Type::Vec3, self.to_vec())
    }
}

impl Arg for [[f64; 3]; 3] {
    fn typed(&self) -> (Type, Vec<f64>) {
        (Type::Mat3, self.iter().flatten().copied().collect())
    }
}

impl Arg for f64 {
    fn typed(&self) -> (Type, Vec<f64>) {
        (Type::Scalar, vec![*self])
    }
}

/// The arguments of a check.
pub(super) trait Args: Clone + Debug + 'static {
    /// The number of arguments.
    const ARITY: usize;
    fn typed(&self) -> Vec<(Type, Vec<f64>)>;
}

/// [`Args`] for a tuple of [`Arg`]s: its arity, then each element's index.
macro_rules! args {
    ($arity:literal: $($t:ident $i:tt),+) => {
        impl<$($t: Arg + Clone + Debug + 'static),+> Args for ($($t,)+) {
            const ARITY: usize = $arity;
            fn typed(&self) -> Vec<(Type, Vec<f64>)> {
                vec![$(self.$i.typed()),+]
            }
        }
    };
}

args!(1: A 0);
args!(2: A 0, B 1);
args!(3: A 0, B 1, C 2);
args!(4: A 0, B 1, C 2, D 3);

/// The inputs of a check: hard cases, then a strategy for random ones.
pub(super) type Inputs<T> = (Vec<T>, BoxedStrategy<T>);

/// One check of a generated function: what it claims, its inputs and its comparison. Each is
/// defined beside the derivation of its tolerance, in the file of its row.
pub(super) struct Def<T> {
    /// Unique among the checks, the property's name: the seed of the check's random cases
    /// derives from it ([`seed_bytes`]).
    pub id: &'static str,
    /// The check measures the function's accuracy: it compares the function's result with the
    /// value it must have, known apart from it (a reference in higher precision, an exact value,
    /// the start of a round trip), relative to that value's size. A property that combines
    /// results (a norm, an identity between functions, a derivative) measures no accuracy. The
    /// accuracy file ([`quatspec_core::accuracy`]) takes its figures from these checks only.
    pub accuracy: bool,
    pub row: u32,
    /// The generated function under test.
    pub name: &'static str,
    pub claim: &'static str,
    /// The names of the check's parameters, for its counterexample.
    pub params: &'static [&'static str],
    /// The hard cases, tried first in order, and the strategy the `Options::cases` random cases
    /// are drawn from.
    pub inputs: fn() -> Inputs<T>,
    /// `None`: the case is outside the check's domain (counted as undefined).
    pub eval: fn(&T) -> Option<Compared>,
}

/// The checks of one module as the rows register them, each ready to run.
pub(super) struct Suite<A> {
    checks: Vec<Registered>,
    module: PhantomData<A>,
}

/// A registered check, its inputs' type erased.
struct Registered {
    row: u32,
    id: &'static str,
    run: Box<dyn Fn(&Options) -> Check>,
}

impl<A: Api> Suite<A> {
    pub fn new() -> Suite<A> {
        Suite {
            checks: Vec::new(),
            module: PhantomData,
        }
    }

    /// Registers a check; its id must be new, since its random cases derive from it, and it
    /// must name as many parameters as it has inputs.
    pub fn add<T: Args>(&mut self, def: Def<T>) {
        let taken = self.checks.iter().any(|c| c.id == def.id);
        assert!(!taken, "two checks have the id {}", def.id);
        assert_eq!(def.params.len(), T::ARITY, "the parameters of {}", def.id);
        self.checks.push(Registered {
            row: def.row,
            id: def.id,
            run: Box::new(move |opts| run::<A, T>(&def, opts)),
        });
    }

    /// The checks' ids, in the order of registration.
    #[cfg(test)]
    pub fn ids(&self) -> Vec<&'static str> {
        self.checks.iter().map(|c| c.id).collect()
    }

    /// Runs every check, ordered by row (in the order of registration within a row).
    pub fn run(mut self, opts: &Options) -> Vec<Check> {
        self.checks.sort_by_key(|c| c.row);
        self.checks.iter().map(|c| (c.run)(opts)).collect()
    }
}

/// The 32-byte ChaCha seed of a check's random cases: FNV-1a of the check's id, its module's
/// layout and scalar type and the run's seed, stretched by splitmix64. It depends on nothing
/// else, so a check draws the same cases wherever it is registered, and adding or moving a
/// check changes no other check's cases.
fn seed_bytes(seed: u64, layout: Layout, scalar: Scalar, id: &str) -> [u8; 32] {
    let parts: [&[u8]; 4] = [
        id.as_bytes(),
        layout.name().as_bytes(),
        scalar.name().as_bytes(),
        &seed.to_le_bytes(),
    ];
    crate::seed::stretch(crate::seed::hash(&parts))
}

/// A case's comparison. A panic of the implementation under audit fails the case: its error is
/// infinite, and it has no sides to show (the panic's message went to standard error).
fn call<T>(eval: fn(&T) -> Option<Compared>, v: &T) -> Option<Compared> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| eval(v))) {
        Ok(c) => c,
        Err(_) => Some(Compared::new(f64::INFINITY, 0.0, &[], &[])),
    }
}

fn fails(c: &Option<Compared>) -> bool {
    matches!(c, Some(c) if !c.ok())
}

/// Shrinking bound: simplification steps tried on a failing random case.
const MAX_SHRINK: usize = 4096;

fn run<A: Api, T: Args>(def: &Def<T>, opts: &Options) -> Check {
    let config = Config {
        cases: opts.cases.min(u32::MAX as usize) as u32,
        rng_algorithm: RngAlgorithm::ChaCha,
        failure_persistence: None,
        ..Config::default()
    };
    let seed = seed_bytes(opts.seed, A::LAYOUT, A::SCALAR, def.id);
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &seed);
    let mut runner = TestRunner::new_with_rng(config, rng);
    api::take_missing();
    let (hard, random) = (def.inputs)();
    let (mut undefined, mut failures) = (0usize, 0usize);
    let (mut max_error, mut tolerance) = (0.0f64, 0.0f64);
    let mut cex: Option<(T, Compared)> = None;
    let mut record = |c: &Option<Compared>| match c {
        None => undefined += 1,
        Some(c) => {
            max_error = max_error.max(c.error);
            tolerance = tolerance.max(c.tolerance);
            if !c.ok() {
                failures += 1;
            }
        }
    };
    for v in &hard {
        let c = call(def.eval, v);
        record(&c);
        if cex.is_none() && fails(&c) {
            cex = c.map(|c| (v.clone(), c));
        }
    }
    // A check that calls a function the implementation left out says nothing of it.
    let missing = api::take_missing();
    if !missing.is_empty() {
        return not_applicable::<A, T>(def, hard.len(), missing);
    }
    for _ in 0..opts.cases {
        let mut tree = match random.new_tree(&mut runner) {
            Ok(t) => t,
            Err(e) => panic!("strategy of {} failed: {e}", def.id),
        };
        let v = tree.current();
        let c = call(def.eval, &v);
        record(&c);
        if cex.is_none() {
            if let Some(c) = c.filter(|c| !c.ok()) {
                cex = Some(shrink(&mut *tree, def.eval, (v, c)));
            }
        }
    }
    let cases = hard.len() + opts.cases;
    let missing = api::take_missing();
    if !missing.is_empty() {
        return not_applicable::<A, T>(def, cases, missing);
    }
    let counterexample = cex.map(|(v, c)| Counterexample {
        inputs: def
            .params
            .iter()
            .zip(v.typed())
            .map(|(n, (ty, values))| Input {
                name: n.to_string(),
                ty,
                values,
            })
            .collect(),
        lhs: c.lhs,
        rhs: c.rhs,
    });
    Check {
        row: def.row,
        layout: A::LAYOUT,
        name: def.name.to_string(),
        accuracy: def.accuracy,
        scalar: A::SCALAR,
        subject: Subject::Code,
        claim: crate::with_defined_note(def.claim.to_string(), cases, undefined),
        status: if failures == 0 && crate::enough_defined(cases, undefined) {
            Status::Passed
        } else {
            Status::Failed
        },
        cases,
        undefined,
        failures,
        max_error,
        tolerance,
        counterexample,
        holds_when: None,
        missing: Vec::new(),
    }
}

/// The report of a check that calls functions the implementation does not have.
fn not_applicable<A: Api, T>(def: &Def<T>, cases: usize, missing: Vec<&str>) -> Check {
    Check {
        row: def.row,
        layout: A::LAYOUT,
        name: def.name.to_string(),
        accuracy: def.accuracy,
        scalar: A::SCALAR,
        subject: Subject::Code,
        claim: def.claim.to_string(),
        status: Status::NotApplicable,
        cases,
        undefined: cases,
        failures: 0,
        max_error: 0.0,
        tolerance: 0.0,
        counterexample: None,
        holds_when: None,
        missing: missing.into_iter().map(String::from).collect(),
    }
}

/// A simpler case that still fails, from a failing random one: simplify while the case still
/// fails, step back where it stops failing, at most [`MAX_SHRINK`] steps.
fn shrink<T: Debug>(
    tree: &mut dyn ValueTree<Value = T>,
    eval: fn(&T) -> Option<Compared>,
    first: (T, Compared),
) -> (T, Compared) {
    let mut best = first;
    if !tree.simplify() {
        return best;
    }
    for _ in 0..MAX_SHRINK {
        let w = tree.current();
        let more = match call(eval, &w) {
            Some(c) if !c.ok() => {
                best = (w, c);
                tree.simplify()
            }
            _ => tree.complicate(),
        };
        if !more {
            break;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The seed of a check is a fixed function of its id, module and the run's seed: a change
    /// of it changes every check's random cases, and should be one on purpose.
    #[test]
    fn a_checks_seed_is_fixed_by_its_id_and_module() {
        let seed = |layout, scalar, id| seed_bytes(0x5EED, layout, scalar, id);
        let mul = seed(Layout::Sv, Scalar::F64, "mul_norm");
        assert_eq!(mul[..8], [230, 101, 143, 68, 114, 70, 113, 134]);
        assert_ne!(mul, seed(Layout::Vs, Scalar::F64, "mul_norm"));
        assert_ne!(mul, seed(Layout::Sv, Scalar::F32, "mul_norm"));
        assert_ne!(mul, seed(Layout::Sv, Scalar::F64, "mul_norm_"));
        assert_ne!(mul, seed_bytes(0x5EEE, Layout::Sv, Scalar::F64, "mul_norm"));
    }

    fn def(id: &'static str) -> Def<(f64,)> {
        Def {
            id,
            accuracy: true,
            row: 1,
            name: "f",
            claim: "f(t) = 0",
            params: &["t"],
            inputs: || (vec![(0.0,)], proptest::strategy::Just((0.0,)).boxed()),
            eval: |&(t,)| Some(Compared::new(t.abs(), 0.0, &[t], &[0.0])),
        }
    }

    #[test]
    #[should_panic(expected = "two checks have the id x")]
    fn a_repeated_id_is_refused() {
        let mut suite = Suite::<crate::code::SvF64>::new();
        suite.add(def("x"));
        suite.add(def("y"));
        suite.add(def("x"));
    }

    #[test]
    #[should_panic(expected = "the parameters of x")]
    fn a_check_names_each_of_its_parameters() {
        let mut suite = Suite::<crate::code::SvF64>::new();
        suite.add(Def {
            params: &["t", "u"],
            ..def("x")
        });
    }
}
