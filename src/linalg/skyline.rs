//! Symmetric matrices in skyline (envelope) storage, row by row.
//!
//! Row `i` stores the entries `A[i][j]` for `first[i] <= j <= i`, contiguously, the
//! diagonal last. Station-by-station numbering of a beam model keeps every row short
//! (a dozen entries), so a product or a factorization costs O(n * bandwidth).
//!
//! ```text
//!  row 0:  a00
//!  row 1:  a10 a11
//!  row 2:      a21 a22          first[2] = 1
//!  row 3:      a31 a32 a33      first[3] = 1
//! ```

/// Which entries of the lower triangle a row holds. Shared by every matrix of a model
/// (stiffness, mass, damping, their Newmark combination), so they combine entry by entry.
#[derive(Debug, Clone, PartialEq)]
pub struct SkylineProfile {
    first: Vec<usize>,
    offset: Vec<usize>,
}

impl SkylineProfile {
    /// Profile holding at least every pair `(i, j)` given (either order) and the diagonal.
    pub fn from_pairs(n: usize, pairs: impl IntoIterator<Item = (usize, usize)>) -> Self {
        let mut first: Vec<usize> = (0..n).collect();
        for (i, j) in pairs {
            let (row, col) = if i >= j { (i, j) } else { (j, i) };
            assert!(row < n, "skyline pair ({i}, {j}) outside a matrix of order {n}");
            first[row] = first[row].min(col);
        }
        let mut offset = Vec::with_capacity(n + 1);
        let mut total = 0;
        for (i, &f) in first.iter().enumerate() {
            offset.push(total);
            total += i - f + 1;
        }
        offset.push(total);
        Self { first, offset }
    }

    /// Order of the matrix.
    pub fn order(&self) -> usize {
        self.first.len()
    }

    /// Number of stored entries.
    pub fn stored(&self) -> usize {
        self.offset[self.order()]
    }

    /// First stored column of row `i`.
    pub fn first(&self, i: usize) -> usize {
        self.first[i]
    }

    fn row_range(&self, i: usize) -> std::ops::Range<usize> {
        self.offset[i]..self.offset[i + 1]
    }

    /// Storage index of entry `(i, j)`, either order, if it is in the profile.
    pub fn index(&self, i: usize, j: usize) -> Option<usize> {
        let (row, col) = if i >= j { (i, j) } else { (j, i) };
        (row < self.order() && col >= self.first[row]).then(|| self.offset[row] + col - self.first[row])
    }
}

/// A symmetric matrix on a [`SkylineProfile`].
#[derive(Debug, Clone, PartialEq)]
pub struct SkylineMatrix {
    profile: SkylineProfile,
    values: Vec<f64>,
}

impl SkylineMatrix {
    /// All-zero matrix on `profile`.
    pub fn zeros(profile: SkylineProfile) -> Self {
        let values = vec![0.0; profile.stored()];
        Self { profile, values }
    }

    pub fn profile(&self) -> &SkylineProfile {
        &self.profile
    }

    pub fn order(&self) -> usize {
        self.profile.order()
    }

    /// Adds `value` to entries `(i, j)` and `(j, i)` (once, on the diagonal).
    ///
    /// # Panics
    /// If `(i, j)` lies outside the profile: a bug in the caller's pattern, never user input.
    pub fn add(&mut self, i: usize, j: usize, value: f64) {
        let k = self.profile.index(i, j).unwrap_or_else(|| panic!("entry ({i}, {j}) is outside the skyline profile"));
        self.values[k] += value;
    }

    /// Entry `(i, j)`; zero outside the profile.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.profile.index(i, j).map_or(0.0, |k| self.values[k])
    }

    /// `a * self + b * other`, entry by entry. Both must share one profile.
    pub fn combine(&self, a: f64, other: &SkylineMatrix, b: f64) -> SkylineMatrix {
        assert_eq!(self.profile, other.profile, "combine needs one profile");
        let values = self.values.iter().zip(&other.values).map(|(x, y)| a * x + b * y).collect();
        SkylineMatrix { profile: self.profile.clone(), values }
    }

    /// `y = self * x`.
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        y.fill(0.0);
        mul_add(self, x, y);
    }

    /// `xᵀ A x`, in one pass over the stored rows.
    pub fn quadratic_form(&self, x: &[f64]) -> f64 {
        let p = &self.profile;
        assert_eq!(x.len(), p.order());
        let mut sum = 0.0;
        for (i, &xi) in x.iter().enumerate() {
            let (f, start) = (p.first[i], p.offset[i]);
            let row = &self.values[start..start + i - f + 1];
            let (below, diagonal) = row.split_at(i - f);
            let off: f64 = below.iter().zip(&x[f..i]).map(|(a, xj)| a * xj).sum();
            sum += xi * (2.0 * off + diagonal[0] * xi);
        }
        sum
    }

    /// The full matrix, row-major, for tests and small checks.
    pub fn to_dense(&self) -> Vec<Vec<f64>> {
        let n = self.order();
        (0..n).map(|i| (0..n).map(|j| self.get(i, j)).collect()).collect()
    }
}

/// `y += a x` for a symmetric skyline matrix: each stored row serves its own row and,
/// by symmetry, the column above its diagonal.
fn mul_add(a: &SkylineMatrix, x: &[f64], y: &mut [f64]) {
    let n = a.order();
    assert!(x.len() == n && y.len() == n);
    let p = &a.profile;
    for i in 0..n {
        let f = p.first[i];
        let (off, diag) = a.values[p.row_range(i)].split_at(i - f);
        let (head, tail) = y.split_at_mut(i);
        tail[0] += diag[0] * x[i] + dot_scatter(off, &x[f..i], x[i], &mut head[f..]);
    }
}

/// Returns `Σ a_k x_k` and does `y_k += a_k s` in the same pass: the lower triangle of a
/// symmetric row serves its own row (dot) and the column above it (scatter). Four
/// partial sums keep the adds independent.
#[inline]
fn dot_scatter(a: &[f64], x: &[f64], s: f64, y: &mut [f64]) -> f64 {
    let mut acc = [0.0; 4];
    let mut chunks = a.chunks_exact(4).zip(x.chunks_exact(4)).zip(y.chunks_exact_mut(4));
    for ((a4, x4), y4) in chunks.by_ref() {
        for k in 0..4 {
            acc[k] += a4[k] * x4[k];
            y4[k] += a4[k] * s;
        }
    }
    let done = a.len() - a.len() % 4;
    for k in done..a.len() {
        acc[0] += a[k] * x[k];
        y[k] += a[k] * s;
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `xᵀ A x` from the stored rows equals the dense double sum.
    #[test]
    fn quadratic_form_matches_the_dense_sum() {
        let profile = SkylineProfile::from_pairs(5, [(0, 1), (1, 3), (2, 4), (0, 0), (4, 4)]);
        let mut a = SkylineMatrix::zeros(profile);
        let entries =
            [(0, 0, 4.0), (1, 0, -1.5), (1, 1, 3.0), (3, 1, 0.25), (2, 2, 2.0), (4, 2, -0.7), (3, 3, 1.0), (4, 4, 5.0)];
        for (i, j, v) in entries {
            a.add(i, j, v);
        }
        let x = [0.3, -1.2, 2.0, 0.7, -0.4];
        let dense = a.to_dense();
        let want: f64 = (0..5).map(|i| (0..5).map(|j| x[i] * dense[i][j] * x[j]).sum::<f64>()).sum();
        assert!(
            (a.quadratic_form(&x) - want).abs() < 1e-12 * want.abs().max(1.0),
            "{} vs {want}",
            a.quadratic_form(&x)
        );
    }
}
