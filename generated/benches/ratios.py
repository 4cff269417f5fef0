#!/usr/bin/env python3
"""Ratio tables of the last `cargo bench -p quatspec` run, from target/criterion.

Ratio = our median time / the fastest peer's median time in the same run: for f64 the faster of glam DQuat
and nalgebra UnitQuaternion<f64>, for f32 glam's SIMD Quat (and in the tables of the operations
added later, of the plain loops and of the batch functions, nalgebra's UnitQuaternion<f32> too).
<= 1.00 meets the goal. The tables: one call per element (`<op>` groups), the same operations
in plain loops over slices (`loop/<op>`), the batch functions (`batch/<function>`), the
functions with Jacobians (`jacobians/<function>`), and the 1,000,000-element loops
(`throughput_1m`). A group that was not measured prints n/a.

`python3 generated/benches/ratios.py target/interleaved`: the same tables from the interleaved
measurement (`QUATSPEC_INTERLEAVED=all cargo bench -p quatspec --bench ops`), which records
each contender's fastest time instead of criterion's median.

With several directories (copies of target/interleaved from runs in separate processes, or
target/interleaved and target/interleaved-shifted, from the second binary `ops_shifted`),
each contender's time is its fastest over them: a contender's time is steady within a process
but can differ between processes and binaries, and the host's noise only ever adds time. A
last table then gives, for each contender of ours, the spread of its time over the
directories (slowest / fastest), and marks those above 1.15 (every group's with
`--placement`; otherwise the largest of ours and of the peers, and those above the mark).
"""
import json
import pathlib
import re
import sys

FULL_PLACEMENT = "--placement" in sys.argv[1:]
roots = [pathlib.Path(a) for a in sys.argv[1:] if a != "--placement"] or [pathlib.Path("target/criterion")]
for r in roots:
    if not r.is_dir():
        print(f"ratios.py: no directory {r}", file=sys.stderr)

N = 1024  # elements per pass in every group but throughput_1m
SPREAD_LIMIT = 1.15

OPS = ["mul", "rotate", "rotate_inverse", "to_rotation_matrix", "from_rotation_matrix",
       "normalize", "slerp_shortest", "from_rotation_vector", "step", "integrate", "exp", "log"]
NEW_OPS = ["to_rotation_vector", "pow", "slerp"]
JACOBIANS = ["mul", "unit_inverse", "rotate", "rotate_inverse", "from_rotation_vector",
             "to_rotation_vector", "step", "slerp_shortest"]
BATCH = ["mul_slice", "rotate_slice", "rotate_many", "normalize_slice",
         "to_rotation_matrix_slice", "slerp_shortest_slice"]
OURS = ["sv_f64", "vs_f64", "sv_f32", "vs_f32"]
PEERS = ["glam_f32", "glam_f64", "nalgebra_f32", "nalgebra_f64",
         "glam_mat_f32", "glam_mat_f64", "nalgebra_mat_f32", "nalgebra_mat_f64"]


def one_ns(est):
    # The median: on a shared machine a few samples slowed by other work would move the mean.
    # The interleaved measurement writes its minimum instead.
    e = json.loads(est.read_text())
    return (e["median"] if "median" in e else e["min"])["point_estimate"]


def estimates(group, contender):
    """The file of `group`/`contender` in each root (a `/` in a name is `_` on disk, as
    criterion writes it)."""
    rel = pathlib.Path(group.replace("/", "_")) / contender.replace("/", "_") / "new"
    return [r / rel / "estimates.json" for r in roots]


def per_root(group, contender):
    """The time (ns per pass) of `group`/`contender` in each root that has it."""
    return [(f.parents[3], one_ns(f)) for f in estimates(group, contender) if f.exists()]


def ns(group, contender):
    """The time of `group`/`contender`: the least over the roots, None where none has it."""
    times = [t for _, t in per_root(group, contender)]
    return min(times) if times else None


def lock_versions(names):
    """The versions of the peers that the quatspec crate depends on, from Cargo.lock at the
    workspace root (a name can appear there in several versions, for other crates)."""
    lock = pathlib.Path(__file__).resolve().parents[2] / "Cargo.lock"
    try:
        text = lock.read_text()
    except OSError:
        return {n: "(no Cargo.lock)" for n in names}
    packages = []
    for block in text.split("[[package]]")[1:]:
        name = re.search(r'^name = "([^"]+)"', block, re.M)
        version = re.search(r'^version = "([^"]+)"', block, re.M)
        deps = re.search(r"^dependencies = \[(.*?)\]", block, re.M | re.S)
        packages.append((name.group(1) if name else "", version.group(1) if version else "",
                         re.findall(r'"([^"]+)"', deps.group(1)) if deps else []))
    ours = next((deps for n, _, deps in packages if n == "quatspec"), [])
    found = {}
    for n in names:
        dep = next((d for d in ours if d == n or d.startswith(n + " ")), None)
        if dep and " " in dep:
            found[n] = dep.split(" ")[1]
        else:
            versions = [v for p, v, _ in packages if p == n]
            found[n] = ", ".join(versions) if versions else "(not in Cargo.lock)"
    return found


def ratio(ours, peer):
    return f"{ours / peer:.2f}" if ours is not None and peer else "n/a"


def fastest(t, peers):
    """The fastest of `peers` ((label, contender) pairs) measured in `t`, as (label, ns)."""
    have = [(label, t[c]) for label, c in peers if t.get(c)]
    return min(have, key=lambda kv: kv[1]) if have else None


def measured(t):
    return any(v is not None for v in t.values())


PEERS64 = [("glam", "glam_f64"), ("nalgebra", "nalgebra_f64")]
PEERS32 = [("glam", "glam_f32"), ("nalgebra", "nalgebra_f32")]


def call_table(title, ops, prefix=""):
    """Ours against the fastest peer of each precision, glam and nalgebra in both."""
    print(title)
    print()
    print("| operation | sv f64 | vs f64 | fastest f64 peer | sv f32 | vs f32 | fastest f32 peer |")
    print("|---|---|---|---|---|---|---|")
    for op in ops:
        t = {c: ns(prefix + op, c) for c in OURS + PEERS}
        if not measured(t):
            print(f"| {op} | n/a | n/a | not measured | n/a | n/a | not measured |")
            continue
        b64, b32 = fastest(t, PEERS64), fastest(t, PEERS32)
        p64 = f"{b64[0]} ({b64[1] / N:.2f} ns/op)" if b64 else "none"
        p32 = f"{b32[0]} ({b32[1] / N:.2f} ns/op)" if b32 else "none"
        b64, b32 = b64 and b64[1], b32 and b32[1]
        print(f"| {op} | {ratio(t['sv_f64'], b64)} | {ratio(t['vs_f64'], b64)} | {p64} | "
              f"{ratio(t['sv_f32'], b32)} | {ratio(t['vs_f32'], b32)} | {p32} |")
    print()


def machine():
    """The CPU this script runs on (the machine of the run, when run beside it), from
    /proc/cpuinfo: its name, family and model, and how many logical CPUs the system has."""
    try:
        text = pathlib.Path("/proc/cpuinfo").read_text()
    except OSError:
        return "unknown (no /proc/cpuinfo)"
    first = {}
    for line in text.splitlines():
        key, _, value = line.partition(":")
        first.setdefault(key.strip(), value.strip())
    cpus = sum(1 for line in text.splitlines() if line.startswith("processor"))
    return (f"{first.get('model name', 'unknown')}, family {first.get('cpu family', '?')} "
            f"model {first.get('model', '?')}, {cpus} logical CPUs")


versions = lock_versions(["glam", "nalgebra"])
print(f"Machine (/proc/cpuinfo): {machine()}.")
print(f"Peers (Cargo.lock): glam {versions['glam']}, nalgebra {versions['nalgebra']}.")
print("Times from " + ", ".join(str(r) for r in roots)
      + (" (each contender's fastest over them)." if len(roots) > 1 else "."))
print()

# The first table as BENCHMARKS.md shows it: f32 against glam's SIMD Quat only.
print("One call per element. Ratio = ours / the fastest peer: f64 the faster of glam DQuat and "
      "nalgebra UnitQuaternion<f64>, f32 glam Quat (SIMD).")
print()
print("| operation | sv f64 | vs f64 | fastest f64 peer | sv f32 | vs f32 | glam f32 (SIMD) |")
print("|---|---|---|---|---|---|---|")
for op in OPS:
    t = {c: ns(op, c) for c in OURS + PEERS}
    b64 = fastest(t, PEERS64)
    p64 = f"{b64[0]} ({b64[1] / N:.2f} ns/op)" if b64 else "none"
    p32 = f"{t['glam_f32'] / N:.2f} ns/op" if t["glam_f32"] else "none"
    b64 = b64 and b64[1]
    print(f"| {op} | {ratio(t['sv_f64'], b64)} | {ratio(t['vs_f64'], b64)} | {p64} | "
          f"{ratio(t['sv_f32'], t['glam_f32'])} | {ratio(t['vs_f32'], t['glam_f32'])} | {p32} |")
print()

call_table("One call per element, the operations added later. Ratio = ours / the fastest peer: "
           "f64 the faster of glam DQuat and nalgebra UnitQuaternion<f64>, f32 the faster of "
           "glam Quat (SIMD) and nalgebra UnitQuaternion<f32>. glam has no pow; its "
           "slerp_long and nalgebra's Unit<Vector4>::slerp of the coordinates stand for slerp.",
           NEW_OPS)

call_table("Plain loops over slices of 1024 (`loop/<op>`). Ratio = ours / the fastest peer: f64 "
           "the faster of glam DQuat and nalgebra UnitQuaternion<f64>, f32 the faster of glam "
           "Quat (SIMD) and nalgebra UnitQuaternion<f32>.",
           OPS + NEW_OPS, prefix="loop/")

print("Batch functions over 1024 elements (`batch/<function>`). Ratio = ours / the fastest "
      "peer's plain loop of the same precision over the same elements (glam's or nalgebra's; for "
      "rotate_many also the loops that build the rotation matrix once and multiply every point "
      "by it).")
print()
print("| function | sv f64 | vs f64 | fastest f64 loop | sv f32 | vs f32 | fastest f32 loop |")
print("|---|---|---|---|---|---|---|")
for fn in BATCH:
    g = "batch/" + fn
    kinds = ["glam", "nalgebra"] + (["glam_mat", "nalgebra_mat"] if fn == "rotate_many" else [])
    cells = []
    for bits in ["f64", "f32"]:
        peers = {k: ns(g, f"{k}_{bits}") for k in kinds}
        peers = {k: t for k, t in peers.items() if t}
        best = min(peers.items(), key=lambda kv: kv[1]) if peers else None
        b = best[1] if best else None
        for m in [f"sv_{bits}", f"vs_{bits}"]:
            cells.append(ratio(ns(g, m), b))
        cells.append(f"{best[0].replace('_mat', ' matrix')} ({best[1] / N:.2f} ns/element)"
                     if best else "none")
    print(f"| {fn} | " + " | ".join(cells) + " |")
print()
print("The f32 bars: mul_slice and rotate_slice at most 0.5 of glam's plain loop, rotate_many at "
      "most 0.7 of glam's matrix loop.")
print()
print("| function | sv f32 | vs f32 | glam | bar |")
print("|---|---|---|---|---|")
for fn, peer, bar in [("mul_slice", "glam_f32", 0.5), ("rotate_slice", "glam_f32", 0.5),
                      ("rotate_many", "glam_mat_f32", 0.7)]:
    g = "batch/" + fn
    p = ns(g, peer)
    name = "matrix loop" if "mat" in peer else "loop"
    glam = f"{name} ({p / N:.2f} ns/element)" if p else "none"
    print(f"| {fn} | {ratio(ns(g, 'sv_f32'), p)} | {ratio(ns(g, 'vs_f32'), p)} | {glam} | {bar} |")
print()

call_table("Functions with Jacobians, one call per element (`jacobians/<function>`). Ratio = ours "
           "/ what a user pays today: the value and the textbook closed form of the Jacobians "
           "written with the peer's matrices, the faster of glam and nalgebra in each precision.",
           JACOBIANS, prefix="jacobians/")

print("| 1,000,000-element loop | vs f32 / glam f32 |")
print("|---|---|")
for op in ["mul", "rotate", "normalize"]:
    ours = ns("throughput_1m", f"{op}/vs_f32")
    peer = ns("throughput_1m", f"{op}/glam_f32")
    detail = f" ({ours / 1e6:.2f} vs {peer / 1e6:.2f} ns/element)" if ours and peer else ""
    print(f"| {op} | {ratio(ours, peer)}{detail} |")

if len(roots) > 1:
    print()
    print(f"Placement: each contender's spread over the {len(roots)} directories (slowest / "
          f"fastest time); ! marks a spread above {SPREAD_LIMIT:.2f}. Where the peers moved as "
          "much, the host's load more likely moved the group than the placement did. "
          "`--placement` prints the spread of every group, with its peers' largest.")
    print()
    if FULL_PLACEMENT:
        print("| group | sv f64 | vs f64 | sv f32 | vs f32 | peers (largest) |")
        print("|---|---|---|---|---|---|")
    flagged = []
    largest = {"ours": (0.0, ""), "peers": (0.0, "")}

    def spread(group, contender):
        times = per_root(group, contender)
        if len(times) < 2:
            return None
        values = [t for _, t in times]
        return max(values) / min(values), times

    groups = (OPS + NEW_OPS + ["loop/" + op for op in OPS + NEW_OPS] + ["batch/" + f for f in BATCH]
              + ["jacobians/" + f for f in JACOBIANS])
    missing = []
    for g in groups:
        if all(spread(g, c) is None for c in OURS + PEERS):
            missing.append(g)
            continue
        cells = []
        for m in OURS:
            s = spread(g, m)
            if s is None:
                cells.append("n/a")
                continue
            cells.append(f"{s[0]:.2f}" + (" !" if s[0] > SPREAD_LIMIT else ""))
            if s[0] > SPREAD_LIMIT:
                flagged.append((g, m, s[1]))
            largest["ours"] = max(largest["ours"], (s[0], f"{g} {m}"))
        peers = [(s[0], p) for p, s in ((p, spread(g, p)) for p in PEERS) if s]
        for sp, p in peers:
            largest["peers"] = max(largest["peers"], (sp, f"{g} {p}"))
        top = f"{max(peers)[0]:.2f}" if peers else "n/a"
        if FULL_PLACEMENT:
            print(f"| {g} | " + " | ".join(cells) + f" | {top} |")
    if FULL_PLACEMENT:
        print()
    for who in ["ours", "peers"]:
        sp, where = largest[who]
        if where:
            print(f"Largest spread of {who}: {sp:.2f} ({where}).")
    print()
    if missing:
        print("Not measured in two directories: " + ", ".join(missing) + ".")
    if flagged:
        print(f"Spread above {SPREAD_LIMIT:.2f} (ns/element in each directory):")
        for g, m, times in flagged:
            print(f"- {g} {m}: " + ", ".join(f"{t / N:.2f} ({r})" for r, t in times))
    else:
        print(f"No contender of ours moved by more than {SPREAD_LIMIT:.2f}.")
