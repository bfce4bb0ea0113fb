//! Fragments (MODEL §1.11): connected components of the graph of intact beams,
//! by union–find. Touching without a beam does not join; a lone polygon is a
//! fragment of one. Fragment ids are ordered by mass, largest first (ties by
//! smallest polygon id), so fragment 0 is the largest.

use glam::DVec2;

/// Union–find with path halving and union by size.
#[derive(Clone, Debug)]
pub struct UnionFind {
    parent: Vec<u32>,
    size: Vec<u32>,
}

impl UnionFind {
    /// `n` singletons.
    pub fn new(n: usize) -> Self {
        UnionFind {
            parent: (0..n as u32).collect(),
            size: vec![1; n],
        }
    }

    /// Representative of `x`'s set.
    pub fn find(&mut self, mut x: usize) -> usize {
        while self.parent[x] as usize != x {
            let p = self.parent[x] as usize;
            self.parent[x] = self.parent[p];
            x = self.parent[x] as usize;
        }
        x
    }

    /// Merge the sets of `a` and `b`.
    pub fn union(&mut self, a: usize, b: usize) {
        let (mut ra, mut rb) = (self.find(a), self.find(b));
        if ra == rb {
            return;
        }
        if self.size[ra] < self.size[rb] {
            std::mem::swap(&mut ra, &mut rb);
        }
        self.parent[rb] = ra as u32;
        self.size[ra] += self.size[rb];
    }
}

/// One fragment.
#[derive(Clone, Debug, PartialEq)]
pub struct Fragment {
    /// Polygon ids, ascending.
    pub polygons: Vec<usize>,
    /// Mass m_f = Σ m_i (g).
    pub mass: f64,
    /// Centre of mass (cm).
    pub x: DVec2,
    /// Centre-of-mass velocity V_f = Σ m_i V_i / m_f (cm/s).
    pub v: DVec2,
    /// Translational kinetic energy ½ m_f V_f² (erg).
    pub kinetic_energy: f64,
    /// Kinetic energy about the centre of mass: rotation of the polygons plus
    /// their motion relative to V_f (erg).
    pub internal_kinetic_energy: f64,
}

/// Fragments of polygons with masses `mass`, inertias `inertia`, positions `x`,
/// velocities `v` and angular velocities `omega`, joined by the `(i, j)` pairs
/// in `bonds`. Also returns the fragment id of every polygon.
pub fn find_fragments(
    mass: &[f64],
    inertia: &[f64],
    x: &[DVec2],
    v: &[DVec2],
    omega: &[f64],
    bonds: impl Iterator<Item = (usize, usize)>,
) -> (Vec<Fragment>, Vec<usize>) {
    let n = mass.len();
    let mut uf = UnionFind::new(n);
    for (i, j) in bonds {
        uf.union(i, j);
    }
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); n];
    for k in 0..n {
        let r = uf.find(k);
        members[r].push(k);
    }
    let mut frags: Vec<Fragment> = members
        .into_iter()
        .filter(|m| !m.is_empty())
        .map(|polygons| {
            let m: f64 = polygons.iter().map(|&k| mass[k]).sum();
            let cx = polygons.iter().map(|&k| x[k] * mass[k]).sum::<DVec2>() / m;
            let cv = polygons.iter().map(|&k| v[k] * mass[k]).sum::<DVec2>() / m;
            let internal = polygons
                .iter()
                .map(|&k| {
                    0.5 * mass[k] * (v[k] - cv).length_squared()
                        + 0.5 * inertia[k] * omega[k] * omega[k]
                })
                .sum();
            Fragment {
                polygons,
                mass: m,
                x: cx,
                v: cv,
                kinetic_energy: 0.5 * m * cv.length_squared(),
                internal_kinetic_energy: internal,
            }
        })
        .collect();
    frags.sort_by(|a, b| {
        b.mass
            .total_cmp(&a.mass)
            .then(a.polygons[0].cmp(&b.polygons[0]))
    });
    let mut id = vec![0; n];
    for (f, frag) in frags.iter().enumerate() {
        for &k in &frag.polygons {
            id[k] = f;
        }
    }
    (frags, id)
}

/// The paper's single-event moments M_k = Σ m_i^k − m_max^k (largest excluded),
/// for fragment masses sorted largest first. Returns (M1, M2).
pub fn moments(masses_desc: &[f64]) -> (f64, f64) {
    // Folds from +0.0: an empty float `sum()` is −0.0.
    let rest = masses_desc.iter().skip(1);
    (
        rest.clone().fold(0.0, |a, m| a + m),
        rest.fold(0.0, |a, m| a + m * m),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn components_masses_and_velocities() {
        let mass = [1.0, 2.0, 3.0, 4.0, 5.0];
        let inertia = [0.0; 5];
        let x = [
            DVec2::ZERO,
            DVec2::X,
            DVec2::Y,
            DVec2::ONE,
            DVec2::splat(3.0),
        ];
        let v = [DVec2::X, DVec2::ZERO, DVec2::ZERO, DVec2::Y, DVec2::ZERO];
        let omega = [0.0; 5];
        // Chains 0–1 and 2–3; 4 alone.
        let (f, id) = find_fragments(
            &mass,
            &inertia,
            &x,
            &v,
            &omega,
            [(0, 1), (3, 2)].into_iter(),
        );
        assert_eq!(f.len(), 3);
        assert_eq!(f[0].polygons, vec![2, 3]);
        assert_eq!(f[0].mass, 7.0);
        assert!((f[0].v - DVec2::new(0.0, 4.0 / 7.0)).length() < 1e-15);
        assert_eq!(f[1].polygons, vec![4]);
        assert_eq!(f[2].polygons, vec![0, 1]);
        assert!((f[2].x - DVec2::new(2.0 / 3.0, 0.0)).length() < 1e-15);
        assert_eq!(id, vec![2, 2, 0, 0, 1]);
        // Total kinetic energy = translational + internal.
        let total: f64 = (0..5).map(|k| 0.5 * mass[k] * v[k].length_squared()).sum();
        let split: f64 = f
            .iter()
            .map(|f| f.kinetic_energy + f.internal_kinetic_energy)
            .sum();
        assert!((total - split).abs() < 1e-14);
        assert_eq!(moments(&[7.0, 5.0, 3.0]), (8.0, 34.0));
        let (m1, m2) = moments(&[7.0]);
        assert!(m1 == 0.0 && m1.is_sign_positive() && m2.is_sign_positive());
    }
}
