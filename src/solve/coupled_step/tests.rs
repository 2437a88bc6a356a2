//! The Woodbury step against the same coupled system solved densely, all unknowns
//! at once. Reference: the equations of the module docs, assembled into one
//! `(n + n_w + n_u)`-square system and solved by nalgebra's LU.

use super::{CoupledStep, SmallLayout, StepInputs, StepOutputs};
use crate::fe::hermite::shape_values;
use crate::linalg::{SkylineLdlt, SkylineMatrix, SkylineProfile};
use crate::model::irregularity::ProfilePoint;
use crate::multibody::PointRow;
use crate::solve::wheel::{WheelAtStep, WheelConstants};
use nalgebra::{DMatrix, DVector};

/// A deterministic pseudo-random sequence in [-1, 1) (a 64-bit LCG, Knuth's MMIX
/// constants): no crate, the same numbers everywhere.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// A random symmetric positive definite matrix of half bandwidth `b`: random entries
/// in the band, the diagonal made dominant.
fn banded_spd(n: usize, b: usize, rng: &mut Lcg) -> (SkylineMatrix, DMatrix<f64>) {
    let pairs = (0..n).flat_map(|i| (i.saturating_sub(b)..=i).map(move |j| (i, j)));
    let mut a = SkylineMatrix::zeros(SkylineProfile::from_pairs(n, pairs));
    let mut dense = DMatrix::zeros(n, n);
    for i in 0..n {
        for j in i.saturating_sub(b)..i {
            let v = rng.next();
            a.add(i, j, v);
            dense[(i, j)] = v;
            dense[(j, i)] = v;
        }
    }
    for i in 0..n {
        let v = 2.0 * b as f64 + 1.0 + rng.next().abs();
        a.add(i, i, v);
        dense[(i, i)] = v;
    }
    (a, dense)
}

#[test]
fn woodbury_identity_on_a_random_banded_spd_matrix() {
    // (A + U Vᵀ) x = f by x = y - Z (I + Vᵀ Z)⁻¹ Vᵀ y, A y = f, A Z = U, with the
    // columns of U nonzero on four rows each, as a wheel's N, solved from the first
    // such row on (solve_many_in_place_from) as the coupled step does.
    let mut rng = Lcg(7);
    let (n, k) = (40, 3);
    let (a, dense) = banded_spd(n, 5, &mut rng);
    let factor = SkylineLdlt::factor(&a).unwrap();
    let rows = [[10, 11, 12, 13], [20, 21, 22, 23], [30, 31, 32, 33]];
    let mut u = DMatrix::zeros(n, k);
    let mut v = DMatrix::zeros(n, k);
    for (c, r) in rows.iter().enumerate() {
        for &i in r {
            u[(i, c)] = rng.next();
            v[(i, c)] = rng.next();
        }
    }
    let f = DVector::from_fn(n, |i, _| if i < 8 { 0.0 } else { rng.next() });
    let m = 1 + k;
    let mut block = vec![0.0; n * m];
    for i in 0..n {
        block[i * m] = f[i];
        for c in 0..k {
            block[i * m + 1 + c] = u[(i, c)];
        }
    }
    factor.solve_many_in_place_from(&mut block, m, 8);
    let y = DVector::from_fn(n, |i, _| block[i * m]);
    let z = DMatrix::from_fn(n, k, |i, c| block[i * m + 1 + c]);
    let capacitance = DMatrix::identity(k, k) + v.transpose() * &z;
    let w = capacitance.lu().solve(&(v.transpose() * &y)).unwrap();
    let x = &y - &z * w;
    let reference = (&dense + &u * v.transpose()).lu().solve(&f).unwrap();
    let error = (&x - &reference).amax() / reference.amax();
    assert!(error < 1e-12, "relative error {error:e}");
}

/// `len` values uniform in `±scale`.
fn random_vec(rng: &mut Lcg, len: usize, scale: f64) -> Vec<f64> {
    (0..len).map(|_| scale * rng.next()).collect()
}

/// A step's known histories and the vehicle's matrix, drawn at random.
struct Knowns {
    track_ha: Vec<f64>,
    track_hv: Vec<f64>,
    vehicle_rhs: Vec<f64>,
    vehicle_hv: Vec<f64>,
    av: DMatrix<f64>,
}

impl Knowns {
    fn random(rng: &mut Lcg, n: usize, n_u: usize) -> Self {
        let (track_ha, track_hv) = (random_vec(rng, n, 1e-3), random_vec(rng, n, 1e-2));
        let (vehicle_rhs, vehicle_hv) = (random_vec(rng, n_u, 1e3), random_vec(rng, n_u, 1e-2));
        let mut av = DMatrix::from_fn(n_u, n_u, |_, _| rng.next() * 1e5);
        av += av.transpose() + DMatrix::identity(n_u, n_u) * 1e7;
        Self { track_ha, track_hv, vehicle_rhs, vehicle_hv, av }
    }
}

/// Two wheels on a 30-DOF track: one under a suspension (a body point with bounce and
/// pitch), one a bare mass on the rail.
fn two_wheels() -> ([WheelAtStep; 2], [WheelConstants; 2]) {
    let wheels = [
        WheelAtStep {
            dofs: [6, 7, 8, 9],
            shape: shape_values(0.5, 0.3),
            profile: ProfilePoint { value: -2e-4, slope: 1e-3, curvature: 0.0 },
            imposed_acc_ms2: 0.7,
        },
        WheelAtStep {
            dofs: [16, 17, 18, 19],
            shape: shape_values(0.5, 0.8),
            profile: ProfilePoint { value: 1e-4, slope: -3e-4, curvature: 0.0 },
            imposed_acc_ms2: -0.2,
        },
    ];
    let constants = [
        WheelConstants {
            offset_from_front_m: 0.0,
            static_load_n: 7.0e4,
            mass_kg: 1.8e3,
            stiffness_n_per_m: 1.2e6,
            damping_ns_per_m: 2.0e4,
            upper: Some(PointRow { bounce: 0, pitch: Some((1, 1.25)) }),
        },
        WheelConstants {
            offset_from_front_m: -5.0,
            static_load_n: 6.5e4,
            mass_kg: 1.6e3,
            stiffness_n_per_m: 0.0,
            damping_ns_per_m: 0.0,
            upper: None,
        },
    ];
    (wheels, constants)
}

/// One function on purpose (longer than 80 lines): the inputs, the step under test
/// and its dense twin read as one page, equation by equation against the module docs.
/// The coupled step's system written out densely over x = [q; P; u] (module docs):
///   A q - Σ_j N_jᵀ P_j                     = f
///   P_j + g_j · q - τ_j T_j · u            = c_j
///   A_v u - Σ_j T_jᵀ σ_j · q               = f_u + Σ_j T_jᵀ s0_j
/// with each wheel's inertia coefficients `mu_all` and constant `m0_all`.
struct DenseSystem {
    m: DMatrix<f64>,
    rhs: DVector<f64>,
    mu_all: Vec<[f64; 4]>,
    m0_all: Vec<f64>,
}

fn dense_system(inputs: &StepInputs, dense_a: &DMatrix<f64>, av: &DMatrix<f64>) -> DenseSystem {
    let StepInputs {
        a0,
        a1,
        speed_m_per_s: v,
        accel_m_per_s2: acc,
        track_rhs,
        track_ha,
        track_hv,
        vehicle_rhs,
        vehicle_hv,
        wheels,
        constants,
        ..
    } = *inputs;
    let (n, n_w, n_u) = (track_rhs.len(), wheels.len(), vehicle_rhs.len());
    let size = n + n_w + n_u;
    let (row_p, row_u) = (|j: usize| n + j, |d: usize| n + n_w + d);
    let mut m = DMatrix::zeros(size, size);
    let mut rhs = DVector::zeros(size);
    m.view_mut((0, 0), (n, n)).copy_from(dense_a);
    m.view_mut((row_u(0), row_u(0)), (n_u, n_u)).copy_from(av);
    for i in 0..n {
        rhs[i] = track_rhs[i];
    }
    for d in 0..n_u {
        rhs[row_u(d)] = vehicle_rhs[d];
    }
    let mut mu_all = vec![[0.0; 4]; n_w];
    let mut m0_all = vec![0.0; n_w];
    for (j, (w, c)) in wheels.iter().zip(constants).enumerate() {
        let (k, cd, mw, sh) = (c.stiffness_n_per_m, c.damping_ns_per_m, c.mass_kg, &w.shape);
        let at = |x: &[f64], coef: &[f64; 4]| -> f64 { (0..4).map(|i| coef[i] * x[w.dofs[i]]).sum() };
        let sigma: Vec<f64> = (0..4).map(|i| (k + cd * a1) * sh.n[i] + cd * v * sh.dn_dx[i]).collect();
        let mu: [f64; 4] =
            std::array::from_fn(|i| mw * (a0 * sh.n[i] + (2.0 * v * a1 + acc) * sh.dn_dx[i] + v * v * sh.d2n_dx2[i]));
        let s0 = k * w.profile.value - cd * at(track_hv, &sh.n) + cd * v * w.profile.slope;
        let m0 = mw * (-at(track_ha, &sh.n) - 2.0 * v * at(track_hv, &sh.dn_dx) + w.imposed_acc_ms2);
        let upper_hist = c.upper.map_or(0.0, |t| cd * t.dot_slice(vehicle_hv));
        m[(row_p(j), row_p(j))] = 1.0;
        rhs[row_p(j)] = c.static_load_n - s0 - m0 - upper_hist;
        for i in 0..4 {
            let d = w.dofs[i];
            m[(d, row_p(j))] -= sh.n[i];
            m[(row_p(j), d)] += sigma[i] + mu[i];
        }
        if let Some(t) = c.upper {
            t.for_each(|dof, coef| {
                m[(row_p(j), row_u(dof))] -= (k + cd * a1) * coef;
                rhs[row_u(dof)] += coef * s0;
                for i in 0..4 {
                    m[(row_u(dof), w.dofs[i])] -= coef * sigma[i];
                }
            });
        }
        mu_all[j] = mu;
        m0_all[j] = m0;
    }
    DenseSystem { m, rhs, mu_all, m0_all }
}

#[test]
fn coupled_step_matches_a_dense_solve_of_the_same_system() {
    let mut rng = Lcg(11);
    let (n, n_u) = (30, 3);
    let (a, dense_a) = banded_spd(n, 3, &mut rng);
    let factor = SkylineLdlt::factor(&a).unwrap();
    let (wheels, constants) = two_wheels();
    let n_w = wheels.len();
    let (a0, a1, v, acc) = (4.0 / 0.005f64.powi(2), 2.0 / 0.005, 30.0, 0.5);
    let track_rhs = random_vec(&mut rng, n, 1e3);
    let Knowns { track_ha, track_hv, vehicle_rhs, vehicle_hv, av } = Knowns::random(&mut rng, n, n_u);
    let inputs = StepInputs {
        a0,
        a1,
        speed_m_per_s: v,
        accel_m_per_s2: acc,
        track_rhs: &track_rhs,
        track_ha: &track_ha,
        track_hv: &track_hv,
        vehicle_rhs: &vehicle_rhs,
        vehicle_hv: &vehicle_hv,
        vehicle_matrix: av.as_slice(),
        wheels: &wheels,
        constants: &constants,
    };
    let (mut q, mut u, mut p, mut inertia) = (vec![0.0; n], vec![0.0; n_u], vec![0.0; n_w], vec![0.0; n_w]);
    let mut step = CoupledStep::new(n, n_w, n_u);
    let out = StepOutputs { track: &mut q, vehicle: &mut u, contact_n: &mut p, wheel_inertia_n: &mut inertia };
    step.solve(&factor, &inputs, out).unwrap();
    // Solved the twisted way: a window just behind the last wheel's rows (16..=19),
    // one half bandwidth (3) wide, rows behind it to the end.
    assert_eq!(step.window.rows(), 20..23, "a twisted sweep");

    let DenseSystem { m, rhs, mu_all, m0_all } = dense_system(&inputs, &dense_a, &av);
    let x = m.lu().solve(&rhs).expect("the dense coupled system is regular");
    let close = |got: &[f64], want: &[f64], what: &str| {
        let scale = want.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        let err = got.iter().zip(want).fold(0.0f64, |e, (g, w)| e.max((g - w).abs()));
        assert!(err <= 1e-12 * scale, "{what}: relative error {:e}", err / scale);
    };
    close(&q, &x.as_slice()[..n], "track");
    close(&p, &x.as_slice()[n..n + n_w], "contact forces");
    close(&u, &x.as_slice()[n + n_w..], "vehicle");
    let want_inertia: Vec<f64> =
        (0..n_w).map(|j| (0..4).map(|i| mu_all[j][i] * x[wheels[j].dofs[i]]).sum::<f64>() + m0_all[j]).collect();
    close(&inertia, &want_inertia, "wheel inertia");
    assert_eq!(step.layout(), SmallLayout { n_wheels: 2, n_vehicle: 3 });
}

#[test]
fn a_wheel_without_support_is_named() {
    // A zero track matrix cannot carry a massless, springless wheel: its contact
    // force is undetermined, and the error says which unknown.
    let mut rng = Lcg(3);
    let (a, _) = banded_spd(8, 1, &mut rng);
    let factor = SkylineLdlt::factor(&a).unwrap();
    let wheel = WheelAtStep {
        dofs: [0, 1, 2, 3],
        shape: shape_values(1.0, 0.5),
        profile: ProfilePoint::default(),
        imposed_acc_ms2: 0.0,
    };
    let constants = WheelConstants {
        offset_from_front_m: 0.0,
        static_load_n: 1.0,
        mass_kg: 0.0,
        stiffness_n_per_m: 0.0,
        damping_ns_per_m: 0.0,
        upper: Some(PointRow { bounce: 0, pitch: None }),
    };
    let zeros = vec![0.0; 8];
    let inputs = StepInputs {
        a0: 0.0,
        a1: 0.0,
        speed_m_per_s: 0.0,
        accel_m_per_s2: 0.0,
        track_rhs: &zeros,
        track_ha: &zeros,
        track_hv: &zeros,
        vehicle_rhs: &[0.0],
        vehicle_hv: &[0.0],
        // The vehicle DOF has no stiffness of its own: singular.
        vehicle_matrix: &[0.0],
        wheels: std::slice::from_ref(&wheel),
        constants: std::slice::from_ref(&constants),
    };
    let (mut q, mut u, mut p, mut inertia) = (vec![0.0; 8], vec![0.0], vec![0.0], vec![0.0]);
    let out = StepOutputs { track: &mut q, vehicle: &mut u, contact_n: &mut p, wheel_inertia_n: &mut inertia };
    let err = CoupledStep::new(8, 1, 1).solve(&factor, &inputs, out).unwrap_err();
    assert_eq!(err.pivot, 1, "the vehicle DOF, after the one contact force");
    assert_eq!(err.value, 0.0);
    assert_eq!(SmallLayout { n_wheels: 1, n_vehicle: 1 }.wheel_of(err.pivot), None);
}

#[test]
fn the_track_responses_of_a_batch_are_each_cases_sum_bit_for_bit() {
    // `track_responses` (cases side by side, one car's wheels unrolled) against the
    // plain per-case sum `q = y_b + Σ_k Z_k P_k,b` of `track_response`, for one car, a
    // train of any other wheel count, and several batch widths.
    let n = 23;
    let mut rng = Lcg(17);
    for n_wheels in [1, 3, 4, 8, 65] {
        for cases in [1, 2, 5, 16] {
            let mut step = CoupledStep::for_batch(n, n_wheels, 2, cases);
            for v in &mut step.block {
                *v = rng.next() * 1e-3;
            }
            for known in &mut step.known {
                for p in &mut known.p {
                    *p = rng.next() * 1e5;
                }
            }
            let wants: Vec<Vec<f64>> = (0..cases)
                .map(|b| {
                    let mut want = vec![0.0; n];
                    step.track_response(b, &step.known[b].p, &mut want);
                    want
                })
                .collect();
            // Rows past the first and short of the last, as around the wheels: the rows
            // outside them untouched.
            let (from, to) = (7, n - 5);
            let mut got = vec![vec![f64::NAN; n]; cases];
            let mut tracks: Vec<&mut [f64]> = got.iter_mut().map(|q| q.as_mut_slice()).collect();
            step.track_responses(&mut tracks, from..to);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            for (b, (q, want)) in got.iter().zip(&wants).enumerate() {
                assert!(q[..from].iter().chain(&q[to..]).all(|v| v.is_nan()), "rows outside `from..to` are left");
                assert_eq!(bits(&q[from..to]), bits(&want[from..to]), "{n_wheels} wheels, {cases} cases, case {b}");
            }
        }
    }
}

#[test]
fn a_batch_of_any_width_solves_each_case_as_alone_bit_for_bit() {
    // Cases that differ in their track right-hand sides, solved as one batch (the
    // shared sweep, the finishes at both ends side by side) and one by one; twisted,
    // and top-down (a factor without its bottom-up half, as where no window can be
    // had), the two within 1e-12 of each other.
    let mut rng = Lcg(23);
    let (n, n_u) = (30, 3);
    let (a, _) = banded_spd(n, 6, &mut rng);
    let (twisted, top_down) = (SkylineLdlt::factor(&a).unwrap(), SkylineLdlt::factor_top_down(&a).unwrap());
    let (wheels, constants) = two_wheels();
    let n_w = wheels.len();
    let Knowns { track_ha, track_hv, vehicle_rhs, vehicle_hv, av } = Knowns::random(&mut rng, n, n_u);
    for cases in [2, 3, 5, 9, 16] {
        let rhs: Vec<Vec<f64>> = (0..cases).map(|_| random_vec(&mut rng, n, 1e3)).collect();
        let inputs = |b: usize| StepInputs {
            a0: 1.6e5,
            a1: 400.0,
            speed_m_per_s: 30.0,
            accel_m_per_s2: 0.0,
            track_rhs: &rhs[b],
            track_ha: &track_ha,
            track_hv: &track_hv,
            vehicle_rhs: &vehicle_rhs,
            vehicle_hv: &vehicle_hv,
            vehicle_matrix: av.as_slice(),
            wheels: &wheels,
            constants: &constants,
        };
        type Outs = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);
        let fresh = || -> Outs { (vec![0.0; n], vec![0.0; n_u], vec![0.0; n_w], vec![0.0; n_w]) };
        let mut by_factor: Vec<Vec<Outs>> = vec![];
        for (how, factor) in [("twisted", &twisted), ("top-down", &top_down)] {
            let mut batch: Vec<Outs> = (0..cases).map(|_| fresh()).collect();
            let mut outs = batch.iter_mut().map(|(q, u, p, i)| StepOutputs {
                track: q,
                vehicle: u,
                contact_n: p,
                wheel_inertia_n: i,
            });
            let mut step = CoupledStep::for_batch(n, n_w, n_u, cases);
            step.solve_batch(factor, inputs, |_| outs.next().expect("one output a case")).unwrap();
            for (b, got) in batch.iter().enumerate() {
                let (mut q, mut u, mut p, mut i) = fresh();
                let out = StepOutputs { track: &mut q, vehicle: &mut u, contact_n: &mut p, wheel_inertia_n: &mut i };
                CoupledStep::new(n, n_w, n_u).solve(factor, &inputs(b), out).unwrap();
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                let what = format!("{how}, {cases} cases, case {b}");
                assert_eq!(bits(&got.0), bits(&q), "track, {what}");
                assert_eq!(bits(&got.1), bits(&u), "vehicle, {what}");
                assert_eq!(bits(&got.2), bits(&p), "contact forces, {what}");
                assert_eq!(bits(&got.3), bits(&i), "wheel inertia, {what}");
            }
            by_factor.push(batch);
        }
        let close = |x: &[f64], y: &[f64]| {
            let scale = y.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            x.iter().zip(y).all(|(a, b)| (a - b).abs() <= 1e-12 * scale)
        };
        for (t, d) in by_factor[0].iter().zip(&by_factor[1]) {
            assert!(close(&t.0, &d.0) && close(&t.1, &d.1) && close(&t.2, &d.2) && close(&t.3, &d.3), "{cases} cases");
        }
    }
}
