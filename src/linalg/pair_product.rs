//! `y += A xa + B xb` for two symmetric matrices on one skyline profile, over the entries
//! that are not zero in both: the Newmark right-hand side `M h_a + C h_v` of every step.
//!
//! A skyline row stores its whole envelope, and most of it is structural zeros here: in
//! the paper's model 13,557 off-diagonal entries are stored per matrix, of which M or C
//! is nonzero in 5,518 (the pads couple rail and slab, the rail's rotations have no
//! damping, the bridge's DOFs meet the track's only through the bearings). The product
//! keeps those entries, each with the partial sum it fell into in [`super::mul_add_two`]
//! (even or odd position in its row), so every result is that of `mul_add_two` bit for
//! bit: a skipped entry added `0 · x = 0` there.

use super::skyline::SkylineMatrix;

/// Most columns [`PairProduct::mul_add_many`] takes at once.
pub const MAX_COLUMNS: usize = 16;

/// The entries of `(A, B)` that are not both zero, row by row.
#[derive(Debug, Clone)]
pub struct PairProduct {
    /// Per row: its entries are `start..split` (even positions in the skyline row, the
    /// first partial sum) and `split..end` (odd positions, the second).
    rows: Vec<[u32; 3]>,
    cols: Vec<u32>,
    a: Vec<f64>,
    b: Vec<f64>,
    diag_a: Vec<f64>,
    diag_b: Vec<f64>,
}

impl PairProduct {
    /// The product of `a` and `b`, which must share one profile.
    pub fn new(a: &SkylineMatrix, b: &SkylineMatrix) -> Self {
        assert_eq!(a.profile(), b.profile(), "a pair product needs one profile");
        let n = a.order();
        let p = a.profile();
        let mut out = Self {
            rows: Vec::with_capacity(n),
            cols: vec![],
            a: vec![],
            b: vec![],
            diag_a: (0..n).map(|i| a.get(i, i)).collect(),
            diag_b: (0..n).map(|i| b.get(i, i)).collect(),
        };
        let index = |v: usize| u32::try_from(v).expect("fewer than 2^32 entries");
        for i in 0..n {
            let start = index(out.cols.len());
            let mut split = start;
            for parity in [0, 1] {
                for j in (p.first(i)..i).filter(|j| (j - p.first(i)) % 2 == parity) {
                    let (av, bv) = (a.get(i, j), b.get(i, j));
                    if av != 0.0 || bv != 0.0 {
                        out.cols.push(index(j));
                        out.a.push(av);
                        out.b.push(bv);
                    }
                }
                if parity == 0 {
                    split = index(out.cols.len());
                }
            }
            out.rows.push([start, split, index(out.cols.len())]);
        }
        out
    }

    pub fn order(&self) -> usize {
        self.rows.len()
    }

    /// Off-diagonal entries kept.
    pub fn entries(&self) -> usize {
        self.cols.len()
    }

    /// `y += A xa + B xb`.
    pub fn mul_add(&self, xa: &[f64], xb: &[f64], y: &mut [f64]) {
        self.mul_add_many(xa, xb, 1, y, 1);
    }

    /// `y_c += A xa_c + B xb_c` for `m <= MAX_COLUMNS` columns in one pass: `xa`, `xb`
    /// interleaved (`x[i * m + c]`), column `c` of `y` at `y[i * y_stride + c]` (the first
    /// `m` entries of each row of a wider block). Each column as [`PairProduct::mul_add`]
    /// on it alone, bit for bit.
    pub fn mul_add_many(&self, xa: &[f64], xb: &[f64], m: usize, y: &mut [f64], y_stride: usize) {
        self.many::<false>(xa, xb, m, y, y_stride);
    }

    /// `y_c = A xa_c + B xb_c` for `m <= MAX_COLUMNS` columns, laid out as in
    /// [`PairProduct::mul_add_many`], and the other `y_stride - m` entries of each row of
    /// `y` set to zero: a block filled in one pass instead of zeroed first and then
    /// added to. Each column as `mul_add_many` gives it on zeros, bit for bit.
    ///
    /// A row's own entries are first written at its end (the rows before it add only to
    /// their own columns `j < i`), and every later row adds to them; so each row can be
    /// set, `0 + Σ`, where `mul_add_many` adds to it.
    pub fn write_many(&self, xa: &[f64], xb: &[f64], m: usize, y: &mut [f64], y_stride: usize) {
        self.many::<true>(xa, xb, m, y, y_stride);
    }

    fn many<const SET: bool>(&self, xa: &[f64], xb: &[f64], m: usize, y: &mut [f64], y_stride: usize) {
        let n = self.order();
        assert!(xa.len() == n * m && xb.len() == n * m, "{m} columns of {n}");
        assert!(y_stride >= m && y.len() >= n * y_stride, "y holds {m} columns of {n} at stride {y_stride}");
        macro_rules! dispatch {
            ($($k:literal)*) => {
                match m {
                    $($k => self.kernel::<$k, SET>(xa, xb, y, y_stride),)*
                    _ => panic!("a pair product takes 1 to {MAX_COLUMNS} columns, not {m}"),
                }
            };
        }
        match (m, y_stride) {
            // One case of one car (its column, then the four wheels' columns): the
            // stride a constant (the product alone 10.9 -> 9.9 ms a paper case). Two
            // cases at stride 6 measured no faster.
            (1, 5) => self.kernel_at::<1, 5, SET>(xa, xb, y),
            _ => dispatch!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16),
        }
    }

    fn kernel<const M: usize, const SET: bool>(&self, xa: &[f64], xb: &[f64], y: &mut [f64], stride: usize) {
        self.rows::<M, SET>(xa, xb, y, stride);
    }

    /// [`PairProduct::kernel`] at a stride known when compiled.
    fn kernel_at<const M: usize, const STRIDE: usize, const SET: bool>(&self, xa: &[f64], xb: &[f64], y: &mut [f64]) {
        self.rows::<M, SET>(xa, xb, y, STRIDE);
    }

    #[inline(always)]
    fn rows<const M: usize, const SET: bool>(&self, xa: &[f64], xb: &[f64], y: &mut [f64], stride: usize) {
        for (i, &[start, split, end]) in self.rows.iter().enumerate() {
            let sa: [f64; M] = xa[i * M..i * M + M].try_into().expect("M values");
            let sb: [f64; M] = xb[i * M..i * M + M].try_into().expect("M values");
            let mut acc = [[0.0; M]; 2];
            for (half, range) in [(0, start..split), (1, split..end)] {
                let acc = &mut acc[half];
                let range = range.start as usize..range.end as usize;
                for ((&j, &av), &bv) in self.cols[range.clone()].iter().zip(&self.a[range.clone()]).zip(&self.b[range])
                {
                    let j = j as usize;
                    let (xaj, xbj) = (&xa[j * M..j * M + M], &xb[j * M..j * M + M]);
                    let yj = &mut y[j * stride..j * stride + M];
                    for c in 0..M {
                        acc[c] += av * xaj[c] + bv * xbj[c];
                        yj[c] += av * sa[c] + bv * sb[c];
                    }
                }
            }
            let (da, db) = (self.diag_a[i], self.diag_b[i]);
            let (yi, rest) = y[i * stride..(i + 1) * stride].split_at_mut(M);
            for c in 0..M {
                let start = if SET { 0.0 } else { yi[c] };
                yi[c] = start + (da * sa[c] + db * sb[c] + (acc[0][c] + acc[1][c]));
            }
            if SET {
                zero(rest);
            }
        }
    }
}

/// Sets `v` to zeros: by fixed-size stores for the few widths of a sweep's block (one
/// case's influence columns, four for a car), which a call to `memset` per row would
/// cost several times over.
#[inline(always)]
fn zero(v: &mut [f64]) {
    macro_rules! fixed {
        ($($n:literal)*) => {
            match v.len() {
                0 => {}
                $($n => *<&mut [f64; $n]>::try_from(v).expect("n entries") = [0.0; $n],)*
                _ => v.fill(0.0),
            }
        };
    }
    fixed!(1 2 3 4 5 6 7 8);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{SkylineProfile, mul_add_two};

    /// Two matrices on one staggered profile, each with its own zeros (a third of the
    /// entries zero in one, some in both), and nonzero diagonals.
    fn pair(n: usize) -> (SkylineMatrix, SkylineMatrix) {
        let pairs = (0..n).flat_map(|i| (i.saturating_sub(2 + i % 4)..=i).map(move |j| (i, j)));
        let profile = SkylineProfile::from_pairs(n, pairs);
        let (mut a, mut b) = (SkylineMatrix::zeros(profile.clone()), SkylineMatrix::zeros(profile));
        for i in 0..n {
            for j in a.profile().first(i)..=i {
                let h = (i * 31 + j * 17) % 7;
                if h % 3 != 0 || i == j {
                    a.add(i, j, 1.0 + (i + 2 * j) as f64 * 0.37);
                }
                if h % 2 == 0 || i == j {
                    b.add(i, j, -0.5 + (3 * i + j) as f64 * 0.11);
                }
            }
        }
        (a, b)
    }

    #[test]
    fn a_written_block_is_the_product_added_to_zeros() {
        let n = 33;
        let (a, b) = pair(n);
        let product = PairProduct::new(&a, &b);
        // Rests of every width the fixed stores take (0 to 8) and wider ones.
        let one_column = (1..=10).map(|stride| (1, stride));
        for (m, stride) in one_column.chain([(2, 9), (3, 7), (1, 12), (16, 20), (16, 25)]) {
            let xa: Vec<f64> = (0..n * m).map(|k| ((k * 11) % 17) as f64 / 3.0 - 2.3).collect();
            let xb: Vec<f64> = (0..n * m).map(|k| ((k * 3) % 13) as f64 / 5.0 - 1.1).collect();
            let mut added = vec![0.0; n * stride];
            product.mul_add_many(&xa, &xb, m, &mut added, stride);
            // Whatever the block held before: NaNs, and a negative zero.
            let mut written = vec![f64::NAN; n * stride];
            written[0] = -0.0;
            product.write_many(&xa, &xb, m, &mut written, stride);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&written), bits(&added), "{m} columns at stride {stride}");
        }
    }

    #[test]
    fn the_same_bits_as_the_full_envelope_product() {
        let n = 41;
        let (a, b) = pair(n);
        let product = PairProduct::new(&a, &b);
        assert!(product.entries() < a.profile().stored() - n, "zeros are skipped");
        // (1, 5): one case of one car, the kernel at a fixed stride.
        for (m, stride) in [(1, 3), (1, 5), (3, 5), (8, 10), (13, 15)] {
            let xa: Vec<f64> = (0..n * m).map(|k| ((k * 7) % 19) as f64 / 3.0 - 2.9).collect();
            let xb: Vec<f64> = (0..n * m).map(|k| ((k * 5) % 23) as f64 / 7.0 - 1.3).collect();
            let mut y = vec![0.0; n * stride];
            product.mul_add_many(&xa, &xb, m, &mut y, stride);
            for c in 0..m {
                let column = |x: &[f64]| (0..n).map(|i| x[i * m + c]).collect::<Vec<_>>();
                let mut want = vec![0.0; n];
                mul_add_two(&a, &column(&xa), &b, &column(&xb), &mut want);
                for i in 0..n {
                    assert_eq!(y[i * stride + c].to_bits(), want[i].to_bits(), "m = {m}, column {c}, row {i}");
                }
            }
        }
    }
}
