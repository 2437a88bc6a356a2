//! The frequency band of the EN 1990 A2 deck-acceleration check on a beam of the bridge.

use crate::model::layout::Span;
use crate::signal::Band;

use crate::fe::beam_modes::{BeamModes, beam_frequencies_hz, en_cut_off_hz as cut_off_hz};

/// The bending frequencies the EN checks quote, of the beam under a case's bridge point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BridgeFrequencies {
    /// First bending frequency n0 (Hz).
    pub n0_hz: f64,
    /// Third bending frequency n3 (Hz).
    pub n3_hz: f64,
    /// The cut-off of the deck-acceleration check, max(30 Hz, 1.5 n0, n3).
    pub cut_off_hz: f64,
    /// The beam's stated damping ratio.
    pub damping_ratio: f64,
}

impl BridgeFrequencies {
    /// The same frequencies (the damping aside).
    pub fn same_frequencies(&self, other: &Self) -> bool {
        (self.n0_hz, self.n3_hz, self.cut_off_hz) == (other.n0_hz, other.n3_hz, other.cut_off_hz)
    }
}

/// The frequencies of the beam under `case`'s bridge point; `None` without spans.
pub fn bridge_frequencies_hz(case: &crate::model::Case) -> Option<BridgeFrequencies> {
    let x = case.bridge_point_m()?;
    let k = case.layout.span_at(x)?;
    let beam = case.layout.beams().into_iter().find(|b| b.contains(&k))?;
    let f = beam_frequencies_hz(&case.layout.spans[beam.clone()]);
    Some(BridgeFrequencies {
        n0_hz: f[0],
        n3_hz: f.get(2).copied().unwrap_or(f64::NAN),
        cut_off_hz: cut_off_hz(&f),
        damping_ratio: case.layout.spans[beam.start].damping(),
    })
}

/// Frequency (Hz) up to which EN 1990 A2, A2.4.4.2.1 asks for the deck acceleration of a
/// beam: `max(30 Hz, 1.5 f1, f3)`, with `f1`, `f3` its first and third bending frequencies.
pub fn acceleration_check_frequency_hz(spans: &[Span]) -> f64 {
    cut_off_hz(&beam_frequencies_hz(spans))
}

/// The band of the EN 1990 A2 deck-acceleration check on a beam over `spans`
/// (A2.4.4.2.1: the response counted up to `max(30 Hz, 1.5 f1, f3)`, the modes at that
/// frequency included): everything up to the cut-off kept, nothing from the beam's next
/// bending mode above it on (or from 1.5 x the cut-off, if that is lower). For a single
/// simply supported span the cut-off is `f3 = 9 f1` and the stop `1.5 f3 < f4 = 16 f1`.
pub fn acceleration_band(spans: &[Span]) -> Band {
    let f = beam_frequencies_hz(spans);
    let keep = cut_off_hz(&f);
    let next = f.iter().copied().find(|&x| x > keep * (1.0 + 1e-9)).unwrap_or(f64::INFINITY);
    Band { keep_up_to_hz: keep, remove_from_hz: next.min(1.5 * keep) }
}

/// Weights over the track's DOFs, `(DOF, weight)` for the nonzero ones.
pub type DofWeights = Vec<(usize, f64)>;

/// The EN-band deck acceleration at `x_m` as EN 1990 A2 defines it, from the bridge's own
/// modes: the weights `g` (over the track's DOFs, nonzero ones only) with
/// ```text
/// a_EN(x) = Σ_{k: f_k <= cut-off} φ_k(x) φ_kᵀ M_b q̈ = g · q̈,    g = Σ_k φ_k(x) M_b φ_k / (φ_kᵀ M_b φ_k)
/// ```
/// `φ_k` the bending modes of the beam under `x_m` alone ([`BeamModes`]), taken at the
/// mesh's nodes (deflection and slope), `M_b` the beam's consistent mass on the mesh; the
/// division makes each mode mass-normalised on the mesh itself. The bare-deck modes span
/// the beam's DOFs, so the sum over all of them would give the deck's acceleration at
/// `x_m`; up to the cut-off it is the part EN counts, whatever frequencies the wheels
/// force those modes at. `None` off the spans.
pub fn modal_band_weights(
    case: &crate::model::Case,
    mesh: &crate::fe::Mesh,
    dofs: &crate::fe::DofMap,
    x_m: f64,
) -> Option<DofWeights> {
    use crate::fe::Layer;
    use crate::fe::beam_element::consistent_mass;
    use crate::fe::hermite::shape_values;
    let layout = &case.layout;
    let span = layout.span_at(x_m)?;
    let beam = layout.beams().into_iter().find(|b| b.contains(&span))?;
    let spans = &layout.spans[beam.clone()];
    let frequencies = beam_frequencies_hz(spans);
    let cut_off = cut_off_hz(&frequencies);
    let modes = BeamModes::of(spans);
    let kept = frequencies.iter().take_while(|&&f| f <= cut_off * (1.0 + 1e-9)).count().min(modes.len());
    let beam_start_m = layout.span_extent_m(beam.start).0;
    let nodal = |k: usize, x: f64| modes.shape_at(k, x - beam_start_m);
    let mut g: std::collections::BTreeMap<usize, f64> = Default::default();
    for k in 0..kept {
        let mut mass_phi: std::collections::BTreeMap<usize, f64> = Default::default();
        let mut modal_mass = 0.0;
        for s in beam.clone() {
            let m = layout.spans[s].section.mass_per_length_kg_per_m;
            let (first, last) = mesh.span_nodes(s);
            for e in first..last {
                let (xa, xb) = (mesh.node_x_m(e), mesh.node_x_m(e + 1));
                let ((wa, ta), (wb, tb)) = (nodal(k, xa), nodal(k, xb));
                let phi = [wa, ta, wb, tb];
                let me = consistent_mass(m, xb - xa);
                let eqs = dofs.element(Layer::Bridge(s), e).expect("span element");
                for a in 0..4 {
                    let row: f64 = (0..4).map(|b| me[(a, b)] * phi[b]).sum();
                    modal_mass += phi[a] * row;
                    if let Some(d) = eqs[a] {
                        *mass_phi.entry(d).or_default() += row;
                    }
                }
            }
        }
        let (e, xi) = mesh.locate_in_span(span, x_m);
        let sh = shape_values(mesh.element_length_m(e), xi);
        let ((wa, ta), (wb, tb)) = (nodal(k, mesh.node_x_m(e)), nodal(k, mesh.node_x_m(e + 1)));
        let at_point: f64 = sh.n.iter().zip([wa, ta, wb, tb]).map(|(n, p)| n * p).sum();
        for (d, v) in mass_phi {
            *g.entry(d).or_default() += at_point * v / modal_mass;
        }
    }
    Some(g.into_iter().filter(|(_, v)| *v != 0.0).collect())
}

/// The bending modes of the beam under `case`'s bridge point up to the EN cut-off, each
/// with the damping ratio the bridge's Rayleigh damping gives it: `(f_k Hz, ζ_k)`;
/// `None` without spans.
pub fn damping_in_band(case: &crate::model::Case) -> Option<Vec<(f64, f64)>> {
    let layout = &case.layout;
    let span = layout.span_at(case.bridge_point_m()?)?;
    let beam = layout.beams().into_iter().find(|b| b.contains(&span))?;
    let spans = &layout.spans[beam.clone()];
    let frequencies = beam_frequencies_hz(spans);
    let cut_off = cut_off_hz(&frequencies);
    let rayleigh = crate::fe::rayleigh::RayleighDamping::beam(spans[0].damping(), spans);
    Some(
        frequencies
            .iter()
            .take_while(|&&f| f <= cut_off * (1.0 + 1e-9))
            .map(|&f| (f, rayleigh.ratio_at(2.0 * std::f64::consts::PI * f)))
            .collect(),
    )
}
