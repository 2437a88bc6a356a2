//! Model parameters a case does not use: set in a study, each would run as a silent
//! no-op (identical rows along an axis), so a study that sets one is refused. The rules
//! follow the model's own choices: the contact law, the track model, how the train is
//! given, and whether the wheels are moving forces.

use super::Case;
use super::error::ParamPath;
use super::settings::ContactModel;

/// Why `case` does not use the parameter at `path` (dotted, list indices included), if
/// it does not.
pub fn unused_by(case: &Case, path: &ParamPath) -> Option<String> {
    let dotted = path.dotted();
    let keys: Vec<&str> = dotted.split('.').filter(|k| k.parse::<usize>().is_err()).collect();
    let contact = case.run.contact;
    if keys.last() == Some(&"wheel_radius_m") && keys.first().is_some_and(|k| *k == "vehicle" || *k == "train") {
        if contact.model() == ContactModel::Rigid {
            return Some(
                "the wheel radius only sets Hertz's constant G, and this case's contact is rigid (run.contact = \
                 \"rigid\"): set run.contact = \"hertz\" to use it"
                    .into(),
            );
        }
        if contact.hertz_constant().is_some() {
            return Some(
                "run.contact gives Hertz's constant G directly (hertz_constant_m_per_n_2_3), so the wheel radius is \
                 not used"
                    .into(),
            );
        }
    }
    if dotted == "run.contact.hertz_constant_m_per_n_2_3" && contact.model() == ContactModel::Rigid {
        return Some("rigid contact has no Hertz constant: give run.contact.model = \"hertz\" with it".into());
    }
    if keys.first() == Some(&"track") && keys.get(1).is_some_and(|k| *k != "model") && !case.track.is_modelled() {
        return Some("track.model = \"none\": the loads act on the deck, without rail, slab or layer".into());
    }
    let train = &case.train;
    let given = if train.hslm.is_some() {
        Some("train.hslm")
    } else if !train.axles.is_empty() {
        Some("train.axles")
    } else {
        None
    };
    let vehicle_part = keys.first() == Some(&"vehicle")
        || (keys.first() == Some(&"train") && keys.get(1).is_some_and(|k| ["count", "vehicles"].contains(k)));
    if let Some(given) = given
        && vehicle_part
    {
        return Some(format!(
            "the train is given by {given}, so the vehicle, train.count and train.vehicles are not used"
        ));
    }
    if keys.first() == Some(&"irregularities")
        && keys.get(1).is_some_and(|k| ["dips", "random"].contains(k))
        && !wheels_ride_the_profile(case)
    {
        return Some(moving_forces_ignore_the_profile().into());
    }
    None
}

/// Whether the wheels follow the rail's profile (a dip, a random track): vehicles do,
/// moving forces (HSLM, axle loads, `run.vehicle_model = "moving_forces"`) are the
/// static loads on a level track and do not.
pub fn wheels_ride_the_profile(case: &Case) -> bool {
    case.has_car_body()
}

/// Why a profile parameter does nothing under moving forces.
pub fn moving_forces_ignore_the_profile() -> &'static str {
    "this case's loads are moving forces (train.hslm, train.axles or run.vehicle_model = \"moving_forces\"), the \
     static axle loads on a level track: a dip or a random profile under them is not used (a support void is)"
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::preset::{IrregularityKind, paper_case};
    use crate::model::settings::{Contact, ContactTable};
    use crate::model::track::TrackModel;

    #[test]
    fn each_rule_names_what_the_case_lacks_and_a_used_parameter_passes() {
        let paper = paper_case(IrregularityKind::SMOOTH);
        let at = |p: &str, c: &Case| unused_by(c, &ParamPath::parse(p));
        assert!(at("vehicle.wheel_radius_m", &paper).unwrap().contains("rigid"));
        assert!(at("run.contact.hertz_constant_m_per_n_2_3", &paper).is_some());
        assert!(at("vehicle.car_body_mass_kg", &paper).is_none());
        assert!(at("track.support.stiffness_n_per_m2", &paper).is_none());
        let mut hertz = paper.clone();
        hertz.run.contact = Contact::Model(ContactModel::Hertz);
        assert!(at("vehicle.wheel_radius_m", &hertz).is_none());
        hertz.run.contact =
            Contact::Table(ContactTable { model: ContactModel::Hertz, hertz_constant_m_per_n_2_3: Some(4e-8) });
        assert!(at("vehicle.wheel_radius_m", &hertz).unwrap().contains("directly"));
        let mut bare = paper.clone();
        bare.track.model = TrackModel::None;
        assert!(at("track.support.stiffness_n_per_m2", &bare).is_some());
        assert!(at("track.model", &bare).is_none());
        let mut hslm = paper.clone();
        hslm.train.hslm = Some(crate::model::hslm::Hslm::A1);
        assert!(at("vehicle.car_body_mass_kg", &hslm).unwrap().contains("train.hslm"));
        assert!(at("train.count", &hslm).is_some());
        assert!(at("irregularities.dips.0.depth_m", &hslm).is_some());
        assert!(at("irregularities.dips.0.depth_m", &paper).is_none());
    }
}
