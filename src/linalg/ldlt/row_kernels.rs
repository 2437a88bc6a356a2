//! The arithmetic of one row of a sweep: the dot product of a factor row with the
//! columns it reads, and the elimination that uses it. Every sweep of [`super`] takes
//! its rows' sums here, so a column's bits do not depend on the kernel that swept it.

/// `z_c = (z_c - rest_c) - newest · x_c` for the `M` columns: one row of a sweep, where
/// `x` is the row solved just before (`z_{i-1}` forward, `x_{j+1}` backward) and `rest`
/// the sum over the row's older entries.
///
/// The sweep is a chain: each row waits for the one before. Keeping the newest term out
/// of the sum leaves one multiply and one subtraction on that chain; the older entries'
/// sum does not wait for the previous row and runs ahead of it.
#[inline(always)]
pub(super) fn eliminate<const M: usize>(z: &mut [f64], rest: [f64; M], newest: f64, x: &[f64]) {
    for c in 0..M {
        z[c] = (z[c] - rest[c]) - newest * x[c];
    }
}

/// `Σ_k a_k x_k` for `M` interleaved columns (`x` holds `M` values per `k`).
///
/// Two independent sets of accumulators (even and odd `k`): a single chain of dependent
/// adds is latency-bound, and the rows of the factor are short.
#[inline(always)]
pub(super) fn block_dot<const M: usize>(a: &[f64], x: &[f64]) -> [f64; M] {
    match a.len() {
        3 => block_dot_contiguous::<M, 3>(a, x),
        4 => block_dot_contiguous::<M, 4>(a, x),
        5 => block_dot_contiguous::<M, 5>(a, x),
        6 => block_dot_contiguous::<M, 6>(a, x),
        7 => block_dot_contiguous::<M, 7>(a, x),
        8 => block_dot_contiguous::<M, 8>(a, x),
        n => block_dot_of_len::<M>(a, x, M, n),
    }
}

/// [`block_dot`] of `N` entries: `x` checked once, the loop unrolled.
#[inline(always)]
fn block_dot_contiguous<const M: usize, const N: usize>(a: &[f64], x: &[f64]) -> [f64; M] {
    let a: &[f64; N] = a.try_into().expect("N entries");
    let x = &x[..N * M];
    let mut acc0 = [0.0; M];
    let mut acc1 = [0.0; M];
    for p in 0..N / 2 {
        for c in 0..M {
            acc0[c] += a[2 * p] * x[2 * p * M + c];
            acc1[c] += a[2 * p + 1] * x[(2 * p + 1) * M + c];
        }
    }
    if N % 2 == 1 {
        for c in 0..M {
            acc0[c] += a[N - 1] * x[(N - 1) * M + c];
        }
    }
    let mut sum = [0.0; M];
    for c in 0..M {
        sum[c] = acc0[c] + acc1[c];
    }
    sum
}

/// [`block_dot`] with the `M` values of each `k` at `x[k * stride..]`: the same
/// accumulators in the same order, so the same sums bit for bit.
///
/// The lengths the track's rows have (3 to 8 entries besides the newest) each get a
/// loop of fixed length, unrolled: a loop that ends after a count that changes from row
/// to row costs a branch the processor mispredicts, and 40 % more instructions.
#[inline(always)]
pub(super) fn block_dot_strided<const M: usize>(a: &[f64], x: &[f64], stride: usize) -> [f64; M] {
    match a.len() {
        3 => block_dot_of::<M, 3>(a, x, stride),
        4 => block_dot_of::<M, 4>(a, x, stride),
        5 => block_dot_of::<M, 5>(a, x, stride),
        6 => block_dot_of::<M, 6>(a, x, stride),
        7 => block_dot_of::<M, 7>(a, x, stride),
        8 => block_dot_of::<M, 8>(a, x, stride),
        n => block_dot_of_len::<M>(a, x, stride, n),
    }
}

/// [`block_dot_strided`] of `N` entries.
#[inline(always)]
fn block_dot_of<const M: usize, const N: usize>(a: &[f64], x: &[f64], stride: usize) -> [f64; M] {
    let a: &[f64; N] = a.try_into().expect("N entries");
    // Checked once: at a stride known when compiled, every read below is then in range.
    let x = &x[..(N - 1) * stride + M];
    block_dot_of_len::<M>(a, x, stride, N)
}

/// [`block_dot_strided`] of the first `n` entries of `a` (`n` a constant where inlined).
#[inline(always)]
fn block_dot_of_len<const M: usize>(a: &[f64], x: &[f64], stride: usize, n: usize) -> [f64; M] {
    let mut acc0 = [0.0; M];
    let mut acc1 = [0.0; M];
    for p in 0..n / 2 {
        let (a0, a1) = (a[2 * p], a[2 * p + 1]);
        let (x0, x1) = (&x[2 * p * stride..2 * p * stride + M], &x[(2 * p + 1) * stride..(2 * p + 1) * stride + M]);
        for c in 0..M {
            acc0[c] += a0 * x0[c];
            acc1[c] += a1 * x1[c];
        }
    }
    if n % 2 == 1 {
        let k = n - 1;
        let xl = &x[k * stride..k * stride + M];
        for c in 0..M {
            acc0[c] += a[k] * xl[c];
        }
    }
    let mut sum = [0.0; M];
    for c in 0..M {
        sum[c] = acc0[c] + acc1[c];
    }
    sum
}
