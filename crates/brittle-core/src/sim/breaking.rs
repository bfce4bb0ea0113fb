//! Breaking (MODEL §1.6–1.7): which beams break in a step, and their
//! removal. The rule is tested in the parallel region, domain by domain, at
//! the corrected state and half a step on ([`break_test`]); beams across a
//! domain boundary after it ([`Simulation::collect_breaks`]); then the
//! broken beams leave the lattice in id order, their energy booked as
//! cracking and their load taken out of the integrator's state
//! ([`Simulation::break_beams`]).

use super::*;

impl Simulation {
    /// The breaks of this step in id order: those the domains found, and
    /// those of the beams across a domain boundary, tested now that every
    /// domain is corrected.
    pub(super) fn collect_breaks(&mut self) {
        let time = self.end_of_step();
        self.new_breaks.clear();
        for d in &self.domains {
            self.new_breaks.extend_from_slice(&d.breaks);
        }
        for d in &self.domains {
            for &b in &d.across {
                let b = b as usize;
                let (i, j) = (self.beams.i[b] as usize, self.beams.j[b] as usize);
                let (r0, r1) = (&self.gear.r[0][..], &self.gear.r[1][..]);
                let event = break_test(
                    &self.beams,
                    &self.cfg,
                    b,
                    End::of(r0, r1, i),
                    End::of(r0, r1, j),
                    self.gear.dt,
                    time,
                );
                self.new_breaks.extend(event);
            }
        }
        if self.domains.len() > 1 {
            // Each domain's are ascending; the ledger takes them in id order.
            self.new_breaks.sort_unstable_by_key(|e| e.beam);
        }
    }

    /// Remove the beams that broke in this step (found by
    /// [`Self::forces_and_correct`]), in id order, and book their energy.
    #[inline(never)] // a stage of the step: keep it visible in profiles
    pub(super) fn break_beams(&mut self) {
        for n in 0..self.new_breaks.len() {
            let e = self.new_breaks[n];
            self.beams.intact[e.beam] = false;
            self.ledger.cracking += e.energy;
            self.release_load(e.beam);
        }
        self.breaks.extend_from_slice(&self.new_breaks);
        if !self.new_breaks.is_empty() {
            self.unmark_broken_pairs();
        }
    }

    /// Take the load of beam `b`, which breaks at the end of this step, out
    /// of its two polygons' Gear state: its force and moments from r2, and
    /// their rate of change from r3.
    ///
    /// The corrector set r2 = F/m with the beam's load among F. Left there,
    /// the next predictor would carry it into the next step, and its
    /// corrector would remove it only by the fraction c1/2 of Δa: the beam
    /// would act for about ⅔ Δt after its break, an impulse whose work
    /// (negative, as the beam's ends separate) made the ledger error grow
    /// linearly with Δt (docs/TIMESTEP.md). The load is taken at the
    /// corrected state, where the break is found and r2 stands for the
    /// acceleration; there its forces and moments have no net torque
    /// (T = (M_i + M_j)/l). Its rate, by a central difference along the
    /// velocities over ±Δt, leaves r3 as well: the predictor's Δt²/2 r3 term
    /// is what balances the Δt²/2 F × v term of the angular momentum, so
    /// without it L would drift by ~1e-13 per break. With both, the ledger
    /// error of a break is second order in Δt (`tests/timestep.rs`) and L is
    /// kept to round-off (`tests/conservation.rs`).
    ///
    /// Under velocity Verlet r2 is a_{n+1} = F(x_{n+1})/m, which the next
    /// step's first half kick applies: only r2 is changed (x does not move
    /// in the kick, so `now` is exactly the load the kick used), and the
    /// beam's impulse ends at the break, the trapezoid (Δt/2)(F_n + F_{n+1})
    /// of the step before and nothing after.
    fn release_load(&mut self, b: usize) {
        let (i, j) = (self.beams.i[b] as usize, self.beams.j[b] as usize);
        let load = |t: f64| {
            let ((xi, pi), (xj, pj)) = (self.centre(i), self.centre(j));
            let ((vi, wi), (vj, wj)) = (self.velocity(i), self.velocity(j));
            let k = self
                .beams
                .kinematics(b, xi + vi * t, xj + vj * t, pi + wi * t, pj + wj * t);
            let resp = self.beams.response(b, &k);
            let f = resp.force_on_i(k.axis);
            [f.x, f.y, -resp.moment_i, -f.x, -f.y, -resp.moment_j]
        };
        let dt = self.gear.dt;
        let now = load(0.0);
        let rate = (self.cfg.integrator == Integrator::Gear).then(|| (load(dt), load(-dt)));
        let dofs = [3 * i, 3 * i + 1, 3 * i + 2, 3 * j, 3 * j + 1, 3 * j + 2];
        let inv = &self.gear.inv_mass;
        for (n, &d) in dofs.iter().enumerate() {
            self.gear.r[2][d] -= now[n] * inv[d];
            if let Some((later, earlier)) = &rate {
                self.gear.r[3][d] -= (later[n] - earlier[n]) / (2.0 * dt) * inv[d];
            }
        }
    }
}

/// A beam's end in the corrected state: centre (cm), angle (rad), velocity
/// (cm/s), angular velocity (rad/s).
#[derive(Clone, Copy)]
pub(super) struct End {
    x: DVec2,
    phi: f64,
    v: DVec2,
    omega: f64,
}

impl End {
    /// Polygon `k` of the positions `r0` and rates `r1` (x, y, φ per polygon).
    #[inline]
    pub(super) fn of(r0: &[f64], r1: &[f64], k: usize) -> End {
        let (x, phi) = centre_in(r0, k);
        let (v, omega) = centre_in(r1, k);
        End { x, phi, v, omega }
    }

    /// Moved on by `t` (s) at its rates.
    #[inline]
    fn ahead(self, t: f64) -> (DVec2, f64) {
        (self.x + self.v * t, self.phi + self.omega * t)
    }
}

/// The breaking rule (MODEL §1.6) applied to beam `b` with ends `i` and `j`
/// of the corrected state at `time` (s), the end of a step of `dt` (s): the
/// break at `time` if the rule holds now or half a step on.
///
/// The rule is a threshold crossed at some moment t_c inside a step. Testing
/// it only at the step's end breaks the beam at the first step end after
/// t_c: on average Δt/2 late, with the beam further loaded than the rule
/// allows, an excess of energy E_d linear in Δt (+0.6% in E_d/E_0 at
/// 7.5e-7 s, the one difference between steps that the paired tests of
/// docs/TIMESTEP.md found). Testing also the state extrapolated by Δt/2 at
/// the ends' rates breaks it at the step end nearest t_c: the error of the
/// break's moment is then within ±Δt/2 with zero mean, and the energy's bias
/// second order. The energy booked is the beam's at its removal, the
/// corrected state, so the ledger balances either way.
pub(super) fn break_test(
    beams: &Beams,
    cfg: &Config,
    b: usize,
    i: End,
    j: End,
    dt: f64,
    time: f64,
) -> Option<BreakEvent> {
    let k = beams.kinematics(b, i.x, j.x, i.phi, j.phi);
    let mode = breaks(&k, cfg).or_else(|| {
        let ((xi, pi), (xj, pj)) = (i.ahead(0.5 * dt), j.ahead(0.5 * dt));
        breaks(&beams.kinematics(b, xi, xj, pi, pj), cfg)
    })?;
    let theta = if k.theta_i.abs() >= k.theta_j.abs() {
        k.theta_i
    } else {
        k.theta_j
    };
    Some(BreakEvent {
        beam: b,
        time,
        strain: k.strain,
        theta,
        mode,
        energy: beams.energy(b, &k),
    })
}

/// The breaking test (MODEL §1.7) of domain `d`'s beams near breaking, at
/// its corrected positions and rates `r` (r0, r1 of its polygons) at the
/// end of the step (`time`, s): the breaks of its own beams into
/// `d.breaks`, ascending; those whose second end is in another domain into
/// `d.across`, tested once every domain is corrected
/// ([`Simulation::collect_breaks`]).
pub(super) fn test_breaks(
    inputs: &ForceInputs,
    d: &mut Domain,
    r: (&[f64], &[f64]),
    dt: f64,
    time: f64,
) {
    let end = |k: usize| End::of(r.0, r.1, k - d.lo);
    for &b in &d.near_breaking {
        let j = inputs.beams.j[b as usize] as usize;
        if !(d.lo..d.hi).contains(&j) {
            d.across.push(b);
            continue;
        }
        let i = inputs.beams.i[b as usize] as usize;
        let event = break_test(
            inputs.beams,
            inputs.cfg,
            b as usize,
            end(i),
            end(j),
            dt,
            time,
        );
        d.breaks.extend(event);
    }
}
