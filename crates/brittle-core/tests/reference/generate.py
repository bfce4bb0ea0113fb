"""Writes the reference cases tests/reference/*.toml: small hand-built
configurations with the forces, torques and energies that MODEL.md's
equations give, worked out here by hand in plain Python (no brittle code),
as LAMMPS keeps its force-style reference files. tests/reference.rs builds
each case, takes one step from rest (the predicted state is then the state
itself, and the corrector leaves r2 = F/m) and compares within the case's
epsilon.

    python3 crates/brittle-core/tests/reference/generate.py   # rewrites the files

Units cgs: cm, g, s, dyne, dyne cm, erg.
"""

import math
from pathlib import Path

HERE = Path(__file__).parent


def square(x0, y0, s=1.0):
    return [(x0, y0), (x0 + s, y0), (x0 + s, y0 + s), (x0, y0 + s)]


def cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


def fmt(v):
    return repr(float(v))


def write(name, doc, config, polygons, sides, state, forces, energies, epsilon):
    lines = [f"# {line}".rstrip() for line in doc.strip().splitlines()]
    lines += ["# Written by generate.py; do not edit by hand.", ""]
    lines.append(f"epsilon = {fmt(epsilon)}")
    lines.append("")
    lines.append("[config]")
    for k, v in config.items():
        lines.append(f"{k} = {v if isinstance(v, str) else fmt(v)}")
    for p in polygons:
        lines.append("")
        lines.append("[[polygon]]")
        lines.append("vertices = [" + ", ".join(f"[{fmt(x)}, {fmt(y)}]" for x, y in p) + "]")
    for i, j, a, b in sides:
        lines.append("")
        lines.append("[[side]]")
        lines.append(f"i = {i}")
        lines.append(f"j = {j}")
        lines.append(f"a = [{fmt(a[0])}, {fmt(a[1])}]")
        lines.append(f"b = [{fmt(b[0])}, {fmt(b[1])}]")
    lines.append("")
    lines.append("[state]")
    lines.append("# Displacement dx, dy (cm) and rotation dphi (rad) of each polygon from its place above.")
    lines.append("moves = [" + ", ".join("[" + ", ".join(fmt(v) for v in m) + "]" for m in state) + "]")
    lines.append("")
    lines.append("[expected]")
    lines.append("# Force fx, fy (dyne) and torque (dyne cm) on each polygon.")
    lines.append("forces = [" + ", ".join("[" + ", ".join(fmt(v) for v in f) + "]" for f in forces) + "]")
    for k, v in energies.items():
        lines.append(f"{k} = {fmt(v)}")
    (HERE / f"{name}.toml").write_text("\n".join(lines) + "\n")


def bonded_pair():
    """Two unit squares bonded across x = 1; the right one pulled by 0.01 cm
    along x and turned by 0.004 rad: ε = 0.01, θ_i = 0, θ_j = 0.004 (below
    the breaking rule: 0.11 + 0.23 < 1), Euler–Bernoulli (Φ = 0), no contact
    (the gap, 0.01 cm, is wider than the turned corner's 0.002 cm)."""
    E_b, h, d = 1e9, 1.0, 1.0
    l0, dx, th_j = 1.0, 0.01, 0.004
    th_i = 0.0
    eps = dx / l0
    A, I = d * h, h * d**3 / 12
    N = E_b * A * eps
    M_i = E_b * I / l0 * (4 * th_i + 2 * th_j)
    M_j = E_b * I / l0 * (2 * th_i + 4 * th_j)
    # Over the current length l: the exact −∂U/∂y (θ holds the chord's
    # angle, whose derivative across the beam is 1/l), and the net torque is
    # then zero exactly. MODEL §1.5 writes l_0, its small-strain form; the two
    # differ by ε (1% here), so the case tells them apart.
    l = l0 + dx
    T = (M_i + M_j) / l
    # x̂ = (1, 0), ŷ = (0, 1): on i +N x̂ − T ŷ, −M_i; on j −N x̂ + T ŷ, −M_j.
    forces = [(N, -T, -M_i), (-N, T, -M_j)]

    def energy(q):
        """U_b of MODEL §1.5 at q = (x, y, φ) of both polygons."""
        (xi, yi, pi), (xj, yj, pj) = q[:3], q[3:]
        ll = math.hypot(xj - xi, yj - yi)
        alpha = math.atan2(yj - yi, xj - xi)
        ti, tj = pi - alpha, pj - alpha
        return 0.5 * E_b * A / l0 * (ll - l0) ** 2 + 2 * E_b * I / l0 * (ti**2 + ti * tj + tj**2)

    q = [0.5, 0.5, 0.0, 1.5 + dx, 0.5, th_j]
    U = energy(q)
    # The forces are −∂U/∂q: checked by central differences (step 1e-7;
    # truncation ~1e-14, rounding ~1e-16 U/1e-7 ~ 1e-6 of the forces here).
    for k in range(6):
        up, dn = list(q), list(q)
        up[k] += 1e-7
        dn[k] -= 1e-7
        grad = (energy(up) - energy(dn)) / 2e-7
        assert abs(-grad - forces[k // 3][k % 3]) < 1e-5 * abs(N), (k, -grad, forces[k // 3][k % 3])
    write(
        "bonded_pair",
        bonded_pair.__doc__
        + "\nMODEL.md §1.5: N = E_b A_b ε, M = (E_b I_b/l_0)(4θ + 2θ'), T = (M_i + M_j)/l with the\n"
        + "current length l (the exact −∂U/∂y; MODEL writes l_0, 1% off here); −∂U/∂q checked\n"
        + "by central differences in generate.py.",
        dict(beam_modulus=E_b, thickness=h, beam_model='"euler-bernoulli"'),
        [square(0, 0), square(1, 0)],
        [(0, 1, (1.0, 0.0), (1.0, 1.0))],
        [(0, 0, 0), (dx, 0, th_j)],
        forces,
        dict(beam_elastic=U),
        # Rounding of l − l_0 from centres ~1 cm: ~1e-16/ε relative.
        1e-9,
    )


def clip(subject, clipper):
    """Sutherland–Hodgman: subject ∩ clipper (both convex, counter-clockwise)."""
    out = subject
    for k in range(len(clipper)):
        a, b = clipper[k], clipper[(k + 1) % len(clipper)]
        inside = lambda p: cross((b[0] - a[0], b[1] - a[1]), (p[0] - a[0], p[1] - a[1])) >= 0
        src, out = out, []
        for m in range(len(src)):
            p, q = src[m], src[(m + 1) % len(src)]
            if inside(q):
                if not inside(p):
                    out.append(meet(p, q, a, b))
                out.append(q)
            elif inside(p):
                out.append(meet(p, q, a, b))
    return out


def meet(p, q, a, b):
    r, s = (q[0] - p[0], q[1] - p[1]), (b[0] - a[0], b[1] - a[1])
    t = cross((a[0] - p[0], a[1] - p[1]), s) / cross(r, s)
    return (p[0] + t * r[0], p[1] + t * r[1])


def area_centroid(poly):
    A = cx = cy = 0.0
    for k in range(len(poly)):
        (x0, y0), (x1, y1) = poly[k], poly[(k + 1) % len(poly)]
        c = x0 * y1 - x1 * y0
        A += c
        cx += (x0 + x1) * c
        cy += (y0 + y1) * c
    A /= 2
    return A, (cx / (6 * A), cy / (6 * A))


def contact_cluster():
    """Three unbonded unit squares that overlap pairwise at rest: A = [0,1]²,
    B = A + (0.9, 0.2), C = A + (0.3, 0.95). Each overlap is a rectangle
    whose boundaries cross at two points (the contact line); the force is
    E_p h A_ov / L_c along the line's normal from i to j, at the overlap's
    centroid, L_c = 2 r_i r_j/(r_i + r_j) = r = √(1/π) for equal areas. At rest
    there is no damping and no friction."""
    E_p, h = 1e10, 1.0
    polys = [square(0, 0), square(0.9, 0.2), square(0.3, 0.95)]
    centres = [(x[0][0] + 0.5, x[0][1] + 0.5) for x in polys]
    r = math.sqrt(1.0 / math.pi)
    L_c = 2 * r * r / (r + r)
    # The two boundary crossings of each overlap rectangle, by hand.
    lines = {
        (0, 1): ((0.9, 1.0), (1.0, 0.2)),
        (0, 2): ((0.3, 1.0), (1.0, 0.95)),
        (1, 2): ((0.9, 0.95), (1.3, 1.2)),
    }
    F = [[0.0, 0.0, 0.0] for _ in polys]
    for (i, j), (s1, s2) in lines.items():
        ov = clip(polys[i], polys[j])
        A_ov, xc = area_centroid(ov)
        t = (s2[0] - s1[0], s2[1] - s1[1])
        n = (t[1], -t[0])
        ln = math.hypot(*n)
        n = (n[0] / ln, n[1] / ln)
        dij = (centres[j][0] - centres[i][0], centres[j][1] - centres[i][1])
        if n[0] * dij[0] + n[1] * dij[1] < 0:
            n = (-n[0], -n[1])
        Fn = E_p * h * A_ov / L_c
        Fj = (Fn * n[0], Fn * n[1])
        for k, f in ((j, Fj), (i, (-Fj[0], -Fj[1]))):
            F[k][0] += f[0]
            F[k][1] += f[1]
            F[k][2] += cross((xc[0] - centres[k][0], xc[1] - centres[k][1]), f)
    write(
        "contact_cluster",
        contact_cluster.__doc__ + "\nMODEL.md §1.7: F_n = E_p h A_ov / L_c, τ = (x_c − X) × F.",
        # No beams: no ω_max for the automatic step, so a fixed one.
        dict(grain_modulus=E_p, thickness=h, damping_ratio=0.1, friction=0.3, time_step=1e-7),
        polys,
        [],
        [(0, 0, 0)] * 3,
        [tuple(f) for f in F],
        dict(beam_elastic=0.0),
        # Areas and centroids of clipped polygons at ~1 cm: rounding ~1e-15.
        1e-9,
    )


if __name__ == "__main__":
    bonded_pair()
    contact_cluster()
