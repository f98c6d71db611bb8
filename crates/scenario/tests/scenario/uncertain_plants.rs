//! `[uncertainty]` and the flown plant's overrides: groups widen the model file's ranges,
//! bad groups and fractions are refused on their line, and a configuration with
//! `plant_overrides` flies the perturbed plant while its designs and Kalman filter stay the
//! nominal ones.

use controller::Kind;
use scenario::uncertainty::{Group, UncertaintySettings};
use scenario::{RunConfig, Scenario, Setup, SetupError};
use std::collections::BTreeMap;

const HELIX: &str = include_str!("../../../../scenarios/helix.toml");

fn nominal() -> RunConfig {
    let (s, _) = Scenario::load("helix").expect("helix");
    RunConfig::from_scenario(&s)
}

#[test]
fn the_helix_widens_every_identified_parameter_by_twenty_percent() {
    let (s, _) = Scenario::load("helix").expect("helix");
    let u = s.uncertainty();
    assert_eq!(u, UncertaintySettings::all(0.2));
    let (params, _) = plant::load_model("r50-cruise").expect("model");
    let ranges = u.ranges(&params);
    // Every parameter but the trim's three, all nonzero in the cruise file.
    assert_eq!(ranges.len(), 29);
    assert!(ranges.iter().all(|r| !r.name.starts_with("trim.")));
    let ab = ranges.iter().find(|r| r.name == "rotor.ab").expect("ab");
    assert_eq!(ab.nominal, -0.1892);
    assert!((ab.range[0] - -0.1892 * 1.2).abs() < 1e-15);
    assert!((ab.range[1] - -0.1892 * 0.8).abs() < 1e-15);
    let tau = ranges
        .iter()
        .find(|r| r.name == "rotor.tau_f_s")
        .expect("τf");
    assert!(tau.positive);
}

#[test]
fn groups_widen_the_model_files_ranges_and_never_narrow_them() {
    let (params, _) = plant::load_model("r50-cruise").expect("model");
    let text = include_str!("../../../../models/r50-cruise.toml").replacen(
        "xu = -0.05046",
        "xu = { value = -0.05046, relative = 0.5 }",
        1,
    );
    let wide = plant::ModelParams::parse(&text, "wide.toml").expect("parses");
    let groups = UncertaintySettings {
        groups: BTreeMap::from([(Group::Fuselage, 0.1), (Group::Control, 0.3)]),
    };
    let ranges = groups.ranges(&wide);
    let get = |n: &str| ranges.iter().find(|r| r.name == n).map(|r| r.range);
    // xu keeps the file's ±50 %; mu gets the fuselage's ±10 %; nped the control group's ±30 %.
    let xu = get("fuselage.xu").expect("xu");
    assert!((xu[0] - -0.05046 * 1.5).abs() < 1e-15);
    let mu = get("fuselage.mu").expect("mu");
    assert!((mu[1] - -0.05611 * 0.9).abs() < 1e-15);
    let nped = get("yaw.nped").expect("nped");
    assert!((nped[1] - 33.07 * 1.3).abs() < 1e-12);
    assert_eq!(get("yaw.nr"), None, "yaw.nr is in no group");
    assert_eq!(UncertaintySettings::default().ranges(&params), vec![]);
}

#[test]
fn bad_groups_and_fractions_are_refused_on_their_line() {
    let unknown = HELIX.replace("all = 0.2 ", "everything = 0.2 ");
    let msg = Scenario::parse(&unknown, "bad.toml")
        .expect_err("unknown group")
        .to_string();
    let line = unknown
        .lines()
        .position(|l| l.starts_with("everything"))
        .expect("line")
        + 1;
    assert!(msg.starts_with(&format!("bad.toml:{line}:")), "{msg}");
    assert!(msg.contains("everything") && msg.contains("rotor"), "{msg}");
    let big = HELIX.replace("all = 0.2 ", "all = 0.2\nrotor = 1.5 ");
    let msg = Scenario::parse(&big, "bad.toml")
        .expect_err("too wide")
        .to_string();
    let line = big
        .lines()
        .position(|l| l.starts_with("rotor = 1.5"))
        .expect("line")
        + 1;
    assert!(
        msg.starts_with(&format!("bad.toml:{line}: field `uncertainty.rotor`")),
        "{msg}"
    );
}

#[test]
fn plant_overrides_fly_a_perturbed_plant_with_the_nominal_designs() {
    let base = Setup::new(&nominal()).expect("nominal");
    assert_eq!(base.plant, base.plant_flown);
    let mut config = nominal();
    config.plant_overrides = BTreeMap::from([("rotor.ab".to_owned(), -0.25)]);
    let perturbed = Setup::new(&config).expect("perturbed");
    assert_eq!(
        perturbed.plant, base.plant,
        "the designs' plant is the nominal one"
    );
    assert_eq!(
        perturbed.kalman.m, base.kalman.m,
        "the Kalman filter is the nominal one"
    );
    assert_eq!(
        perturbed.design(Kind::Lqi).expect("lqi").form,
        base.design(Kind::Lqi).expect("lqi").form
    );
    assert_ne!(perturbed.plant_flown.a(), base.plant.a());
    // The flown plant is the model file with that value, discretized.
    let (params, _) = plant::load_model("r50-cruise").expect("model");
    let want =
        plant::R50Model::from_params(&params.with_values(&config.plant_overrides).expect("known"))
            .expect("model")
            .discretize(0.01)
            .expect("zoh");
    assert_eq!(perturbed.plant_flown, want);
    // The cheap path gives the same setup.
    let cheap = base
        .with_plant_overrides(config.plant_overrides.clone())
        .expect("cheap");
    assert_eq!(cheap.plant_flown, perturbed.plant_flown);
    assert_eq!(cheap.config, perturbed.config);
}

#[test]
fn the_overrides_travel_in_the_run_configuration_json() {
    let mut config = nominal();
    let plain = serde_json::to_string(&config).expect("json");
    assert!(!plain.contains("plant_overrides"), "omitted when empty");
    config.plant_overrides = BTreeMap::from([("yaw.nr".to_owned(), -5.0)]);
    let text = serde_json::to_string(&config).expect("json");
    let back: RunConfig = serde_json::from_str(&text).expect("parses");
    assert_eq!(back, config);
}

#[test]
fn an_unknown_override_is_the_users_error() {
    let mut config = nominal();
    config.plant_overrides = BTreeMap::from([("rotor.zz".to_owned(), 1.0)]);
    let e = Setup::new(&config).expect_err("unknown");
    assert!(
        matches!(e, SetupError::PlantOverride(_)) && e.is_user_error(),
        "{e}"
    );
    assert!(e.to_string().contains("rotor.zz"), "{e}");
}
