#!/usr/bin/env bash
# Writes the fuzzer's starting corpus, fuzz/corpus/spec, from the files the corpus test reads:
# the project's spec, the example specs and the kept regressions. Run it before
# `cargo fuzz run spec`; the corpus is not committed, so that it cannot drift from its sources.
set -euo pipefail
cd "$(dirname "$0")/.."
out=fuzz/corpus/spec
mkdir -p "$out"
cp core/spec/quaternions.qspec "$out/project.qspec"
for kind in pass fail run; do
  for f in codegen/tests/examples/$kind/*.qspec; do
    cp "$f" "$out/${kind}_$(basename "$f")"
  done
done
find fuzz/regressions -type f ! -name README.md -exec cp {} "$out/" \;
echo "$(ls "$out" | wc -l) files in $out"
