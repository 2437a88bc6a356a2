//! The peak columns of the tables (DESIGN.md section 3): names (with the unit), labels,
//! how each is read from a case's peaks, what it needs, whether it is charted. Tables,
//! summaries, bounds and charts all read this one list: a new peak column is one entry
//! here (and, for a new signal, its extremes in `peaks`).

use super::CasePeaks;

/// One peak column: its name (unit in the name) and how to read it and its time.
pub struct PeakColumn {
    pub name: &'static str,
    pub value: fn(&CasePeaks) -> f64,
    /// Time of the peak (s).
    pub time: fn(&CasePeaks) -> f64,
    /// What the column means, for summaries.
    pub label: &'static str,
    /// The same, short enough for a chart's axis, with the unit.
    pub axis: &'static str,
    /// What a case must have for the column to hold a value.
    pub needs: Needs,
    /// `vtb run` charts it against each swept parameter (a bounded column is charted too).
    pub charted: bool,
    /// The summary's statistics over random-track samples show it (mean / p95 / bound).
    pub sample_summary: bool,
    /// Significant digits shown in summaries and on the console (the tables keep every
    /// digit): four for a peak, five for the amplification factor, whose interest is its
    /// excess over 1.
    pub digits: usize,
}

/// What part of the model a peak column reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Needs {
    /// Every case has it.
    Nothing,
    /// A bridge span (and so a bridge observation point).
    Bridge,
    /// A vehicle with a car body (not moving forces).
    CarBody,
    /// A track (not `track.model = "none"`).
    Track,
    /// Wheels that carry vehicles (not moving forces, whose contact forces are their
    /// axle loads by definition).
    Vehicle,
}

impl Needs {
    /// Whether `case` gives the column a value; if not, why not.
    pub fn check(self, case: &crate::model::Case) -> Result<(), &'static str> {
        let lacks = match self {
            Needs::Nothing => false,
            Needs::Bridge => case.layout.spans.is_empty(),
            Needs::CarBody => !case.has_car_body(),
            Needs::Track => !case.track.is_modelled(),
            Needs::Vehicle => !case.has_car_body(),
        };
        if lacks { Err(self.missing()) } else { Ok(()) }
    }

    /// Why a case that lacks what this needs gives the column no value.
    pub fn missing(self) -> &'static str {
        match self {
            Needs::Nothing => "",
            Needs::Bridge => "the case has no bridge span (layout.spans is empty)",
            Needs::CarBody => {
                "the case's vehicles are moving forces (or run.vehicle_model = \"moving_forces\"), without a car body"
            }
            Needs::Track => "the case has no track (track.model = \"none\"): the loads act on the deck",
            Needs::Vehicle => {
                "the case's loads are moving forces (train.hslm, run.vehicle_model = \"moving_forces\"): their \
                 contact forces are the axle loads, with no wheel to unload or lift"
            }
        }
    }
}

fn t_max(e: Option<super::Extremes>) -> f64 {
    e.map_or(f64::NAN, |e| e.t_max_s)
}

fn t_abs(e: Option<super::Extremes>) -> f64 {
    e.map_or(f64::NAN, |e| e.abs_max().1)
}

pub const PEAK_COLUMNS: &[PeakColumn] = &[
    PeakColumn {
        name: "car_body_disp_mm",
        value: |p| p.car_body_disp_mm(),
        time: |p| t_max(p.car_body_disp_train()),
        label: "Car body displacement (mm)",
        axis: "Car body displacement (mm)",
        needs: Needs::CarBody,
        charted: false,
        sample_summary: false,
        digits: 4,
    },
    PeakColumn {
        name: "car_body_acc_ms2",
        value: |p| p.car_body_acc_ms2(),
        time: |p| t_abs(p.car_body_acc_train()),
        label: "Car body acceleration (m/s²)",
        axis: "Car body acceleration (m/s²)",
        needs: Needs::CarBody,
        charted: true,
        sample_summary: true,
        digits: 4,
    },
    PeakColumn {
        name: "rail_disp_mm",
        value: |p| p.rail_disp_mm(),
        time: |p| p.rail_disp.t_max_s,
        label: "Rail displacement (mm)",
        axis: "Rail displacement (mm)",
        needs: Needs::Track,
        charted: false,
        sample_summary: false,
        digits: 4,
    },
    PeakColumn {
        name: "rail_acc_ms2",
        value: |p| p.rail_acc_ms2(),
        time: |p| p.rail_acc.abs_max().1,
        label: "Rail acceleration (m/s²)",
        axis: "Rail acceleration (m/s²)",
        needs: Needs::Track,
        charted: true,
        sample_summary: false,
        digits: 4,
    },
    PeakColumn {
        name: "bridge_disp_mm",
        value: |p| p.bridge_disp_mm(),
        time: |p| t_max(p.bridge_disp_all()),
        label: "Bridge displacement, worst observation point (mm)",
        axis: "Bridge displacement (mm)",
        needs: Needs::Bridge,
        charted: true,
        sample_summary: true,
        digits: 4,
    },
    PeakColumn {
        name: "bridge_acc_ms2",
        value: |p| p.bridge_acc_ms2(),
        time: |p| t_abs(p.bridge_acc_all()),
        label: "Bridge acceleration, worst observation point (m/s²)",
        axis: "Bridge deck acceleration (m/s²)",
        needs: Needs::Bridge,
        charted: true,
        sample_summary: false,
        digits: 4,
    },
    PeakColumn {
        name: "bridge_acc_en_ms2",
        value: |p| p.bridge_acc_en_ms2(),
        time: |p| t_abs(p.bridge_acc_en_all()),
        label: "Bridge acceleration in the EN 1990 A2 band, worst observation point (m/s²)",
        axis: "Deck acceleration, EN 1990 A2 band (m/s²)",
        needs: Needs::Bridge,
        charted: false,
        sample_summary: true,
        digits: 4,
    },
    PeakColumn {
        name: "bridge_disp_static_mm",
        value: |p| p.bridge_disp_static_mm(),
        time: |p| t_max(p.bridge_disp_static_all()),
        label: "Bridge static displacement under the same loads, worst observation point (mm)",
        axis: "Bridge static displacement (mm)",
        needs: Needs::Bridge,
        charted: false,
        sample_summary: false,
        digits: 4,
    },
    PeakColumn {
        name: "bridge_daf",
        value: |p| p.bridge_daf(),
        time: |p| t_max(p.bridge_disp_all()),
        label: "Dynamic amplification of the bridge displacement, 1 + φ'dyn",
        axis: "Dynamic amplification 1 + φ'dyn",
        needs: Needs::Bridge,
        charted: false,
        sample_summary: false,
        digits: 5,
    },
    PeakColumn {
        name: "bridge_end_rotation_rad",
        value: |p| p.bridge_end_rotation.max,
        time: |p| p.bridge_end_rotation.t_max_s,
        label: "Bridge end rotation, largest over the bearings (rad)",
        axis: "Bridge end rotation (rad)",
        needs: Needs::Bridge,
        charted: false,
        sample_summary: false,
        digits: 3,
    },
    PeakColumn {
        name: "contact_front_max_kn",
        value: |p| p.of_vehicles(p.contact_front().max / 1e3),
        time: |p| p.of_vehicles(p.contact_front().t_max_s),
        label: "Contact force front wheel, max (kN)",
        axis: "Front wheel contact force, max (kN)",
        needs: Needs::Vehicle,
        charted: true,
        sample_summary: false,
        digits: 4,
    },
    PeakColumn {
        name: "contact_front_min_kn",
        value: |p| p.of_vehicles(p.contact_front().min / 1e3),
        time: |p| p.of_vehicles(p.contact_front().t_min_s),
        label: "Contact force front wheel, min (kN)",
        axis: "Front wheel contact force, min (kN)",
        needs: Needs::Vehicle,
        charted: false,
        sample_summary: false,
        digits: 4,
    },
    PeakColumn {
        name: "contact_rear_max_kn",
        value: |p| p.of_vehicles(p.contact_rear().max / 1e3),
        time: |p| p.of_vehicles(p.contact_rear().t_max_s),
        label: "Contact force rear wheel, max (kN)",
        axis: "Rear wheel contact force, max (kN)",
        needs: Needs::Vehicle,
        charted: false,
        sample_summary: false,
        digits: 4,
    },
    PeakColumn {
        name: "contact_rear_min_kn",
        value: |p| p.of_vehicles(p.contact_rear().min / 1e3),
        time: |p| p.of_vehicles(p.contact_rear().t_min_s),
        label: "Contact force rear wheel, min (kN)",
        axis: "Rear wheel contact force, min (kN)",
        needs: Needs::Vehicle,
        charted: false,
        sample_summary: false,
        digits: 4,
    },
    PeakColumn {
        name: "unloading_ratio",
        value: |p| p.of_vehicles(p.unloading_ratio()),
        time: |p| p.of_vehicles(p.unloading_ratio_t_s()),
        label: "Unloading ratio, worst wheel",
        axis: "Unloading ratio ΔQ/Q₀",
        needs: Needs::Vehicle,
        charted: true,
        sample_summary: true,
        digits: 3,
    },
    PeakColumn {
        name: "contact_loss_s",
        value: |p| p.of_vehicles(p.contact_loss_s),
        time: |p| p.of_vehicles(p.first_contact_loss.map_or(f64::NAN, |l| l.t_s)),
        label: "Time with a wheel in tension (rigid contact) or off the rail (Hertz), whole run (s)",
        axis: "Time in tension or off the rail (s)",
        needs: Needs::Vehicle,
        charted: false,
        sample_summary: false,
        digits: 3,
    },
    PeakColumn {
        name: "contact_impact_max_kn",
        value: |p| p.of_vehicles(p.contact_impact_max_n / 1e3),
        time: |p| p.of_vehicles(p.contact_impact_t_s),
        label: "Largest contact force within 20 ms of a wheel landing on the rail (kN)",
        axis: "Landing impact force (kN)",
        needs: Needs::Vehicle,
        charted: true,
        sample_summary: false,
        digits: 4,
    },
    PeakColumn {
        name: "wheel_load_front_max_kn",
        value: |p| p.of_vehicles(p.wheel_load_front().max / 1e3),
        time: |p| p.of_vehicles(p.wheel_load_front().t_max_s),
        label: "Wheel load front wheel (static + suspension), max (kN)",
        axis: "Front wheel load, max (kN)",
        needs: Needs::Vehicle,
        charted: false,
        sample_summary: false,
        digits: 4,
    },
    PeakColumn {
        name: "energy_balance_error",
        value: |p| p.energy_balance_error,
        time: |p| p.energy_balance_error_t_s,
        label: "Share of the energy passing through the system that the solution made up (energy balance error, largest)",
        axis: "Energy balance error (-)",
        needs: Needs::Nothing,
        charted: false,
        sample_summary: false,
        digits: 3,
    },
];

/// The column of that name.
pub fn peak_column(name: &str) -> Option<&'static PeakColumn> {
    PEAK_COLUMNS.iter().find(|c| c.name == name)
}
