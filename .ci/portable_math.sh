#!/usr/bin/env bash
# The physics (lattice → bodies and beams → contacts and forces → integrator →
# breaking → fragments: the whole brittle-core crate) must give the same
# bits on every machine. Refused there: mul_add (a fused multiply-add where
# the hardware has one, two roundings where not), powi (LLVM's expansion is
# not specified) and the platform's transcendental functions (sin, cos, exp,
# ln, ... of std call the C library: glibc picks variants at run time, macOS
# has its own); `libm::` is the portable choice (Cargo.toml). Test modules,
# from `#[cfg(test)]` to the end of a file, are exempt: they compare with
# analytic values, not with other machines.
set -euo pipefail
cd "$(dirname "$0")/.."
# Every Rust file of the core crate: a new module is checked without a list
# to keep up to date.
mapfile -t files < <(find crates/brittle-core/src -name '*.rs' | sort)
if [ "${#files[@]}" -lt 10 ]; then
    echo "portable_math: found ${#files[@]} files under crates/brittle-core/src; is this the workspace root?" >&2
    exit 1
fi
fns='mul_add|powi|powf|sin|cos|tan|asin|acos|atan|atan2|sin_cos|sinh|cosh|tanh|exp|exp2|exp_m1|ln|ln_1p|log|log2|log10|cbrt|hypot'
# Method calls (`x.sin()`) and path calls (`f64::sin(x)`).
pattern="(\\.|f64::|f32::)($fns)\\("
bad=0
for f in "${files[@]}"; do
    # Lines before the file's test module, numbered.
    if hits=$(awk '/^#\[cfg\(test\)\]/{exit} {print FILENAME":"FNR": "$0}' "$f" | grep -E "$pattern"); then
        echo "$hits"
        bad=1
    fi
done
if [ "$bad" = 1 ]; then
    echo "portable_math: the lines above use non-portable arithmetic in the physics; use libm:: (or x * x * x for a power)" >&2
    exit 1
fi
echo "portable_math: ${#files[@]} physics files use only portable arithmetic"
