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
                let r = [
                    &self.gear.r[0][..],
                    &self.gear.r[1][..],
                    &self.gear.r[2][..],
                ];
                let event = break_test(
                    &self.beams,
                    &self.cfg,
                    b,
                    End::of(r, i),
                    End::of(r, j),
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
            // Under "crossing" the impulse back to t_c changed the kinetic
            // energy; the rest of the beam's energy is what cracking took.
            let released = e.energy - self.release_load(e.beam, e.time - self.time);
            self.new_breaks[n].energy = released;
            self.ledger.cracking += released;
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
    ///
    /// Under `break_moment = "crossing"` the break came `delay` (s) after
    /// this step's end (negative: before it), at the rule's crossing t_c.
    /// The beam's impulse over that interval, the trapezoid (u/2)(F(0) +
    /// F(u)) of its load now and at the state moved on by u = `delay` at the
    /// ends' rates and accelerations, is added to the two polygons' velocities (for u < 0
    /// taken back), its net torque about their centres now removed half from
    /// each end's moment so that L is kept as the beam's own load keeps it.
    /// Returns the kinetic energy (erg) this changed: the beam's energy now
    /// less it is the energy at t_c to second order in u (the ½ J²/m of the
    /// impulse is the ½ F²u²/m the extrapolation leaves out of F(u)'s
    /// state), and booking it as cracking keeps the ledger exact.
    fn release_load(&mut self, b: usize, delay: f64) -> f64 {
        let (i, j) = (self.beams.i[b] as usize, self.beams.j[b] as usize);
        let r = [
            &self.gear.r[0][..],
            &self.gear.r[1][..],
            &self.gear.r[2][..],
        ];
        let (end_i, end_j) = (End::of(r, i), End::of(r, j));
        // At the state moved on by t at the rates (`curved`: and at the
        // accelerations, the beam's own pull among them).
        let load = |t: f64, curved: bool| {
            let ((xi, pi), (xj, pj)) = if curved {
                (end_i.along(t), end_j.along(t))
            } else {
                (end_i.ahead(t), end_j.ahead(t))
            };
            let k = self.beams.kinematics(b, xi, xj, pi, pj);
            let resp = self.beams.response(b, &k);
            let f = resp.force_on_i(k.axis);
            [f.x, f.y, -resp.moment_i, -f.x, -f.y, -resp.moment_j]
        };
        let dt = self.gear.dt;
        let now = load(0.0, false);
        let rate =
            (self.cfg.integrator == Integrator::Gear).then(|| (load(dt, false), load(-dt, false)));
        let impulse = (self.cfg.break_moment == BreakMoment::Crossing && delay != 0.0).then(|| {
            let at = load(delay, true);
            let mut imp: [f64; 6] = std::array::from_fn(|n| 0.5 * (now[n] + at[n]) * delay);
            // Net angular impulse about the origin, x_i × J_i + x_j × J_j +
            // J_φi + J_φj with J_j = −J_i.
            let (xi, xj) = (self.centre(i).0, self.centre(j).0);
            let torque = cross(xi - xj, DVec2::new(imp[0], imp[1])) + imp[2] + imp[5];
            imp[2] -= 0.5 * torque;
            imp[5] -= 0.5 * torque;
            imp
        });
        let dofs = [3 * i, 3 * i + 1, 3 * i + 2, 3 * j, 3 * j + 1, 3 * j + 2];
        let inv = &self.gear.inv_mass;
        let mut kinetic = 0.0;
        for (n, &d) in dofs.iter().enumerate() {
            self.gear.r[2][d] -= now[n] * inv[d];
            if let Some((later, earlier)) = &rate {
                self.gear.r[3][d] -= (later[n] - earlier[n]) / (2.0 * dt) * inv[d];
            }
            if let Some(imp) = &impulse
                && inv[d] > 0.0
            {
                let dv = imp[n] * inv[d];
                kinetic += imp[n] * (self.gear.r[1][d] + 0.5 * dv);
                self.gear.r[1][d] += dv;
            }
        }
        kinetic
    }
}

/// A beam's end in the corrected state: centre (cm), angle (rad), velocity
/// (cm/s), angular velocity (rad/s), acceleration (cm/s²) and angular
/// acceleration (rad/s²).
#[derive(Clone, Copy)]
pub(super) struct End {
    x: DVec2,
    phi: f64,
    v: DVec2,
    omega: f64,
    a: DVec2,
    alpha: f64,
}

impl End {
    /// Polygon `k` of the positions, rates and accelerations `r` (r0, r1,
    /// r2; x, y, φ per polygon).
    #[inline]
    pub(super) fn of(r: [&[f64]; 3], k: usize) -> End {
        let (x, phi) = centre_in(r[0], k);
        let (v, omega) = centre_in(r[1], k);
        let (a, alpha) = centre_in(r[2], k);
        End {
            x,
            phi,
            v,
            omega,
            a,
            alpha,
        }
    }

    /// Moved on by `t` (s) at its rates.
    #[inline]
    fn ahead(self, t: f64) -> (DVec2, f64) {
        (self.x + self.v * t, self.phi + self.omega * t)
    }

    /// Moved on by `t` (s) at its rates and accelerations: the crossing's
    /// search, to O(t³).
    #[inline]
    fn along(self, t: f64) -> (DVec2, f64) {
        let h = 0.5 * t * t;
        (
            self.x + self.v * t + self.a * h,
            self.phi + self.omega * t + self.alpha * h,
        )
    }
}

/// The breaking rule (MODEL §1.6) applied to beam `b` with ends `i` and `j`
/// of the corrected state at `time` (s), the end of a step of `dt` (s): the
/// break, at `time` (under `"crossing"` at the crossing, within half a step
/// of it), if the rule holds now or half a step on.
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
///
/// Under `break_moment = "crossing"` the moment is t_c itself: bisected
/// between the step end and the half step before it (the rule holds now) or
/// after it (it holds half a step on), along the ends' rates and
/// accelerations (so also the look ahead), to 2⁻³⁰ of the
/// half step; the event's time, strain, angle and mode are those at t_c, its
/// energy the beam's now, from which [`Simulation::break_beams`] takes the
/// kinetic energy of the impulse back to t_c.
pub(super) fn break_test(
    beams: &Beams,
    cfg: &Config,
    b: usize,
    i: End,
    j: End,
    dt: f64,
    time: f64,
) -> Option<BreakEvent> {
    let at = |t: f64| {
        let ((xi, pi), (xj, pj)) = (i.along(t), j.along(t));
        beams.kinematics(b, xi, xj, pi, pj)
    };
    let k = beams.kinematics(b, i.x, j.x, i.phi, j.phi);
    let now = breaks(&k, cfg);
    let crossing = cfg.break_moment == BreakMoment::Crossing;
    let mode = now.or_else(|| {
        if crossing {
            return breaks(&at(0.5 * dt), cfg);
        }
        let ((xi, pi), (xj, pj)) = (i.ahead(0.5 * dt), j.ahead(0.5 * dt));
        breaks(&beams.kinematics(b, xi, xj, pi, pj), cfg)
    })?;
    let energy = beams.energy(b, &k);
    let (delay, k, mode) = if crossing {
        let (mut before, mut after) = if now.is_some() {
            (-0.5 * dt, 0.0)
        } else {
            (0.0, 0.5 * dt)
        };
        if now.is_none() || breaks(&at(before), cfg).is_none() {
            for _ in 0..30 {
                let mid = 0.5 * (before + after);
                if breaks(&at(mid), cfg).is_some() {
                    after = mid;
                } else {
                    before = mid;
                }
            }
        } else {
            // Already past the rule half a step back (a crossing the last
            // step's look ahead missed): the earliest moment this step has.
            after = before;
        }
        let kc = at(after);
        let mode = breaks(&kc, cfg).unwrap_or(mode);
        (after, kc, mode)
    } else {
        (0.0, k, mode)
    };
    let theta = if k.theta_i.abs() >= k.theta_j.abs() {
        k.theta_i
    } else {
        k.theta_j
    };
    Some(BreakEvent {
        beam: b,
        time: time + delay,
        strain: k.strain,
        theta,
        mode,
        energy,
    })
}

/// The breaking test (MODEL §1.7) of domain `d`'s beams near breaking, at
/// its corrected positions, rates and accelerations `r` (r0, r1, r2 of its polygons) at the
/// end of the step (`time`, s): the breaks of its own beams into
/// `d.breaks`, ascending; those whose second end is in another domain into
/// `d.across`, tested once every domain is corrected
/// ([`Simulation::collect_breaks`]).
pub(super) fn test_breaks(
    inputs: &ForceInputs,
    d: &mut Domain,
    r: [&[f64]; 3],
    dt: f64,
    time: f64,
) {
    let end = |k: usize| End::of(r, k - d.lo);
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
