//! Where a false statement of the table does hold: the finding's `holds_when`.
//!
//! The check that failed is run again on inputs restricted by each condition of a fixed
//! catalogue, built from the entry's parameter types alone (nothing here names an entry). Of
//! the filters under which every case agrees, the one that accepts the most cases (the least
//! restrictive on the audit's inputs; the first of the catalogue on a tie) is reported, and a
//! projection only where no filter makes the statement hold.
//! The re-runs first keep the check's own rounding bound; where no condition gets the
//! statement within it, the question becomes whether it holds mathematically there, with the
//! cut-off sqrt(ε): near the excluded set the formulas are ill-conditioned, and their rounding
//! error, though far below any real discrepancy, can exceed the strict bound.

use quatspec_core::Type;

use crate::cases::param_kinds;
use crate::numeric::Comparison;
use crate::Options;

/// Accepts a case (arguments in mathematical order), possibly after projecting it.
pub type Apply = Box<dyn Fn(&mut [Vec<f64>]) -> bool>;

/// Accepts a case without changing it.
type Filter = Box<dyn Fn(&[Vec<f64>]) -> bool>;

/// A filter shared between a condition alone and the conjunction of all.
type Shared = std::rc::Rc<dyn Fn(&[Vec<f64>]) -> bool>;

/// A restriction of a check's inputs, with its description.
pub struct Condition {
    pub text: String,
    pub apply: Apply,
    /// Moves the inputs onto a subset (every quaternion pure) instead of only filtering them:
    /// it accepts every case yet restricts more than any filter.
    pub projects: bool,
}

/// The margin that keeps restricted inputs away from the boundary of the excluded set.
const MARGIN: f64 = 0.01;

fn vnorm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// One parameter's restrictions: (description, filter).
fn single(name: &str, ty: Type, i: usize) -> Vec<(String, Filter)> {
    let m = MARGIN;
    match ty {
        Type::Quat => vec![
            (
                format!("{name}.s ≥ {m}"),
                Box::new(move |a: &[Vec<f64>]| a[i][0] >= m),
            ),
            (
                format!("‖{name}.v‖ ≥ {m}"),
                Box::new(move |a: &[Vec<f64>]| vnorm(&a[i][1..]) >= m),
            ),
            (
                format!("{name}.s ≥ {m} and ‖{name}.v‖ ≥ {m}"),
                Box::new(move |a: &[Vec<f64>]| a[i][0] >= m && vnorm(&a[i][1..]) >= m),
            ),
        ],
        Type::Vec3 => vec![(
            format!("‖{name}‖ ≥ {m}"),
            Box::new(move |a: &[Vec<f64>]| vnorm(&a[i]) >= m),
        )],
        Type::Scalar => vec![(
            format!("|{name}| ≥ {m}"),
            Box::new(move |a: &[Vec<f64>]| a[i][0].abs() >= m),
        )],
        Type::Mat3 => {
            let tr = move |a: &[Vec<f64>]| a[i][0] + a[i][4] + a[i][8];
            vec![
                (format!("1 + tr {name} ≥ {m} (not near a half turn)"), Box::new(move |a: &[Vec<f64>]| 1.0 + tr(a) >= m)),
                (format!("3 - tr {name} ≥ {m} (not near the identity)"), Box::new(move |a: &[Vec<f64>]| 3.0 - tr(a) >= m)),
                (
                    format!("{m} ≤ 1 + tr {name} ≤ 4 - {m} (neither near a half turn nor near the identity)"),
                    Box::new(move |a: &[Vec<f64>]| 1.0 + tr(a) >= m && 3.0 - tr(a) >= m),
                ),
            ]
        }
        _ => vec![],
    }
}

/// The catalogue for parameters `(name, type, unit)`, simplest first.
pub fn catalogue(params: &[(String, Type, bool)]) -> Vec<Condition> {
    let mut out: Vec<Condition> = Vec::new();
    let mut strongest: Vec<Filter> = Vec::new();
    let mut strongest_text: Vec<String> = Vec::new();
    for (i, (name, ty, _)) in params.iter().enumerate() {
        let conds = single(name, *ty, i);
        let n = conds.len();
        for (k, (text, f)) in conds.into_iter().enumerate() {
            let f: Shared = std::rc::Rc::from(f);
            if k + 1 == n {
                strongest_text.push(text.clone());
                let g = f.clone();
                strongest.push(Box::new(move |a: &[Vec<f64>]| g(a)));
            }
            out.push(Condition {
                text,
                apply: Box::new(move |a: &mut [Vec<f64>]| f(a)),
                projects: false,
            });
        }
    }
    // The first two quaternions, apart: q2 not near -q1, then not near ±q1 (the cosine of
    // their angle on the unit sphere).
    let qs: Vec<(usize, &String)> = params
        .iter()
        .enumerate()
        .filter(|(_, (_, t, _))| *t == Type::Quat)
        .map(|(i, (n, _, _))| (i, n))
        .collect();
    if let [(i, a), (j, b), ..] = qs[..] {
        let cosine = move |x: &[Vec<f64>]| {
            let d: f64 = x[i].iter().zip(&x[j]).map(|(p, q)| p * q).sum();
            d / (vnorm(&x[i]) * vnorm(&x[j]))
        };
        let m = MARGIN;
        out.push(Condition {
            text: format!("{b} not near -{a} (q̂·q̂ ≥ -1 + {m})"),
            apply: Box::new(move |x: &mut [Vec<f64>]| cosine(x) >= -1.0 + m),
            projects: false,
        });
        out.push(Condition {
            text: format!("{b} not near ±{a} (|q̂·q̂| ≤ 1 - {m})"),
            apply: Box::new(move |x: &mut [Vec<f64>]| cosine(x).abs() <= 1.0 - m),
            projects: false,
        });
    }
    // Every parameter's strongest restriction at once.
    if strongest.len() > 1 {
        out.push(Condition {
            text: strongest_text.join(", "),
            apply: Box::new(move |a: &mut [Vec<f64>]| strongest.iter().all(|f| f(a))),
            projects: false,
        });
    }
    // Projections: every quaternion pure (s = 0), renormalized where it is a unit one.
    let quats: Vec<(usize, bool)> = params
        .iter()
        .enumerate()
        .filter(|(_, (_, t, _))| *t == Type::Quat)
        .map(|(i, (_, _, u))| (i, *u))
        .collect();
    if !quats.is_empty() {
        let names: Vec<String> = params
            .iter()
            .filter(|(_, t, _)| *t == Type::Quat)
            .map(|(n, _, _)| n.clone())
            .collect();
        out.push(Condition {
            text: format!("{} pure (s = 0)", names.join(" and ")),
            apply: Box::new(move |a: &mut [Vec<f64>]| {
                for &(i, unit) in &quats {
                    a[i][0] = 0.0;
                    if unit {
                        let n = vnorm(&a[i]);
                        if n < MARGIN {
                            return false;
                        }
                        for x in a[i].iter_mut() {
                            *x /= n;
                        }
                    }
                }
                true
            }),
            projects: true,
        });
    }
    out
}

/// The tolerance of a re-run of a check under a condition.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Cutoff {
    /// The check's own rounding bound.
    Rounding,
    /// sqrt(ε): whether the statement holds mathematically there.
    SqrtEps,
}

/// The least restrictive condition of the catalogue under which the comparison has no failure
/// (on at least a tenth of the cases, and 50 at the least, so that it is not vacuous): of the
/// filters the one that accepts the most cases, within the check's rounding bound where one gets
/// there, else within sqrt(ε); a projection only where no filter does.
pub(crate) fn holds_when(comparison: &Comparison, opts: &Options) -> Option<String> {
    let e = &comparison.spec.entries[comparison.idx];
    let params: Vec<(String, Type, bool)> = e
        .params
        .iter()
        .zip(param_kinds(e))
        .map(|(p, (ty, unit))| (p.name.clone(), ty, unit))
        .collect();
    let need = (opts.cases / 10).max(50);
    let catalogue = catalogue(&params);
    // (defined cases, condition) for every condition under which the statement holds, within
    // the check's own rounding bound and within sqrt(ε) (where the formulas are ill-conditioned
    // next to the excluded set the first can fail a true statement).
    let holding = |cutoff: Cutoff| -> Vec<(usize, &Condition)> {
        catalogue
            .iter()
            .filter_map(|c| {
                let st = comparison.run(opts, Some((c, cutoff)));
                let defined = st.accepted - st.undefined;
                (st.failures == 0 && defined >= need).then_some((defined, c))
            })
            .collect()
    };
    let strict = holding(Cutoff::Rounding);
    let loose = holding(Cutoff::SqrtEps);
    // The widest filter (strict, then loose), else the first projection (likewise).
    let widest_filter = |h: &[(usize, &Condition)]| {
        h.iter()
            .filter(|(_, c)| !c.projects)
            .fold(None, |best: Option<&(usize, &Condition)>, x| match best {
                Some(b) if b.0 >= x.0 => Some(b),
                _ => Some(x),
            })
            .map(|(_, c)| c.text.clone())
    };
    let projection = |h: &[(usize, &Condition)]| {
        h.iter()
            .find(|(_, c)| c.projects)
            .map(|(_, c)| c.text.clone())
    };
    widest_filter(&strict)
        .or_else(|| widest_filter(&loose))
        .or_else(|| projection(&strict))
        .or_else(|| projection(&loose))
}
