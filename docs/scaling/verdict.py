#!/usr/bin/env python3
"""The scaling study's exponents and verdict, read from `brittle analyze`'s
summary.json files by the rule docs/SCALING.md fixed before the reading
("How the verdict will be read", docs/scaling/HISTORY.md).

The rule, as this script applies it:

* the primary window is L >= 20, read at 1 ms/cm and at 0.75 ms/cm x R
  (two summary.json files: `analyze --radii 20,...` with and without
  `--observed-at 7.5e-4`);
* a class is excluded by an exponent when its value lies outside that
  exponent's 95% interval in the primary window at both times;
* the exponents that can exclude: nu from the shift of e_c(L) of m_2/m_tot
  and of M2/M1 (a class is excluded by nu only if both shifts exclude it),
  beta/nu from m_max/m_tot at e_c(L) (m_max/m_tot ~ L^(-beta/nu)), and
  gamma/nu from the M2/M1 peak height, but only if that height's local
  exponent between the two largest sizes is at most d = 2 (else the height
  is pre-asymptotic and says nothing of gamma/nu);
* the verdict: "consistent with X" if no exponent excludes X and at least
  one excludes the other class (2D Ising against 2D percolation); "neither"
  if each is excluded; otherwise "undecided". The discontinuous scenario is
  read the same way and reported beside them;
* it stands only if the late fall of E_c after 1 ms/cm does not change
  with L (docs/scaling/ec_shift.py times): this script cannot see that and
  says so.

Usage:
    python3 verdict.py PRIMARY_1MS.json PRIMARY_075MS.json [OTHER.json ...]
    python3 verdict.py --self-test     (the rule on made-up readings)

Every file is also tabulated (its exponents with their intervals), so the
all-size windows can be set beside the primary one. Standard library only.
"""

import json
import math
import sys

D = 2.0
CLASSES = [
    ("2D Ising", {"nu": 1.0, "beta_nu": 1.0 / 8.0, "gamma_nu": 7.0 / 4.0}),
    ("2D percolation", {"nu": 4.0 / 3.0, "beta_nu": 5.0 / 48.0, "gamma_nu": 43.0 / 24.0}),
    ("discontinuous (d = 2)", {"nu": 1.0 / D, "beta_nu": 0.0, "gamma_nu": D}),
]


def interval(i, negate=False):
    """(value, lo, hi) of a summary.json interval, or None; negated for an
    exponent that is minus the fitted one."""
    if not i:
        return None
    v, lo, hi = i["value"], i.get("lo"), i.get("hi")
    if negate:
        v, lo, hi = -v, None if hi is None else -hi, None if lo is None else -lo
    return v, lo, hi


def exponents(summary):
    """The exponents of one analysis: name -> (value, lo, hi) or None."""
    fs = summary["finite_size"]
    m2, mb = fs["m2_frac"], fs["m2_over_m1"]
    shift = lambda o: interval(o["shift_law"]["nu"]) if o.get("shift_law") else None
    law = lambda o, k: interval(o[k]["exponent"]) if o.get(k) else None
    mmax = fs.get("m_max_at_ec") or {}
    return {
        "nu_m2": shift(m2),
        "nu_mbar": shift(mb),
        "beta_nu": interval(mmax["law"]["exponent"], negate=True) if mmax.get("law") else None,
        "gamma_nu": law(mb, "height_law"),
        "m2_height": law(m2, "height_law"),
        "fwhm_m2": law(m2, "width_law"),
        "fwhm_mbar": law(mb, "width_law"),
    }


def local_exponent(summary):
    """The M2/M1 height's local exponent between the two largest sizes."""
    rows = summary["finite_size"]["m2_over_m1"]["per_radius"]
    a, b = rows[-2], rows[-1]
    return math.log(b["height"]["value"] / a["height"]["value"]) / math.log(b["size"] / a["size"])


def outside(value, i):
    """Whether `value` lies outside the interval i (an open end holds all)."""
    if i is None:
        return False
    _, lo, hi = i
    return (lo is not None and value < lo) or (hi is not None and value > hi)


def excluded_by(exps, cls, gamma_counts):
    """The exponents of one reading that exclude the class `cls`."""
    out = []
    if outside(cls["nu"], exps["nu_m2"]) and outside(cls["nu"], exps["nu_mbar"]):
        out.append("nu (both shifts)")
    if outside(cls["beta_nu"], exps["beta_nu"]):
        out.append("beta/nu (m_max at e_c)")
    if gamma_counts and outside(cls["gamma_nu"], exps["gamma_nu"]):
        out.append("gamma/nu (M2/M1 height)")
    return out


def fmt(i):
    if i is None:
        return "—"
    v, lo, hi = i
    ends = ", ".join("open" if e is None else f"{e:.2f}" for e in (lo, hi))
    return f"{v:.2f} [{ends}]"


def label(summary, path):
    fs = summary["finite_size"]
    at = summary.get("observed_at")
    time = f"{at * 1e3:g} ms/cm" if at else "the runs' end"
    sizes = ", ".join(f"{s:g}" for s in fs["sizes"])
    return f"{path}: L = {sizes} at {time}"


def verdict_of(primary):
    """(verdict, {class: exponents excluding it}) of the two primary readings."""
    gamma_counts = all(local_exponent(s) <= D for s in primary)
    excl = {}
    for name, cls in CLASSES:
        both = [set(excluded_by(exponents(s), cls, gamma_counts)) for s in primary]
        excl[name] = sorted(both[0] & both[1])
    ising, perc = excl["2D Ising"], excl["2D percolation"]
    if ising and perc:
        verdict = "neither"
    elif not ising and perc:
        verdict = "consistent with 2D Ising"
    elif ising and not perc:
        verdict = "consistent with 2D percolation"
    else:
        verdict = "undecided"
    return verdict, excl, gamma_counts


def made_up(nu, beta_nu, gamma_nu, heights=(100.0, 330.0)):
    """A summary.json with these exponents (value, lo, hi) and two sizes'
    M2/M1 heights (L = 40 and 60), for the self-test."""
    i = lambda t: {"value": t[0], "lo": t[1], "hi": t[2]}
    rows = [
        {"size": 40.0, "height": {"value": heights[0]}},
        {"size": 60.0, "height": {"value": heights[1]}},
    ]
    shift = {"nu": i(nu)}
    return {
        "finite_size": {
            "sizes": [40.0, 60.0],
            "m2_frac": {"shift_law": shift, "per_radius": rows},
            "m2_over_m1": {"shift_law": shift, "height_law": {"exponent": i(gamma_nu)}, "per_radius": rows},
            # m_max/m_tot ~ L^(-beta/nu): the fitted exponent is minus beta/nu.
            "m_max_at_ec": {"law": {"exponent": i((-beta_nu[0], -beta_nu[2], -beta_nu[1]))}},
        }
    }


def self_test():
    wide = (1.0, 0.25, 20.0)
    # Nothing narrow: undecided.
    s = made_up(wide, (0.1, -0.5, 0.5), (1.8, 1.0, 2.5))
    assert verdict_of([s, s])[0] == "undecided"
    # nu = 1.0 +- 0.1 at both times: percolation (4/3) and the jump (1/2) out.
    s = made_up((1.0, 0.9, 1.1), (0.1, -0.5, 0.5), (1.8, 1.0, 2.5))
    v, excl, _ = verdict_of([s, s])
    assert v == "consistent with 2D Ising", v
    assert excl["2D percolation"] == ["nu (both shifts)"] and excl["discontinuous (d = 2)"]
    # ... but only if it excludes at both times.
    t = made_up(wide, (0.1, -0.5, 0.5), (1.8, 1.0, 2.5))
    assert verdict_of([s, t])[0] == "undecided"
    # gamma/nu = 2.0 +- 0.05 excludes both classes when the height's local
    # exponent is at most d (100 -> 200 from L = 40 to 60: 1.71) ...
    s = made_up(wide, (0.1, -0.5, 0.5), (2.0, 1.95, 2.05), heights=(100.0, 200.0))
    assert verdict_of([s, s])[0] == "neither"
    # ... and counts for nothing when it exceeds d (100 -> 330: 2.94).
    s = made_up(wide, (0.1, -0.5, 0.5), (2.0, 1.95, 2.05), heights=(100.0, 330.0))
    v, _, counts = verdict_of([s, s])
    assert v == "undecided" and not counts
    # beta/nu = 0.0 +- 0.05: both classes out (0.125, 0.104), the jump in.
    s = made_up(wide, (0.0, -0.05, 0.05), (1.8, 1.0, 2.5))
    v, excl, _ = verdict_of([s, s])
    assert v == "neither" and not excl["discontinuous (d = 2)"]
    print("self-test passed")
    return 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    if len(argv) < 3:
        print(__doc__)
        return 2
    summaries = [json.load(open(p)) for p in argv[1:]]
    names = [
        ("nu_m2", "nu, shift of m_2's peak"),
        ("nu_mbar", "nu, shift of M2/M1's peak"),
        ("beta_nu", "beta/nu, m_max/m_tot at e_c(L)"),
        ("gamma_nu", "gamma/nu, M2/M1 peak height"),
        ("m2_height", "m_2/m_tot peak height ~ L^s"),
        ("fwhm_m2", "FWHM of m_2 ~ L^s"),
        ("fwhm_mbar", "FWHM of M2/M1 ~ L^s"),
    ]
    for s, p in zip(summaries, argv[1:]):
        print(f"## {label(s, p)}")
        e = exponents(s)
        for k, text in names:
            print(f"  {text:34s} {fmt(e[k])}")
        print(f"  M2/M1 height's local exponent between the two largest sizes: {local_exponent(s):.2f}")
        print()
    primary = summaries[:2]
    print("## The verdict (primary window, the first two files)")
    verdict, excl, gamma_counts = verdict_of(primary)
    if not gamma_counts:
        print("  gamma/nu does not count: the M2/M1 height's local exponent between the two")
        print("  largest sizes exceeds d = 2 at one of the two times.")
    for name, _ in CLASSES:
        said = ", ".join(excl[name]) if excl[name] else "nothing"
        print(f"  {name:24s} excluded by: {said}")
    print(f"  verdict: {verdict}")
    disc = excl["discontinuous (d = 2)"]
    print(f"  the discontinuous scenario: {'excluded' if disc else 'not excluded'}")
    print("  (it stands only if the late fall after 1 ms/cm does not change with L:")
    print("  ec_shift.py times on observed_long/, per size.)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
