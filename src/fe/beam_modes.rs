//! The bending modes of a bridge beam alone (the bare deck: the beam's own stiffness and
//! mass, pinned at every support, continuous over the interior ones), and the cut-off of
//! the EN 1990 A2 deck-acceleration check they set.
//!
//! One simply supported span has the closed form `ω_n = (nπ/L)² √(EI/m)`,
//! `φ_n(x) = √(2/(mL)) sin(nπx/L)` (mass-normalised); a continuous beam the eigenpairs of
//! `K φ = ω² M φ` of a dense model with [`DENSE_ELEMENTS_PER_SPAN`] Hermite elements per
//! span (first three modes converged to about 1e-5 in frequency).
//!
//! # References
//! R. D. Blevins, *Formulas for Natural Frequency and Mode Shape* (1979), table 8-1;
//! EN 1990:2002/A1:2005, A2.4.4.2.1(4)P.

use super::beam_element::{consistent_mass, stiffness};
use super::hermite::shape_values;
use crate::model::layout::Span;
use nalgebra::DMatrix;
use std::f64::consts::PI;

/// Elements per span of the dense model of a continuous beam.
pub const DENSE_ELEMENTS_PER_SPAN: usize = 16;

/// The first bending frequencies (Hz, ascending) of a beam over `spans`: the closed form
/// for one span (six modes), else every mode of the dense model.
pub fn beam_frequencies_hz(spans: &[Span]) -> Vec<f64> {
    match spans {
        [one] => (1..=6).map(|n| simply_supported_omega(one, n) / (2.0 * PI)).collect(),
        many => BeamModes::dense(many, DENSE_ELEMENTS_PER_SPAN).omega.iter().map(|w| w / (2.0 * PI)).collect(),
    }
}

/// `ω_n = (nπ/L)² √(EI/m)` of a simply supported span (rad/s).
fn simply_supported_omega(span: &Span, n: usize) -> f64 {
    (n as f64 * PI / span.length_m).powi(2)
        * (span.section.flexural_rigidity_nm2() / span.section.mass_per_length_kg_per_m).sqrt()
}

/// The frequency up to which EN 1990 A2, A2.4.4.2.1 counts the deck acceleration of a
/// beam with bending frequencies `f` (Hz, ascending): `max(30 Hz, 1.5 n0, n3)`.
pub fn en_cut_off_hz(f: &[f64]) -> f64 {
    let n3 = f.get(2).copied().unwrap_or(f[f.len() - 1]);
    30f64.max(1.5 * f[0]).max(n3)
}

/// A beam's modes: circular frequencies and mass-normalised shapes along the beam.
#[derive(Debug, Clone)]
pub struct BeamModes {
    /// Circular frequencies (rad/s, ascending).
    pub omega: Vec<f64>,
    shapes: Shapes,
}

#[derive(Debug, Clone)]
enum Shapes {
    /// One simply supported span: `√(2/(mL)) sin(nπx/L)`.
    Sine { length_m: f64, mass_per_length_kg_per_m: f64 },
    /// The dense model's eigenvectors (one column per mode) over its free DOFs
    /// (`map[2 i]`: deflection of node `i`, `map[2 i + 1]`: its rotation).
    Dense { vectors: DMatrix<f64>, map: Vec<Option<usize>>, element_lengths_m: Vec<f64> },
}

impl BeamModes {
    /// The modes of the beam over `spans`: the closed form for one span (eight modes),
    /// else the dense model's.
    pub fn of(spans: &[Span]) -> Self {
        match spans {
            [one] => Self {
                omega: (1..=8).map(|n| simply_supported_omega(one, n)).collect(),
                shapes: Shapes::Sine {
                    length_m: one.length_m,
                    mass_per_length_kg_per_m: one.section.mass_per_length_kg_per_m,
                },
            },
            many => Self::dense(many, DENSE_ELEMENTS_PER_SPAN),
        }
    }

    /// The dense model with `per_span` elements per span: `K φ = ω² M φ` solved as the
    /// symmetric problem `L⁻¹ K L⁻ᵀ y = ω² y`, `M = L Lᵀ`, `φ = L⁻ᵀ y` (so `φᵀ M φ = 1`).
    pub fn dense(spans: &[Span], per_span: usize) -> Self {
        let n_nodes = spans.len() * per_span + 1;
        let support = |i: usize| i.is_multiple_of(per_span);
        let mut map = vec![None; 2 * n_nodes];
        let mut next = 0;
        for i in 0..n_nodes {
            for (d, fixed) in [(2 * i, support(i)), (2 * i + 1, false)] {
                if !fixed {
                    map[d] = Some(next);
                    next += 1;
                }
            }
        }
        let (mut k, mut m): (DMatrix<f64>, DMatrix<f64>) = (DMatrix::zeros(next, next), DMatrix::zeros(next, next));
        let mut element_lengths_m = vec![];
        for (s, span) in spans.iter().enumerate() {
            let h = span.length_m / per_span as f64;
            let (ke, me) = (
                stiffness(span.section.flexural_rigidity_nm2(), h),
                consistent_mass(span.section.mass_per_length_kg_per_m, h),
            );
            for e in 0..per_span {
                element_lengths_m.push(h);
                let node = s * per_span + e;
                let eqs = [map[2 * node], map[2 * node + 1], map[2 * node + 2], map[2 * node + 3]];
                for a in 0..4 {
                    for b in 0..4 {
                        if let (Some(i), Some(j)) = (eqs[a], eqs[b]) {
                            k[(i, j)] += ke[(a, b)];
                            m[(i, j)] += me[(a, b)];
                        }
                    }
                }
            }
        }
        let l = m.cholesky().expect("consistent mass is positive definite").l();
        let l_inv = l.try_inverse().expect("invertible");
        let a = &l_inv * k * l_inv.transpose();
        let eigen = ((&a + a.transpose()) * 0.5).symmetric_eigen();
        let mut order: Vec<usize> = (0..next).collect();
        order.sort_by(|&i, &j| eigen.eigenvalues[i].total_cmp(&eigen.eigenvalues[j]));
        let omega = order.iter().map(|&i| eigen.eigenvalues[i].max(0.0).sqrt()).collect();
        let y = DMatrix::from_fn(next, next, |r, c| eigen.eigenvectors[(r, order[c])]);
        let vectors = l_inv.transpose() * y;
        Self { omega, shapes: Shapes::Dense { vectors, map, element_lengths_m } }
    }

    /// Number of modes known.
    pub fn len(&self) -> usize {
        self.omega.len()
    }

    pub fn is_empty(&self) -> bool {
        self.omega.is_empty()
    }

    /// Deflection and slope of mode `k` at `x_m` from the beam's left end (1/√kg, 1/(m√kg)).
    pub fn shape_at(&self, k: usize, x_m: f64) -> (f64, f64) {
        match &self.shapes {
            Shapes::Sine { length_m, mass_per_length_kg_per_m } => {
                let (l, a) = (*length_m, (2.0 / (mass_per_length_kg_per_m * length_m)).sqrt());
                let kx = (k + 1) as f64 * PI / l;
                (a * (kx * x_m).sin(), a * kx * (kx * x_m).cos())
            }
            Shapes::Dense { vectors, map, element_lengths_m } => {
                let (mut start, mut e) = (0.0, 0);
                while e + 1 < element_lengths_m.len() && x_m > start + element_lengths_m[e] {
                    start += element_lengths_m[e];
                    e += 1;
                }
                let h = element_lengths_m[e];
                let sh = shape_values(h, ((x_m - start) / h).clamp(0.0, 1.0));
                let (mut w, mut slope) = (0.0, 0.0);
                for (i, d) in map[2 * e..2 * e + 4].iter().enumerate() {
                    if let Some(d) = *d {
                        w += sh.n[i] * vectors[(d, k)];
                        slope += sh.dn_dx[i] * vectors[(d, k)];
                    }
                }
                (w, slope)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::preset;

    /// The dense model of one span reproduces the closed form: frequencies of the first
    /// three modes within 1e-4, shapes (deflection and slope, mass-normalised, sign
    /// fixed) within 1e-3 of the largest value along the span.
    #[test]
    fn the_dense_model_of_one_span_is_the_sine_series() {
        let span = preset::paper_span();
        let (closed, dense) = (BeamModes::of(&[span]), BeamModes::dense(&[span], 16));
        for k in 0..3 {
            assert!((dense.omega[k] / closed.omega[k] - 1.0).abs() < 1e-4, "mode {k}");
            let probe = 0.37 * span.length_m / (k + 1) as f64;
            let sign = (dense.shape_at(k, probe).0 / closed.shape_at(k, probe).0).signum();
            let peak = closed.shape_at(k, span.length_m / (2.0 * (k + 1) as f64)).0;
            for i in 0..=40 {
                let x = span.length_m * i as f64 / 40.0;
                let (c, d) = (closed.shape_at(k, x), dense.shape_at(k, x));
                assert!((sign * d.0 - c.0).abs() < 1e-3 * peak, "mode {k} at {x}: {d:?} vs {c:?}");
                let slope_peak = peak * (k + 1) as f64 * PI / span.length_m;
                assert!((sign * d.1 - c.1).abs() < 2e-3 * slope_peak, "mode {k} slope at {x}");
            }
        }
    }

    /// Blevins' two equal continuous spans: λ² = π², 3.9266², (2π)² over the span length.
    #[test]
    fn two_continuous_spans_have_blevins_frequencies() {
        let span = preset::paper_span();
        let modes = BeamModes::of(&[span, span]);
        let c = (span.section.flexural_rigidity_nm2() / span.section.mass_per_length_kg_per_m).sqrt();
        for (k, lambda) in [PI, 3.9266, 2.0 * PI].into_iter().enumerate() {
            let want = (lambda / span.length_m).powi(2) * c;
            assert!((modes.omega[k] / want - 1.0).abs() < 1e-4, "mode {k}: {} vs {want}", modes.omega[k]);
        }
    }

    /// EN 1990 A2: max(30 Hz, 1.5 n0, n3).
    #[test]
    fn the_cut_off_is_the_largest_of_three() {
        assert_eq!(en_cut_off_hz(&[4.0, 16.0, 36.0]), 36.0);
        assert_eq!(en_cut_off_hz(&[3.0, 12.0, 27.0]), 30.0);
        assert_eq!(en_cut_off_hz(&[25.0, 100.0, 225.0]), 225.0);
    }
}
