//! Inputs for numeric checks: the hard cases first (identity, half turns and a near one, zero
//! vectors, zero scalars), then random ones. Values are in mathematical order; [`store`] lays
//! them out.

use quatspec_core::expand::{expand_entry, Expanded};
use quatspec_core::{Entry, Layout, Spec, Type};

/// A deterministic generator (splitmix64).
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    /// Uniform in [-1, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

fn unit(v: &[f64]) -> Vec<f64> {
    let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    v.iter().map(|x| x / n).collect()
}

/// The hard cases of a parameter type, in the order they are tried.
fn special(ty: Type, is_unit: bool) -> Vec<Vec<f64>> {
    let h = std::f64::consts::FRAC_1_SQRT_2;
    match ty {
        Type::Quat => {
            let mut v = vec![
                vec![1.0, 0.0, 0.0, 0.0],
                vec![0.0, 1.0, 0.0, 0.0],
                vec![-1.0, 0.0, 0.0, 0.0],
                vec![0.0, 0.0, 0.6, 0.8],
                vec![h, 0.0, 0.0, -h],
                vec![(1e-9f64).cos(), (1e-9f64).sin(), 0.0, 0.0],
                vec![-0.5, 0.5, -0.5, 0.5],
                // A near half turn: s = sin 1e-9.
                vec![(1e-9f64).sin(), 0.0, (1e-9f64).cos(), 0.0],
            ];
            if !is_unit {
                v.push(vec![2.0, 0.0, 0.0, 0.0]);
                v.push(vec![0.5, -1.0, 2.0, 0.25]);
            }
            v
        }
        Type::Vec3 if is_unit => vec![
            vec![1.0, 0.0, 0.0],
            vec![0.0, 0.0, 1.0],
            vec![0.0, 0.6, -0.8],
        ],
        Type::Vec3 => vec![
            vec![0.0, 0.0, 0.0],
            vec![1.0, 0.0, 0.0],
            vec![1e-9, 0.0, 0.0],
            vec![0.0, 2.0, -1.0],
        ],
        Type::Scalar => vec![vec![0.0], vec![1.0], vec![0.5], vec![-2.0], vec![1e-9]],
        _ => vec![],
    }
}

fn random(ty: Type, is_unit: bool, r: &mut Rng) -> Vec<f64> {
    match ty {
        Type::Quat => {
            let q: Vec<f64> = (0..4).map(|_| r.uniform()).collect();
            if is_unit {
                unit(&q)
            } else {
                q
            }
        }
        Type::Vec3 => {
            let v: Vec<f64> = (0..3).map(|_| 2.0 * r.uniform()).collect();
            if is_unit {
                unit(&v)
            } else {
                v
            }
        }
        Type::Scalar => vec![3.0 * r.uniform()],
        Type::Mat4 => (0..16).map(|_| r.uniform()).collect(),
        _ => vec![],
    }
}

/// Generates argument values for an entry: case `k` of `n`.
pub struct Cases {
    rotation: Expanded,
    rng: Rng,
}

impl Cases {
    pub fn new(spec: &Spec, seed: u64) -> Cases {
        let idx = spec.index_of("to_rotation_matrix").unwrap_or(0);
        Cases {
            rotation: expand_entry(spec, idx, Layout::Sv),
            rng: Rng::new(seed),
        }
    }

    /// The number of hard cases tried before random ones: 10 from each type's list (the
    /// longest, the non-unit quaternions', whole; the shorter ones cycle; so a parameter's
    /// first listed value, zero or the identity, falls together with fixed values of the
    /// others), then 4 where one parameter at a time takes its first listed value and the
    /// others are random (so that where a statement fails at ω = 0, say, a small h is not
    /// taken for the reason), then 3
    /// where every quaternion after the first is the first (q2 = q1), its negation (q2 = -q1)
    /// or the first moved by 1e-8 (q2 ≈ q1), the hard pairs of slerp and of any other entry
    /// of two quaternions.
    pub const SPECIAL: usize = 17;

    /// The cases of [`Cases::SPECIAL`] taken from each type's list.
    const LISTED: usize = 10;

    /// The cases where one parameter alone takes its first listed value.
    const ALONE: usize = 4;

    /// The arguments (mathematical order) of case `k` for the parameters `params`.
    pub fn args(&mut self, params: &[(Type, bool)], k: usize) -> Vec<Vec<f64>> {
        let alone = Self::LISTED..Self::LISTED + Self::ALONE;
        if alone.contains(&k) {
            // Random values, then parameter k - LISTED (if there is one) at its first listed
            // value: zero, the identity, or the identity's rotation matrix.
            let mut args = self.listed_or_random(params, Self::SPECIAL);
            let i = k - Self::LISTED;
            if let Some(&(ty, is_unit)) = params.get(i) {
                if ty == Type::Mat3 {
                    let id = special(Type::Quat, true)[0].clone();
                    args[i] = quatspec_core::eval::eval(
                        &self.rotation.graph,
                        &self.rotation.outputs,
                        &[id],
                    );
                } else if let Some(first) = special(ty, is_unit).first() {
                    args[i] = first.clone();
                }
            }
            return args;
        }
        let mut args = self.listed_or_random(params, k);
        if (Self::LISTED + Self::ALONE..Self::SPECIAL).contains(&k) {
            let mut quats = (0..params.len()).filter(|&i| params[i].0 == Type::Quat);
            if let Some(first) = quats.next() {
                let q = args[first].clone();
                for j in quats {
                    // Equal and negated exactly (a unit q stays as it is); moved, then made a
                    // unit one again where the parameter is.
                    args[j] = match k - Self::LISTED - Self::ALONE {
                        0 => q.clone(),
                        1 => q.iter().map(|x| -x).collect(),
                        _ => {
                            let p: Vec<f64> = q
                                .iter()
                                .enumerate()
                                .map(|(c, x)| x + if c == 1 { 1e-8 } else { 0.0 })
                                .collect();
                            if params[j].1 {
                                unit(&p)
                            } else {
                                p
                            }
                        }
                    };
                }
            }
        }
        args
    }

    fn listed_or_random(&mut self, params: &[(Type, bool)], k: usize) -> Vec<Vec<f64>> {
        params
            .iter()
            .enumerate()
            .map(|(i, &(ty, is_unit))| {
                if ty == Type::Mat3 {
                    // A rotation matrix, from the spec's own row 8.
                    let sp = special(Type::Quat, true);
                    let q = if k < Self::LISTED {
                        sp[(k + i) % sp.len()].clone()
                    } else {
                        random(Type::Quat, true, &mut self.rng)
                    };
                    return quatspec_core::eval::eval(
                        &self.rotation.graph,
                        &self.rotation.outputs,
                        &[q],
                    );
                }
                let sp = special(ty, is_unit);
                if k < Self::LISTED && !sp.is_empty() {
                    sp[(k + i) % sp.len()].clone()
                } else {
                    random(ty, is_unit, &mut self.rng)
                }
            })
            .collect()
    }
}

/// The kinds of an entry's parameters as [`Cases::args`] takes them: the type, and whether the
/// entry takes the parameter to be unit.
pub fn param_kinds(e: &Entry) -> Vec<(Type, bool)> {
    e.params
        .iter()
        .enumerate()
        .map(|(i, p)| (p.ty, e.unit.contains(&i)))
        .collect()
}

/// Lays out a value of type `ty`, given in mathematical order, for `layout`.
pub fn store(layout: Layout, ty: Type, math: &[f64]) -> Vec<f64> {
    match ty {
        Type::Quat => (0..4).map(|i| math[layout.component_at(i)]).collect(),
        Type::Mat4 => {
            let mut out = vec![0.0; 16];
            for i in 0..4 {
                for j in 0..4 {
                    out[i * 4 + j] = math[layout.component_at(i) * 4 + layout.component_at(j)];
                }
            }
            out
        }
        _ => math.to_vec(),
    }
}
