//! Twisted solves: the top-down factor above a window of rows, the bottom-up factor
//! below it, and the window's Schur complement between.
//!
//! With `U = ..p`, `W = p..e` and `B = e..`, where `e` is the first row that no row of
//! `U` couples to (`A_UB = 0`):
//! ```text
//! S x_W = r_W - L_WU z_U - Ũ_WB w_B,   L_UU z_U = r_U,   Ũ_BB w_B = r_B
//! S     = A_WW - L_WU D_U L_WUᵀ - Ũ_WB D̃_B Ũ_WBᵀ = L_WW D_W L_WWᵀ - Ũ_WB D̃_B Ũ_WBᵀ
//! x_U   = L_UU⁻ᵀ (D_U⁻¹ z_U - L_WUᵀ x_W)      (the top-down backward sweep, from x_W)
//! x_B   = Ũ_BB⁻ᵀ (D̃_B⁻¹ w_B - Ũ_WBᵀ x_W)      (the bottom-up backward sweep, from x_W)
//! ```
//! (block elimination of `U` and `B`, which do not couple; `L_WW D_W L_WWᵀ` is what the
//! top-down factor leaves of `A_WW` after `U`, the bottom-up factor's `Ũ_WB D̃_B Ũ_WBᵀ`
//! what `B` takes from it.)
//!
//! A right-hand side that is zero outside `start..p` is zero in `w_B`, and the window
//! and `x_U` from `start` on need of it only the rows `start..p`. So a coupled step's
//! wheel columns, put just behind the last wheel, are swept over the wheels' span only,
//! not from the first wheel to the end of the track and back; only the track's own
//! columns cross the whole track, once each way.
//!
//! # References
//! G. H. Golub, C. F. Van Loan, *Matrix Computations*, 4th ed. (2013): block
//! elimination and the Schur complement (chapter 3), band systems (section 4.3). The
//! meeting of a top-down and a bottom-up factorisation is the twisted factorisation of
//! I. S. Dhillon, B. N. Parlett, Linear Algebra Appl. 387 (2004) 1-28, there for
//! tridiagonal matrices, here for a band with a window of one half bandwidth.

use super::SkylineLdlt;
use super::bottom_up::BottomUp;
use super::row_kernels::{block_dot, row_down, row_up, sweep_rows_down, sweep_rows_up};
use std::ops::Range;

/// The largest window a twisted solve takes; a wider one (a row that couples far) is
/// solved top-down instead.
pub const MAX_WINDOW_ROWS: usize = 32;

/// The factored Schur complement `S = L_s D_s L_sᵀ` of the window where a twisted solve
/// meets, kept while the wheels stay in front of the same row. Scratch of fixed size:
/// preparing a window never allocates.
#[derive(Debug, Clone)]
pub struct TwistWindow {
    /// The factor's id and the row `p` the window was prepared for, and whether it can
    /// be used.
    key: Option<(u64, usize, bool)>,
    rows: Range<usize>,
    /// `L_s`, row-major `h x h` at a stride of [`MAX_WINDOW_ROWS`], and `1/D_s`.
    l: Vec<f64>,
    inv_d: Vec<f64>,
}

impl Default for TwistWindow {
    fn default() -> Self {
        Self {
            key: None,
            rows: 0..0,
            l: vec![0.0; MAX_WINDOW_ROWS * MAX_WINDOW_ROWS],
            inv_d: vec![0.0; MAX_WINDOW_ROWS],
        }
    }
}

impl TwistWindow {
    /// The window's rows `p..e`: a twisted solve leaves every column solved in
    /// `start..e`.
    pub fn rows(&self) -> Range<usize> {
        self.rows.clone()
    }

    fn ls(&self, a: usize, b: usize) -> f64 {
        self.l[a * MAX_WINDOW_ROWS + b]
    }

    /// Solves `S x = r` in place, `r` at rows `rows` of column `c` of a block of
    /// `stride` columns.
    fn solve_column(&self, b: &mut [f64], stride: usize, c: usize) {
        let (p, h) = (self.rows.start, self.rows.len());
        let at = |a: usize| (p + a) * stride + c;
        for a in 0..h {
            let sum: f64 = (0..a).map(|k| self.ls(a, k) * b[at(k)]).sum();
            b[at(a)] -= sum;
        }
        for a in 0..h {
            b[at(a)] *= self.inv_d[a];
        }
        for a in (0..h).rev() {
            let sum: f64 = (a + 1..h).map(|k| self.ls(k, a) * b[at(k)]).sum();
            b[at(a)] -= sum;
        }
    }
}

impl SkylineLdlt {
    /// The bottom-up factor that every prepared window has ([`SkylineLdlt::prepare_twist`]
    /// makes it before it marks a window usable).
    ///
    /// # Panics
    /// If there is none: a solve at a window this factor never prepared, which the
    /// public solves refuse first.
    fn bottom_up(&self) -> &BottomUp {
        self.bottom_up.as_ref().expect("a usable window has a bottom-up factor")
    }

    /// `L_ak` for `k <= a` (1 on the diagonal, zero outside the profile).
    fn lower(&self, a: usize, k: usize) -> f64 {
        let (first, offset) = self.rows[a];
        match k {
            _ if k == a => 1.0,
            _ if k >= first && k < a => self.l[offset + k - first],
            _ => 0.0,
        }
    }

    /// Prepares `window` for a twisted solve that meets just behind row `p - 1`, unless
    /// it already is. False when there is none to be had: no bottom-up factor, `p` at
    /// the end, a window wider than [`MAX_WINDOW_ROWS`], or a pivot of `S` lost to
    /// rounding; the solve is then top-down.
    pub fn prepare_twist(&self, p: usize, window: &mut TwistWindow) -> bool {
        if let Some((id, at, usable)) = window.key
            && (id, at) == (self.id, p)
        {
            return usable;
        }
        let usable = self.factor_window(p, window);
        window.key = Some((self.id, p, usable));
        usable
    }

    fn factor_window(&self, p: usize, window: &mut TwistWindow) -> bool {
        let n = self.order();
        let Some(bottom) = &self.bottom_up else { return false };
        if p >= n {
            return false;
        }
        let e = self.reach[p];
        let h = e - p;
        if h > MAX_WINDOW_ROWS {
            return false;
        }
        window.rows = p..e;
        let s = MAX_WINDOW_ROWS;
        // S, lower triangle, into `l`; then factored in place by rows.
        for a in 0..h {
            for c in 0..=a {
                let (ra, rc) = (p + a, p + c);
                let from = self.rows[ra].0.max(self.rows[rc].0).max(p);
                let top: f64 = (from..=rc).map(|k| self.lower(ra, k) * self.d[k] * self.lower(rc, k)).sum();
                let last = bottom.up_rows[ra].0.min(bottom.up_rows[rc].0);
                let below: f64 = (e..=last).map(|k| bottom.upper(ra, k) * bottom.d[k] * bottom.upper(rc, k)).sum();
                window.l[a * s + c] = top - below;
            }
        }
        let mut pivots = [0.0; MAX_WINDOW_ROWS];
        for a in 0..h {
            let diag = window.l[a * s + a];
            for c in 0..a {
                let g: f64 = window.l[a * s + c]
                    - (0..c).map(|k| window.l[a * s + k] * pivots[k] * window.l[c * s + k]).sum::<f64>();
                window.l[a * s + c] = g / pivots[c];
            }
            let da = diag - (0..a).map(|k| window.l[a * s + k] * window.l[a * s + k] * pivots[k]).sum::<f64>();
            if !da.is_finite() || da <= diag.abs() * 1e-14 {
                return false;
            }
            pivots[a] = da;
            window.inv_d[a] = 1.0 / da;
        }
        true
    }

    /// Solves `A X = B` in place for `m` interleaved columns, the twisted way at
    /// `window` ([`SkylineLdlt::prepare_twist`]), when columns `lead..m` are zero outside
    /// rows `start..window.rows().start`.
    ///
    /// Leaves every column solved in rows `start..window.rows().end`. Before `start`, the
    /// lead columns hold `D⁻¹ L⁻¹ b` of the top-down forward sweep
    /// ([`SkylineLdlt::backward_before`] finishes them); behind the window, `Ũ⁻¹ b` of
    /// the bottom-up one ([`SkylineLdlt::backward_behind`]); the other columns are
    /// zero in both. Each column's arithmetic is the same, bit for bit, whatever `m` and
    /// `lead`.
    ///
    /// # Panics
    /// If `window` was not prepared by this factor.
    pub fn solve_many_twisted(&self, b: &mut [f64], m: usize, lead: usize, start: usize, window: &TwistWindow) {
        let n = self.order();
        assert_eq!(b.len(), n * m, "right-hand side has {} values, expected {n} x {m}", b.len());
        assert!((1..=m).contains(&lead), "{lead} full columns of {m}");
        assert!(matches!(window.key, Some((id, _, true)) if id == self.id), "a twist window prepared for this factor");
        let start = start.min(window.rows.start);
        // Blocks of one to four full columns and four sparse ones (the solver's blocks of one
        // vehicle: its cases, then its wheels' columns) at a stride known when compiled;
        // any other shape in groups of eight, to the same bits.
        match (m, lead) {
            (5, 1) => self.twisted_at::<5, 1>(b, start, window),
            (6, 2) => self.twisted_at::<6, 2>(b, start, window),
            (7, 3) => self.twisted_at::<7, 3>(b, start, window),
            (8, 4) => self.twisted_at::<8, 4>(b, start, window),
            _ => self.twisted_in_groups(b, m, lead, start, window),
        }
    }

    /// [`SkylineLdlt::solve_many_twisted`] of `M` columns, the first `LEAD` full.
    #[inline(always)]
    fn twisted_at<const M: usize, const LEAD: usize>(&self, b: &mut [f64], start: usize, window: &TwistWindow) {
        let bottom = self.bottom_up();
        let (p, e) = (window.rows.start, window.rows.end);
        self.forward_both_ends::<M, LEAD>(bottom, b, M, start, p, e);
        self.solve_window(b, M, M, window);
        self.scale_ahead(b, M, LEAD, start);
        sweep_rows_up::<M, true>(&self.lt, &self.lt_rows, &self.inv_d, b, M, 0, start..p);
    }

    /// The forward sweeps above the window (top-down: the first `LEAD` columns ahead of
    /// `start`, all `M` from it to `p`) and behind it (bottom-up, the first `LEAD`
    /// columns from the last row up to `e`), a row of each in turn: two independent
    /// chains of dependent rows, which the processor then runs side by side. Each row is
    /// the same arithmetic as in a sweep of its own.
    #[inline(always)]
    fn forward_both_ends<const M: usize, const LEAD: usize>(
        &self,
        bottom: &BottomUp,
        b: &mut [f64],
        stride: usize,
        start: usize,
        p: usize,
        e: usize,
    ) {
        let n = self.order();
        let (above, rest) = b.split_at_mut(p * stride);
        let behind = &mut rest[(e - p) * stride..];
        let (l, rows, up, up_rows) = (&self.l, &self.rows, &bottom.up, &bottom.up_rows);
        let (mut i, mut j) = (0, n);
        while i < start && j > e {
            j -= 1;
            row_down::<LEAD, false>(l, rows, &[], above, stride, 0, i, 0);
            row_up::<LEAD, false>(up, up_rows, &[], behind, stride, 0, j, e);
            i += 1;
        }
        while i < p && j > e && i >= start {
            j -= 1;
            row_down::<M, false>(l, rows, &[], above, stride, 0, i, 0);
            row_up::<LEAD, false>(up, up_rows, &[], behind, stride, 0, j, e);
            i += 1;
        }
        sweep_rows_down::<LEAD, false>(l, rows, &[], above, stride, 0, i..start);
        sweep_rows_down::<M, false>(l, rows, &[], above, stride, 0, i.max(start)..p);
        for j in (e..j).rev() {
            row_up::<LEAD, false>(up, up_rows, &[], behind, stride, 0, j, e);
        }
    }

    /// [`SkylineLdlt::solve_many_twisted`] of any width, eight columns at a time.
    fn twisted_in_groups(&self, b: &mut [f64], m: usize, lead: usize, start: usize, window: &TwistWindow) {
        let bottom = self.bottom_up();
        let (n, p, e) = (self.order(), window.rows.start, window.rows.end);
        in_groups_of_eight!(lead, c0 => sweep_rows_down::<_, false>(&self.l, &self.rows, &[], b, m, c0, 0..start));
        in_groups_of_eight!(m, c0 => sweep_rows_down::<_, false>(&self.l, &self.rows, &[], b, m, c0, start..p));
        in_groups_of_eight!(lead, c0 => sweep_rows_up::<_, false>(&bottom.up, &bottom.up_rows, &[], b, m, c0, e..n));
        self.solve_window(b, m, m, window);
        self.scale_ahead(b, m, lead, start);
        in_groups_of_eight!(m, c0 => sweep_rows_up::<_, true>(&self.lt, &self.lt_rows, &self.inv_d, b, m, c0, start..p));
    }

    /// The window's rows of the first `cols` columns, solved from the forward sweeps'
    /// values above and below it: `S x_W = r_W - L_WU z_U - Ũ_WB w_B`.
    fn solve_window(&self, b: &mut [f64], stride: usize, cols: usize, window: &TwistWindow) {
        let bottom = self.bottom_up();
        let (p, e) = (window.rows.start, window.rows.end);
        for c in 0..cols {
            // Row `a`'s right-hand side reads rows outside the window only, so it is
            // written in place.
            for a in p..e {
                let (first, offset) = self.rows[a];
                let above: f64 = (first..p.max(first)).map(|k| self.l[offset + k - first] * b[k * stride + c]).sum();
                let (last, offset) = bottom.up_rows[a];
                let below: f64 = (e..last + 1).map(|k| bottom.up[offset + k - a - 1] * b[k * stride + c]).sum();
                b[a * stride + c] = (b[a * stride + c] - above) - below;
            }
            window.solve_column(b, stride, c);
        }
    }

    /// `D⁻¹` on the rows ahead of `start` of the first `lead` columns, as a top-down
    /// sweep leaves them for [`SkylineLdlt::backward_before`]. (From `start` on, the
    /// backward sweep applies it on the way.)
    #[inline(always)]
    fn scale_ahead(&self, b: &mut [f64], stride: usize, lead: usize, start: usize) {
        for (row, &s) in b[..start * stride].chunks_exact_mut(stride).zip(&self.inv_d) {
            for z in &mut row[..lead] {
                *z *= s;
            }
        }
    }

    /// The rows behind the window of one column, after [`SkylineLdlt::solve_many_twisted`]:
    /// `x` holds the solution in the window's rows, column `col` of the block `z` of
    /// `stride` columns the bottom-up forward sweep's values `Ũ⁻¹ b` behind it; `x` is solved
    /// there, each row as [`SkylineLdlt::backward_behind_many`] does it.
    pub fn backward_behind(&self, z: &[f64], stride: usize, col: usize, x: &mut [f64], window: &TwistWindow) {
        let n = self.order();
        assert!(col < stride && z.len() == n * stride && x.len() == n, "column {col} of {stride} x {n}");
        let bottom = self.bottom_up();
        for i in window.rows.end..n {
            Self::row_behind(bottom, z, stride, col, x, i, 0);
        }
    }

    /// Row `i` of [`SkylineLdlt::backward_behind`], `x` holding the rows from `base` on.
    #[inline(always)]
    fn row_behind(bottom: &BottomUp, z: &[f64], stride: usize, col: usize, x: &mut [f64], i: usize, base: usize) {
        let (first, offset) = bottom.down_rows[i];
        let zi = z[i * stride + col] * bottom.inv_d[i];
        let Some((&newest, rest)) = bottom.down[offset..offset + i - first].split_last() else {
            x[i - base] = zi;
            return;
        };
        let (head, tail) = x.split_at_mut(i - base);
        let [sum] = block_dot::<1>(rest, &head[first - base..i - 1 - base]);
        tail[0] = (zi - sum) - newest * head[i - 1 - base];
    }

    /// [`SkylineLdlt::backward_before`] of rows `..stop` and
    /// [`SkylineLdlt::backward_behind`] of one column at once, a row of each in turn (two
    /// independent chains, as in the forward sweeps): the same bits as one after the
    /// other. `x` holds the solution in rows `stop..window.rows().end`.
    pub fn backward_both_ends(
        &self,
        z: &[f64],
        stride: usize,
        col: usize,
        x: &mut [f64],
        stop: usize,
        window: &TwistWindow,
    ) {
        let (n, p) = (self.order(), window.rows.start);
        let stop = stop.min(p);
        if self.reach_before(stop) > p {
            // The rows ahead read into those behind `p`: one after the other.
            self.backward_before(z, stride, col, x, stop);
            self.backward_behind(z, stride, col, x, window);
            return;
        }
        assert!(col < stride && z.len() == n * stride && x.len() == n, "column {col} of {stride} x {n}");
        let bottom = self.bottom_up();
        // Rows ahead read rows before `reach_before(stop) <= p` only, rows behind rows
        // from `p` on only (see `reach_behind`).
        let (ahead, behind) = x.split_at_mut(p);
        let (mut j, mut i) = (stop, window.rows.end);
        while j > 0 && i < n {
            j -= 1;
            self.row_before(z, stride, col, ahead, j);
            Self::row_behind(bottom, z, stride, col, behind, i, p);
            i += 1;
        }
        for j in (0..j).rev() {
            self.row_before(z, stride, col, ahead, j);
        }
        for i in i..n {
            Self::row_behind(bottom, z, stride, col, behind, i, p);
        }
    }

    /// The first row that [`SkylineLdlt::backward_behind`] reads: the window's first. The
    /// rows from it to the window's end must hold the solution.
    ///
    /// Row `i` behind the window reads rows `r < i` with `last_r >= i`; the window ends at
    /// `e = 1 + max_{r<p} last_r`, so for `i >= e` every such `r` is at least `p`.
    pub fn reach_behind(&self, window: &TwistWindow) -> usize {
        window.rows.start
    }

    /// [`SkylineLdlt::backward_both_ends`] in place for the first `m` columns of a block
    /// of `stride` interleaved columns, which hold the solution in rows
    /// `stop..reach_before(stop)` and `reach_behind(window)..window.rows().end`: as
    /// [`SkylineLdlt::backward_before_many`] then [`SkylineLdlt::backward_behind_many`],
    /// bit for bit, a row of each in turn for blocks of two to four columns of four more.
    pub fn backward_both_ends_many(&self, b: &mut [f64], stride: usize, m: usize, stop: usize, window: &TwistWindow) {
        let n = self.order();
        assert!(m <= stride && b.len() == n * stride, "{m} columns of a block of {stride} x {n}");
        let stop = stop.min(window.rows.start);
        if self.reach_before(stop) <= window.rows.start {
            match (m, stride) {
                (2, 6) => return self.both_ends_at::<2>(b, 6, stop, window),
                (3, 7) => return self.both_ends_at::<3>(b, 7, stop, window),
                (4, 8) => return self.both_ends_at::<4>(b, 8, stop, window),
                _ => {}
            }
        }
        self.backward_before_many(b, stride, m, stop);
        self.backward_behind_many(b, stride, m, window);
    }

    /// [`SkylineLdlt::backward_both_ends_many`] of `M` columns, the rows ahead reading no
    /// further than the window's first row.
    #[inline(always)]
    fn both_ends_at<const M: usize>(&self, b: &mut [f64], stride: usize, stop: usize, window: &TwistWindow) {
        let bottom = self.bottom_up();
        let (n, p, e) = (self.order(), window.rows.start, window.rows.end);
        let (ahead, behind) = b.split_at_mut(p * stride);
        let (mut j, mut i) = (stop, e);
        while j > 0 && i < n {
            j -= 1;
            row_up::<M, false>(&self.lt, &self.lt_rows, &[], ahead, stride, 0, j, 0);
            row_down::<M, true>(&bottom.down, &bottom.down_rows, &bottom.inv_d, behind, stride, 0, i, p);
            i += 1;
        }
        sweep_rows_up::<M, false>(&self.lt, &self.lt_rows, &[], ahead, stride, 0, 0..j);
        for i in i..n {
            row_down::<M, true>(&bottom.down, &bottom.down_rows, &bottom.inv_d, behind, stride, 0, i, p);
        }
    }

    /// [`SkylineLdlt::backward_behind`] in place for the first `m` columns of a block of
    /// `stride` interleaved columns, which hold the solution in rows
    /// `reach_behind(window)..window.rows().end`: the same bits, the columns side by side.
    pub fn backward_behind_many(&self, b: &mut [f64], stride: usize, m: usize, window: &TwistWindow) {
        let n = self.order();
        assert!(m <= stride && b.len() == n * stride, "{m} columns of a block of {stride} x {n}");
        let bottom = self.bottom_up();
        let rows = window.rows.end..n;
        let (down, down_rows, inv_d) = (&bottom.down, &bottom.down_rows, &bottom.inv_d);
        // Two to four columns of a block of four more (the solver's blocks of one vehicle):
        // the stride a constant; any other shape in groups of eight, to the same bits.
        match (m, stride) {
            (2, 6) => sweep_rows_down::<2, true>(down, down_rows, inv_d, b, 6, 0, rows),
            (3, 7) => sweep_rows_down::<3, true>(down, down_rows, inv_d, b, 7, 0, rows),
            (4, 8) => sweep_rows_down::<4, true>(down, down_rows, inv_d, b, 8, 0, rows),
            _ => {
                in_groups_of_eight!(m, c0 => sweep_rows_down::<_, true>(down, down_rows, inv_d, b, stride, c0, rows.clone()))
            }
        }
    }
}
