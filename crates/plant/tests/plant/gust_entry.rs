//! How the air enters the model (docs/model.md, "Gusts and wind"): `B_g = −A E` holds exactly
//! the stability derivatives of the velocity columns, read here from the shipped model files
//! themselves (not from the model's assembly); and a vehicle drifting with a uniform air mass
//! feels no aerodynamic force, so `x = E v_air` stays where it is.

use nalgebra::DVector;
use plant::model::ix;
use plant::sim::{AirInput, Instruments, PlantSim, ProcessNoiseEntry};
use plant::{R50Model, load_model};

fn table(file: &str) -> toml::Table {
    let text = std::fs::read_to_string(format!(
        "{}/../../models/{file}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .expect("model file");
    toml::from_str(&text).expect("TOML")
}

fn value(t: &toml::Table, section: &str, key: &str) -> f64 {
    t[section][key].as_float().expect("a number")
}

#[test]
fn the_gust_entry_is_minus_the_velocity_derivatives_of_the_file() {
    for (file, coupled) in [("r50-hover", true), ("r50-cruise", false)] {
        let t = table(file);
        let (params, _) = load_model(file).expect("shipped");
        let bg = R50Model::from_params(&params).expect("model").gust_input();
        let f = |k: &str| -value(&t, "fuselage", k);
        let mut want = nalgebra::DMatrix::<f64>::zeros(13, 3);
        want[(ix::U, 0)] = f("xu");
        want[(ix::V, 1)] = f("yv");
        want[(ix::W, 2)] = -value(&t, "heave", "zw");
        want[(ix::P, 0)] = f("lu");
        want[(ix::P, 1)] = f("lv");
        want[(ix::Q, 0)] = f("mu");
        want[(ix::Q, 1)] = f("mv");
        if coupled {
            want[(ix::R, 1)] = -value(&t, "hover_coupling", "nv");
            want[(ix::R, 2)] = -value(&t, "hover_coupling", "nw");
        }
        assert_eq!(bg, want, "{file}: B_g = -A E, every other entry 0");
    }
}

#[test]
fn a_vehicle_drifting_with_a_uniform_air_mass_feels_no_force() {
    let (params, _) = load_model("r50-cruise").expect("shipped");
    let model = R50Model::from_params(&params).expect("model");
    let discrete = model.discretize(0.01).expect("ZOH");
    let gust = model
        .discretize_gust_input(0.01)
        .expect("ZOH of the air's entry");
    let mut sim = PlantSim::new(&discrete, ProcessNoiseEntry::Inputs)
        .with_instruments(gust, &Instruments::default())
        .expect("ideal instruments");
    // The plant at x = 0 in a gust of (3, −2, 1) ft/s: it accelerates with the air.
    let air = AirInput {
        gust_body_ftps: [3.0, -2.0, 1.0],
        wind_ned_ftps: [0.0; 3],
    };
    sim.apply(Some([0.0; 4]), &[0.0; 4], &air);
    let pushed = sim.state().clone();
    assert!(
        pushed.norm() > 1e-4,
        "the gust moves a vehicle at rest: {pushed}"
    );

    // Started moving with the air (u, v, w = the gust), the same gust changes nothing.
    let x0 = DVector::from_iterator(13, [3.0, -2.0, 1.0].into_iter().chain([0.0; 10]));
    let (f, g_g) = (
        discrete.a(),
        model.discretize_gust_input(0.01).expect("ZOH"),
    );
    let x1 = f * &x0 + g_g * DVector::from_row_slice(&air.gust_body_ftps);
    let drift = (&x1 - &x0).norm() / x0.norm();
    assert!(
        drift < 1e-12,
        "x = E v_air is an equilibrium: relative change {drift:e}"
    );
}

#[test]
fn a_steady_wind_is_turned_into_body_axes_by_the_attitude() {
    let (params, _) = load_model("r50-hover").expect("shipped");
    let model = R50Model::from_params(&params).expect("model");
    let discrete = model.discretize(0.01).expect("ZOH");
    let gust = model.discretize_gust_input(0.01).expect("ZOH");
    let fresh = || {
        PlantSim::new(&discrete, ProcessNoiseEntry::Inputs)
            .with_instruments(gust.clone(), &Instruments::default())
            .expect("ideal instruments")
    };
    // At zero attitude (ψ = 0: body x north, y east, z down) a wind NED is the same gust.
    let (mut by_wind, mut by_gust) = (fresh(), fresh());
    let wind = AirInput {
        gust_body_ftps: [0.0; 3],
        wind_ned_ftps: [4.0, 1.0, -0.5],
    };
    let gust_same = AirInput {
        gust_body_ftps: [4.0, 1.0, -0.5],
        wind_ned_ftps: [0.0; 3],
    };
    by_wind.apply(Some([0.0; 4]), &[0.0; 4], &wind);
    by_gust.apply(Some([0.0; 4]), &[0.0; 4], &gust_same);
    assert_eq!(by_wind.state(), by_gust.state());
}
