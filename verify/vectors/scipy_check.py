#!/usr/bin/env python3
"""Checks scipy's Rotation and Slerp against a quatspec vectors file.

    python3 verify/vectors/scipy_check.py FILE.json [--self-test]

The file is written by `cargo run --release -p quatspec-verify -- vectors --layout sv|vs
--scalar f32|f64 --out FILE.json`. This runner is the worked example of a runner in another
language: it reads the file with the standard json module, maps the functions that
scipy.spatial.transform has, computes each case's error by the file's comparison rule (its
"comparison" field; `error_ulp` below is that rule) and prints a table per function: cases,
passed, failed, the worst error in ulp and the first failing case.

scipy's quaternions are scalar last, [x, y, z, w]; the file's are in its layout's order (sv:
[s, x, y, z], vs: [x, y, z, s]), so each is reordered here (which works with every scipy version;
`scalar_first=` exists only from scipy 1.14 on). scipy computes in float64 whatever the file's
type; its results are rounded to the file's type before they are compared. Quaternions are
compared up to q = -q only for from_rotation_matrix, whose sign scipy leaves to its algorithm
(as_quat(canonical=False) returns the quaternion "in the form in which it was constructed").

scipy is a library of rotations: it normalizes every quaternion it is given and refuses zero
ones, interpolates only for times in [0, 1], and has no quaternion exp, log, pow, dot or
product of non-unit quaternions. Cases it fails for those reasons are findings about scipy,
shown as such, not errors of this runner. The exit status is 1 only when the file cannot be
read or the self-test (--self-test: the same comparison run against a deliberately wrong
wrapper, composition in the wrong order, which must fail) does not find the wrong wrapper
wrong.
"""

import json
import sys

import numpy as np
from scipy.spatial.transform import Rotation, Slerp


def number(x):
    """A number of the file: a JSON number, or "NaN", "inf", "-inf"."""
    if isinstance(x, str):
        return {"NaN": float("nan"), "inf": float("inf"), "-inf": float("-inf")}[x]
    return float(x)


def values(x, dtype):
    """A value of the file as nested lists of floats of the file's type (None for null)."""
    if x is None:
        return None
    if isinstance(x, list):
        return [values(v, dtype) for v in x]
    return float(dtype(number(x)))


def flat(x):
    if x is None:
        return []
    if isinstance(x, list):
        return [y for v in x for y in flat(v)]
    return [x]


def shape(x):
    if x is None:
        return "null"
    if isinstance(x, list):
        return "[" + ",".join(shape(v) for v in x) + "]"
    return "n"


def ulp(x, dtype):
    """The spacing of the file's type at x (the least subnormal below the least normal)."""
    return float(np.spacing(dtype(abs(x))))


def error_ulp(got, expected, dtype):
    """The file's comparison rule: the error in ulps of the largest finite expected component,
    infinite where the shapes differ or a NaN or infinity is not matched."""
    if shape(got) != shape(expected):
        return float("inf")
    g, e = flat(got), flat(expected)
    scale = 0.0
    for a, b in zip(g, e):
        if np.isnan(b):
            if not np.isnan(a):
                return float("inf")
        elif np.isinf(b):
            if a != b:
                return float("inf")
        elif not np.isfinite(a):
            return float("inf")
        else:
            scale = max(scale, abs(b))
    u = ulp(scale, dtype)
    return max([abs(a - b) / u for a, b in zip(g, e) if np.isfinite(b)], default=0.0)


class Layout:
    """The file's quaternion order against scipy's [x, y, z, w]."""

    def __init__(self, name):
        self.scalar_first = name == "sv"

    def to_scipy(self, q):
        return [q[1], q[2], q[3], q[0]] if self.scalar_first else list(q)

    def from_scipy(self, q):
        q = [float(c) for c in q]
        return [q[3], q[0], q[1], q[2]] if self.scalar_first else q

    def matrix4(self, m):
        return m


class Unsupported(Exception):
    """scipy has no such operation for these inputs (shown as a finding about scipy)."""


def rot(layout, q):
    if not all(np.isfinite(q)) or not any(q):
        raise Unsupported("scipy refuses a zero or non-finite quaternion")
    return Rotation.from_quat(layout.to_scipy(q))


class Scipy:
    """The functions of the API that scipy's Rotation and Slerp have."""

    def __init__(self, layout):
        self.l = layout

    def identity(self, i):
        return self.l.from_scipy(Rotation.identity().as_quat())

    def from_axis_angle(self, i):
        axis, angle = np.array(i["axis"]), i["angle"]
        return self.l.from_scipy(Rotation.from_rotvec(axis * angle).as_quat())

    def from_rotation_vector(self, i):
        return self.l.from_scipy(Rotation.from_rotvec(i["phi"]).as_quat())

    def normalize(self, i):
        return self.l.from_scipy(rot(self.l, i["q"]).as_quat())

    def unit_inverse(self, i):
        return self.l.from_scipy(rot(self.l, i["q"]).inv().as_quat())

    def mul(self, i):
        return self.l.from_scipy((rot(self.l, i["a"]) * rot(self.l, i["b"])).as_quat())

    def rotate(self, i):
        return [float(c) for c in rot(self.l, i["q"]).apply(i["p"])]

    def rotate_inverse(self, i):
        return [float(c) for c in rot(self.l, i["q"]).apply(i["p"], inverse=True)]

    def to_rotation_matrix(self, i):
        return [[float(c) for c in row] for row in rot(self.l, i["q"]).as_matrix()]

    def from_rotation_matrix(self, i):
        m = np.array(i["m"])
        if not np.all(np.isfinite(m)):
            raise Unsupported("scipy refuses a non-finite matrix")
        return self.l.from_scipy(Rotation.from_matrix(m).as_quat())

    def to_rotation_vector(self, i):
        return [float(c) for c in rot(self.l, i["q"]).as_rotvec()]

    def slerp_shortest(self, i):
        lam = i["lambda"]
        if not 0.0 <= lam <= 1.0:
            raise Unsupported("scipy's Slerp interpolates only for times in [0, 1]")
        both = Rotation.from_quat([self.l.to_scipy(i["q1"]), self.l.to_scipy(i["q2"])])
        return self.l.from_scipy(Slerp([0.0, 1.0], both)([lam]).as_quat()[0])


class WrongOrder(Scipy):
    """The self-test's wrong wrapper: composition in the wrong order, and rotate the inverse."""

    def mul(self, i):
        return self.l.from_scipy((rot(self.l, i["b"]) * rot(self.l, i["a"])).as_quat())

    def rotate(self, i):
        return Scipy.rotate_inverse(self, i)


# Functions compared up to q = -q: scipy leaves their sign to its algorithm.
UP_TO_SIGN = {"from_rotation_matrix"}


def run(vectors, impl, dtype):
    """A tally per function of the file: cases, passed, unsupported, worst error, first
    failure. Functions the wrapper lacks are counted as not in scipy."""
    tally = {}
    for n, case in enumerate(vectors["cases"]):
        f = case["function"]
        t = tally.setdefault(
            f, {"cases": 0, "passed": 0, "unsupported": 0, "worst": 0.0, "first": None,
                "missing": not hasattr(impl, f)})
        t["cases"] += 1
        if t["missing"]:
            continue
        inputs = {k: values(v, dtype) for k, v in case["inputs"].items()}
        expected = values(case["expected"], dtype)
        try:
            got = getattr(impl, f)(inputs)
        except Unsupported:
            t["unsupported"] += 1
            err = float("inf")
        except (ValueError, ZeroDivisionError):
            t["unsupported"] += 1
            err = float("inf")
        else:
            got = values(got, dtype)
            err = error_ulp(got, expected, dtype)
            if f in UP_TO_SIGN and got is not None:
                err = min(err, error_ulp([-x for x in got], expected, dtype))
        if err <= case["tolerance_ulp"]:
            t["passed"] += 1
        elif t["first"] is None:
            t["first"] = (n, case["regimes"], err, case["tolerance_ulp"])
        if np.isfinite(err):
            t["worst"] = max(t["worst"], err)
    return tally


def table(tally):
    lines = [f"{'function':<26} {'cases':>5} {'passed':>6} {'failed':>6} {'refused':>7} "
             f"{'worst ulp':>10}  first failing case"]
    for f, t in tally.items():
        if t["missing"]:
            lines.append(f"{f:<26} {t['cases']:>5} {'-':>6} {'-':>6} {'-':>7} {'-':>10}  "
                         "not in scipy")
            continue
        failed = t["cases"] - t["passed"]
        first = "-"
        if t["first"] is not None:
            n, regimes, err, tol = t["first"]
            first = f"case {n} {'/'.join(regimes)}: {err:.3g} ulp > {tol}"
        lines.append(f"{f:<26} {t['cases']:>5} {t['passed']:>6} {failed:>6} "
                     f"{t['unsupported']:>7} {t['worst']:>10.3g}  {first}")
    return "\n".join(lines)


def regimes_failed(vectors, tally, impl, dtype):
    """Per regime, how many of the cases scipy has were failed (to tell findings apart)."""
    out = {}
    for case in vectors["cases"]:
        f = case["function"]
        if tally[f]["missing"]:
            continue
        inputs = {k: values(v, dtype) for k, v in case["inputs"].items()}
        try:
            got = values(getattr(impl, f)(inputs), dtype)
            err = error_ulp(got, values(case["expected"], dtype), dtype)
            if f in UP_TO_SIGN:
                err = min(err, error_ulp([-x for x in got], values(case["expected"], dtype),
                                         dtype))
        except (Unsupported, ValueError, ZeroDivisionError):
            err = float("inf")
        for r in case["regimes"]:
            o = out.setdefault(r, [0, 0])
            o[0] += 1
            o[1] += err > case["tolerance_ulp"]
    return out


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    self_test = "--self-test" in argv[1:]
    if len(args) != 1:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    try:
        with open(args[0]) as fh:
            vectors = json.load(fh)
        layout = Layout(vectors["layout"])
        dtype = {"f32": np.float32, "f64": np.float64}[vectors["scalar"]]
        vectors["cases"]
    except (OSError, ValueError, KeyError) as e:
        print(f"error: cannot read {args[0]}: {e}", file=sys.stderr)
        return 1
    name = f"{vectors['layout']} {vectors['scalar']}"
    if self_test:
        tally = run(vectors, WrongOrder(layout), dtype)
        caught = {f: tally[f]["cases"] - tally[f]["passed"] for f in ("mul", "rotate")}
        print(f"self-test ({name}): a wrapper composing in the wrong order and rotating by the "
              f"inverse fails {caught['mul']} mul and {caught['rotate']} rotate cases")
        if min(caught.values()) * 2 < min(tally[f]["cases"] for f in caught):
            print("error: the comparison did not find the wrong wrapper wrong", file=sys.stderr)
            return 1
        return 0
    import scipy

    tally = run(vectors, Scipy(layout), dtype)
    print(f"scipy {scipy.__version__} (numpy {np.__version__}) against {args[0]} ({name}, "
          f"{len(vectors['cases'])} cases)")
    print(table(tally))
    by_regime = regimes_failed(vectors, tally, Scipy(layout), dtype)
    print("failed by regime (cases of the functions scipy has): " + ", ".join(
        f"{r} {f}/{n}" for r, (n, f) in sorted(by_regime.items())))
    print("Failures are findings about scipy, not errors of this runner: it normalizes every "
          "quaternion (non_unit cases), refuses zero and non-finite ones and times outside "
          "[0, 1] (refused), and rounds differently from the formulas the vectors hold.")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
