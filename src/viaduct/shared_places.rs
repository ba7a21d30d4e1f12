//! Poles at the same place on the rails.
//!
//! A levitation and a guidance pole at the same (side, s) (spread guidance poles sit at
//! the levitation poles' places) read and load the same rail shape functions, so the
//! steppers locate such a place once, sum the loads there before spreading them, and
//! read the rail motion there once.

use super::structure::side_index;
use crate::track::Side;

/// For each pole, the first pole at its place.
#[derive(Debug, Clone, Default)]
pub(crate) struct SharedPlaces {
    /// Per pole: the lowest-numbered pole at the same place (itself when none is lower).
    first: Vec<u32>,
}

impl SharedPlaces {
    /// The pattern for the places `at(0..n)` as (side, s bits). The poles ride on one
    /// train, so the pattern stays from step to step: it is checked (one comparison per
    /// pole) and only found again, by sorting, when it no longer holds (a coincidence
    /// the old pattern misses only costs an unshared place, never a wrong one).
    pub fn update(&mut self, n: usize, at: impl Fn(usize) -> (Side, u64)) {
        let holds = self.first.len() == n
            && (self.first.iter().enumerate()).all(|(p, &f)| at(f as usize) == at(p));
        if holds {
            return;
        }
        let key = |p: u32| {
            let (side, s) = at(p as usize);
            (side_index(side), s, p)
        };
        let mut order: Vec<u32> = (0..n as u32).collect();
        order.sort_unstable_by_key(|&p| key(p));
        self.first = (0..n as u32).collect();
        for w in order.windows(2) {
            if at(w[0] as usize) == at(w[1] as usize) {
                self.first[w[1] as usize] = self.first[w[0] as usize];
            }
        }
    }

    /// The first pole at pole `p`'s place (≤ p).
    #[inline]
    pub fn first(&self, p: usize) -> usize {
        self.first[p] as usize
    }

    /// Per pole, the first pole at its place.
    pub fn firsts(&self) -> &[u32] {
        &self.first
    }

    /// Whether any two poles share a place.
    #[cfg(test)]
    pub fn any(&self) -> bool {
        self.first.iter().enumerate().any(|(p, &f)| f as usize != p)
    }

    /// Each pole's value into `out`: `own(p)` for the first pole at a place, the first
    /// one's value for the others (they read the same rail there).
    pub fn read<T: Copy>(&self, mut own: impl FnMut(usize) -> T, out: &mut Vec<T>) {
        out.clear();
        for (p, &f) in self.first.iter().enumerate() {
            let v = if (f as usize) < p {
                out[f as usize]
            } else {
                own(p)
            };
            out.push(v);
        }
    }

    /// Sum `load(p)` over the poles at each place into `sums[first]` (zero elsewhere;
    /// without shared places `sums[p]` is `load(p)`).
    pub fn sum_loads(&self, load: impl Fn(usize) -> [f64; 2], sums: &mut Vec<[f64; 2]>) {
        sums.clear();
        sums.resize(self.first.len(), [0.0; 2]);
        for (p, &f) in self.first.iter().enumerate() {
            let [fy, fz] = load(p);
            let s = &mut sums[f as usize];
            s[0] += fy;
            s[1] += fz;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn poles_at_one_place_point_to_the_first_and_sum_their_loads() {
        let pts = [
            (Side::Left, 1.0),
            (Side::Right, 1.0),
            (Side::Left, 2.0),
            (Side::Left, 1.0),
            (Side::Right, 1.0),
        ];
        let at = |p: usize| (pts[p].0, f64::to_bits(pts[p].1));
        let mut sp = SharedPlaces::default();
        sp.update(pts.len(), at);
        assert_eq!(sp.firsts(), &[0, 1, 2, 0, 1]);
        assert!(sp.any());
        let mut sums = Vec::new();
        sp.sum_loads(|p| [p as f64, 10.0 * p as f64], &mut sums);
        assert_eq!(
            sums,
            vec![[3.0, 30.0], [5.0, 50.0], [2.0, 20.0], [0.0; 2], [0.0; 2]]
        );
        // Only the first pole at a place is read; the others take its value.
        let mut read = Vec::new();
        let mut asked = Vec::new();
        sp.read(
            |p| {
                asked.push(p);
                10 * p
            },
            &mut read,
        );
        assert_eq!(asked, vec![0, 1, 2]);
        assert_eq!(read, vec![0, 10, 20, 0, 10]);
        // A moved pole breaks the pattern; it is found again.
        let moved = |p: usize| {
            if p == 3 {
                (Side::Left, 9.0f64.to_bits())
            } else {
                at(p)
            }
        };
        sp.update(pts.len(), moved);
        assert_eq!(sp.firsts(), &[0, 1, 2, 3, 1]);
        let alone = |p: usize| (Side::Left, (p as f64).to_bits());
        sp.update(3, alone);
        assert!(!sp.any());
    }
}
