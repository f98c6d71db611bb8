//! Everything the atmosphere, the servos and the sensors add is off by default: the shipped
//! helix flies exactly as it did before they existed. The expected figures are frozen from the
//! helirig binary of commit 90e5e4b (the last one without them): `helirig run --lockstep
//! --controller KIND` on the shipped helix (100 s, seed 1, paper noise), its `--summary-json`
//! printed with Python's `repr` (every digit of the f64). The in-process loop gives the rig's
//! records bit for bit (`rig_lockstep`'s test), so the comparison is exact.

use controller::Kind;
use scenario::{RunConfig, Scenario, Setup};
use supervisor::{inproc, summary::Metrics};

/// (design, rms error u, v, w [ft/s], rms horizontal position error [ft], largest |demand| of
/// δlat and δcol [rad]) of commit 90e5e4b.
const BEFORE: [(Kind, [f64; 6]); 5] = [
    (
        Kind::Lqi,
        [
            0.9607987105862708,
            0.5159912368109832,
            0.11001934193554742,
            2.3166596453814225,
            0.017885430716798323,
            0.15539863760947206,
        ],
    ),
    (
        Kind::Lqgi,
        [
            0.9680313357437991,
            0.5241269866247795,
            0.1146853087009138,
            2.3379979940202897,
            0.02158281589723343,
            0.15526730821125653,
        ],
    ),
    (
        Kind::H2,
        [
            0.7376042083642576,
            0.30641201211253216,
            0.15811233163892702,
            2.2986026064653315,
            0.02933698029576574,
            0.24632549850412547,
        ],
    ),
    (
        Kind::Hinf,
        [
            0.4548620592266367,
            0.24539761413701822,
            0.19054902759390446,
            1.3677964136334675,
            0.07554001977239141,
            0.5659478137188572,
        ],
    ),
    (
        Kind::Mixed,
        [
            0.5828727883190197,
            0.2720090153770202,
            0.14989088385979682,
            1.6903516197198172,
            0.03941618911619587,
            0.3702220660753677,
        ],
    ),
];

#[test]
fn the_shipped_helix_flies_exactly_as_before_the_air_servos_and_sensors() {
    let (s, _) = Scenario::load("helix").expect("shipped scenario");
    let config = RunConfig::from_scenario(&s);
    assert_eq!(config.atmosphere, Default::default(), "calm air by default");
    assert_eq!(config.servos, Default::default(), "ideal servos by default");
    assert_eq!(
        config.sensors,
        Default::default(),
        "ideal sensors by default"
    );
    let setup = Setup::new(&config).expect("setup");
    for (kind, want) in BEFORE {
        let records = inproc::fly(&setup, kind, config.ticks()).expect("fly");
        let m = Metrics::of(&records);
        let got = [
            m.rms_error.u,
            m.rms_error.v,
            m.rms_error.w,
            m.position_error_ft.rms_horizontal,
            m.max_abs_demand_rad.lat,
            m.max_abs_demand_rad.col,
        ];
        assert_eq!(got, want, "{kind}: the figures of commit 90e5e4b");
        assert!(
            records
                .iter()
                .all(|r| r.gust_body_ftps == [0.0; 3] && r.dropped_mask == 0),
            "{kind}: no air, no dropout"
        );
    }
}
