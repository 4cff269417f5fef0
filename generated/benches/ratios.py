#!/usr/bin/env python3
"""Ratio table of the last `cargo bench -p quatspec` run, from target/criterion.

Ratio = our median time / the fastest peer's median time in the same run: for f64 the faster of glam DQuat
and nalgebra UnitQuaternion<f64>, for f32 glam's SIMD Quat. <= 1.00 meets the goal.

`python3 generated/benches/ratios.py target/interleaved`: the same table from the interleaved
measurement (`QUATSPEC_INTERLEAVED=all cargo bench -p quatspec --bench ops`), which records
each contender's fastest time instead of criterion's median.

With several directories (copies of target/interleaved from runs in separate processes), each
contender's time is its fastest over them: a contender's time is steady within a process but
can differ between processes, and the host's noise only ever adds time.
"""
import json
import pathlib
import sys

roots = [pathlib.Path(a) for a in sys.argv[1:]] or [pathlib.Path("target/criterion")]


def one_ns(est):
    # The median: on a shared machine a few samples slowed by other work would move the mean.
    # The interleaved measurement writes its minimum instead.
    e = json.loads(est.read_text())
    return (e["median"] if "median" in e else e["min"])["point_estimate"]


def mean_ns(path):
    """The time of `path` (group/contender, relative to a root): the least over the roots."""
    times = [one_ns(r / path / "new" / "estimates.json") for r in roots
             if (r / path / "new" / "estimates.json").exists()]
    return min(times) if times else None


OPS = ["mul", "rotate", "rotate_inverse", "to_rotation_matrix", "from_rotation_matrix",
       "normalize", "slerp_shortest", "from_rotation_vector", "step", "integrate", "exp", "log"]

rows = []
print("| operation | sv f64 | vs f64 | fastest f64 peer | sv f32 | vs f32 | glam f32 (SIMD) |")
print("|---|---|---|---|---|---|---|")
for op in OPS:
    g = pathlib.Path(op)
    t = {b: mean_ns(g / b) for b in ["sv_f64", "vs_f64", "sv_f32", "vs_f32", "glam_f32", "glam_f64", "nalgebra_f64"]}
    peers64 = {k: v for k, v in (("glam", t["glam_f64"]), ("nalgebra", t["nalgebra_f64"])) if v}
    best64 = min(peers64.items(), key=lambda kv: kv[1]) if peers64 else None

    def r(ours, peer):
        if ours is None or peer is None:
            return "n/a"
        return f"{ours / peer:.2f}"

    p64 = f"{best64[0]} ({best64[1] / 1024:.2f} ns/op)" if best64 else "none"
    p32 = f"{t['glam_f32'] / 1024:.2f} ns/op" if t["glam_f32"] else "none"
    b64 = best64[1] if best64 else None
    print(f"| {op} | {r(t['sv_f64'], b64)} | {r(t['vs_f64'], b64)} | {p64} | "
          f"{r(t['sv_f32'], t['glam_f32'])} | {r(t['vs_f32'], t['glam_f32'])} | {p32} |")

print()
print("| 1,000,000-element loop | vs f32 / glam f32 |")
print("|---|---|")
tp = pathlib.Path("throughput_1m")
for op in ["mul", "rotate", "normalize"]:
    ours = mean_ns(tp / f"{op}_vs_f32")
    peer = mean_ns(tp / f"{op}_glam_f32")
    ratio = f"{ours / peer:.2f}" if ours and peer else "n/a"
    detail = f" ({ours / 1e6:.2f} vs {peer / 1e6:.2f} ns/element)" if ours and peer else ""
    print(f"| {op} | {ratio}{detail} |")
