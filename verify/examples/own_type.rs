//! How to audit your own quaternion type: an adapter of about 50 lines, then the checks.
//!
//! `cargo run --release -p quatspec-verify --example own_type` prints the conventions the probe
//! finds and the checks, with a counterexample for each one that fails. `MyQuat` stands for
//! the type of your project; write `Api` for it the same way, mapping each function you have
//! to the function of the same meaning and leaving out the rest.

use quatspec_core::report::Scalar;
use quatspec_core::Layout;
use quatspec_verify::code::{checks_of, Api, M3, Q, V};
use quatspec_verify::{convention, report, Options};

/// A user's quaternion: f32, scalar first, with a product, a rotation and a matrix.
#[derive(Clone, Copy)]
pub struct MyQuat {
    pub w: f32,
    pub x: f32,
    pub y: f32,
    pub z: f32,
}

impl std::ops::Mul for MyQuat {
    type Output = MyQuat;
    fn mul(self, b: MyQuat) -> MyQuat {
        let a = self;
        MyQuat {
            w: a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
            x: a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            y: a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            z: a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
        }
    }
}

impl MyQuat {
    /// p' = p + 2w (v × p) + 2 v × (v × p).
    pub fn rotate(self, p: [f32; 3]) -> [f32; 3] {
        let (w, v) = (self.w, [self.x, self.y, self.z]);
        let cross = |a: [f32; 3], b: [f32; 3]| {
            [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ]
        };
        let t = cross(v, p).map(|c| 2.0 * c);
        let u = cross(v, t);
        std::array::from_fn(|i| p[i] + w * t[i] + u[i])
    }
}

/// The adapter: arrays in storage order `[w, x, y, z]` (the sv layout), in f64.
pub struct Mine;

fn my(q: Q) -> MyQuat {
    MyQuat {
        w: q[0] as f32,
        x: q[1] as f32,
        y: q[2] as f32,
        z: q[3] as f32,
    }
}

fn back(q: MyQuat) -> Q {
    [q.w, q.x, q.y, q.z].map(f64::from)
}

impl Api for Mine {
    const NAME: &'static str = "MyQuat";
    const SCALAR: Scalar = Scalar::F32;
    const LAYOUT: Layout = Layout::Sv;
    fn identity() -> Q {
        [1.0, 0.0, 0.0, 0.0]
    }
    fn mul(a: Q, b: Q) -> Q {
        back(my(a) * my(b))
    }
    fn rotate(q: Q, p: V) -> V {
        my(q).rotate(p.map(|x| x as f32)).map(f64::from)
    }
    fn to_rotation_matrix(q: Q) -> M3 {
        // Column j is the image of e_j.
        let col = |j: usize| my(q).rotate(std::array::from_fn(|i| (i == j) as u8 as f32));
        std::array::from_fn(|i| std::array::from_fn(|j| f64::from(col(j)[i])))
    }
}

fn main() {
    let opts = Options {
        cases: 2000,
        ..Options::default()
    };
    print!("{}", report::convention(&convention::detect::<Mine>()));
    let checks = checks_of::<Mine>(&opts);
    print!(
        "\n{}\n{}",
        report::table(&checks),
        report::findings(&checks)
    );
}
