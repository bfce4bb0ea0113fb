//! The energy ledger (MODEL §1.6): the work of the contact forces by the
//! trapezoid rule at each step ([`Simulation::account`], the power at the
//! step's end velocities under Verlet), E_d as beams break, and the balance
//! of kinetic, elastic, dissipated and cracking energy against E_0
//! ([`Simulation::energy_balance`]); the momenta beside it.

use super::*;

/// Energy bookkeeping (erg), MODEL §1.6.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Ledger {
    /// Minus the accumulated work of the elastic contact forces, by the
    /// trapezoid rule. The area law is not the gradient of a potential, so
    /// this is not a stored energy: it can end negative (docs/CALIBRATION.md).
    pub contact_elastic: f64,
    /// Energy taken by normal damping: minus its accumulated work.
    pub damping: f64,
    /// Energy taken by friction: minus its accumulated work.
    pub friction: f64,
    /// E_d, the sum of U_b of broken beams.
    pub cracking: f64,
    /// The work of driven platens on the polygons, ∫ Σ F · u dt by the
    /// trapezoid rule (erg): input energy, beside E_0 (0 for the other
    /// loadings, and in ledgers saved before the platens existed).
    #[serde(default)]
    pub platen_work: f64,
    /// Contact power of the previous step, for the trapezoid rule.
    pub(super) last_power: ContactPower,
    /// The platens' power of the previous step (erg/s).
    #[serde(default)]
    pub(super) last_platen_power: f64,
}

/// The energy balance at one moment (erg).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EnergyBalance {
    /// Translational plus rotational kinetic energy of all polygons.
    pub kinetic: f64,
    /// Rotational part of `kinetic`.
    pub kinetic_rotational: f64,
    /// Σ U_b over intact beams.
    pub beam_elastic: f64,
    /// Minus the accumulated work of the elastic contact forces
    /// ([`Ledger::contact_elastic`]; can be negative).
    pub contact_elastic: f64,
    /// E_d.
    pub cracking: f64,
    /// Normal damping and friction together.
    pub damping: f64,
    /// The friction part of `damping`.
    pub friction: f64,
    /// Sum of the above minus the input energy, E_0 and the platens' work
    /// (should stay near 0).
    pub error: f64,
}

impl Simulation {
    /// The summed power of the contact forces on their pairs, in pair order
    /// (each pair from the domain that owns it: the owned pairs of the
    /// domains, in domain order, are the list in order).
    ///
    /// Under velocity Verlet the power is evaluated at the step's end
    /// velocities v_{n+1} (after the second half kick), from each contact's
    /// force parts. Then the trapezoid of the ledger is the scheme's own work
    /// identity: the force F_m acts in two half kicks, and their work on the
    /// kinetic energy is exactly Δt F_m·v_m, so the sum over steps differs
    /// from the ledger's trapezoid only by (Δt²/8) F·F/m at the two ends,
    /// which does not accumulate. At the extrapolated velocity v_n + Δt a_n
    /// (the one the damping force takes) the booking missed
    /// (Δt²/4m) Σ (F_{m+1} − F_m)², which grows as (ω Δt)³ per contact
    /// (5.7e-3 E_0 in 3 ms of the default run at ω_max Δt = 0.4).
    pub(super) fn contact_power(&self) -> ContactPower {
        if self.cfg.integrator == Integrator::Verlet {
            return self.contact_power_at_step_end();
        }
        // The pairs without contact would add ±0, no change.
        let mut power = ContactPower::default();
        for d in &self.domains {
            for &p in &d.owned_power {
                power += p;
            }
        }
        // Then the boundary's, polygon by polygon: after all pairs, so the
        // order does not depend on the domains.
        for d in &self.domains {
            for c in &d.boundary {
                power += c.power;
            }
        }
        power
    }

    /// [`Self::contact_power`] at the corrected velocities, in the same
    /// order (pairs in list order, then the boundary's in polygon order).
    pub(super) fn contact_power_at_step_end(&self) -> ContactPower {
        let r1 = &self.gear.r[1];
        let rate = |k: usize| centre_in(r1, k);
        let walls = self.loading.boundary.walls();
        let mut power = ContactPower::default();
        for d in &self.domains {
            for &(i, j, parts) in &d.owned_parts {
                let ((vi, wi), (vj, wj)) = (rate(i as usize), rate(j as usize));
                power += parts.power(vi, wi, vj, wj);
            }
        }
        for d in &self.domains {
            for (n, c) in d.boundary.iter().enumerate() {
                let (v, w) = rate(d.boundary_polygons[n] as usize);
                let u = walls[c.wall as usize].velocity;
                power += c.parts.power(v, w, DVec2::new(u, 0.0), 0.0);
            }
        }
        power
    }

    /// Trapezoidal update of the contact work integrals.
    pub(super) fn account(&mut self, p: ContactPower) {
        let half_dt = 0.5 * self.gear.dt;
        let l = &mut self.ledger;
        l.contact_elastic -= half_dt * (l.last_power.elastic + p.elastic);
        l.damping -= half_dt * (l.last_power.damping + p.damping);
        l.friction -= half_dt * (l.last_power.friction + p.friction);
        l.last_power = p;
    }

    /// Σ U_b over intact beams at the current state (erg).
    pub fn beam_energy(&self) -> f64 {
        (0..self.beams.len())
            .filter(|&b| self.beams.intact[b])
            .map(|b| {
                let (i, j) = (self.beams.i[b] as usize, self.beams.j[b] as usize);
                let ((xi, pi), (xj, pj)) = (self.centre(i), self.centre(j));
                self.beams
                    .energy(b, &self.beams.kinematics(b, xi, xj, pi, pj))
            })
            .sum()
    }

    /// The energy balance now.
    pub fn energy_balance(&self) -> EnergyBalance {
        let (mut trans, mut rot) = (0.0, 0.0);
        for k in 0..self.bodies.len() {
            let (v, w) = self.velocity(k);
            trans += 0.5 * self.bodies.mass[k] * v.length_squared();
            rot += 0.5 * self.bodies.inertia[k] * w * w;
        }
        let kinetic = trans + rot;
        let beam_elastic = self.beam_energy();
        let l = &self.ledger;
        EnergyBalance {
            kinetic,
            kinetic_rotational: rot,
            beam_elastic,
            contact_elastic: l.contact_elastic,
            cracking: l.cracking,
            damping: l.damping + l.friction,
            friction: l.friction,
            error: kinetic + beam_elastic + l.contact_elastic + l.cracking + l.damping + l.friction
                - self.input_energy(),
        }
    }

    /// Total linear momentum (g cm/s) and angular momentum about the origin
    /// (g cm²/s), orbital plus spin.
    pub fn momentum(&self) -> (DVec2, f64) {
        let (mut p, mut l) = (DVec2::ZERO, 0.0);
        for k in 0..self.bodies.len() {
            let (x, _) = self.centre(k);
            let (v, w) = self.velocity(k);
            let m = self.bodies.mass[k];
            p += v * m;
            l += m * cross(x, v) + self.bodies.inertia[k] * w;
        }
        (p, l)
    }
}
