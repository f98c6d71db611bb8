//! Scenario files: the shipped ones load, broken ones are refused naming file, line and field.

use supervisor::{Scenario, ScenarioError};

#[test]
fn shipped_scenarios_load_with_the_paper_defaults() {
    for (name, _) in supervisor::scenario::SHIPPED {
        let (s, shown) = Scenario::load(name).expect("shipped scenario loads");
        assert!(shown.contains(name));
        assert_eq!(s.ts_s(), 0.01);
        assert_eq!(s.ticks(), 10_000);
        assert_eq!(s.noise.measurement_sigma_ftps, [1.0; 3]);
        assert_eq!(s.noise.process_sigma, 9e-4);
        assert_eq!(s.weights.lqi.r, [2.0, 2.0, 35.0, 1.0]);
    }
}

fn parse_err(text: &str) -> ScenarioError {
    Scenario::parse(text, "bad.toml").expect_err("must be refused")
}

const HELIX: &str = include_str!("../../scenarios/helix.toml");

fn line_of(text: &str, prefix: &str) -> usize {
    text.lines()
        .position(|l| l.starts_with(prefix))
        .expect("present")
        + 1
}

#[test]
fn unknown_field_names_file_and_line() {
    let text = HELIX.replace("seed = 1", "seed = 1\nsed = 2");
    let msg = parse_err(&text).to_string();
    assert!(
        msg.starts_with(&format!("bad.toml:{}:", line_of(&text, "sed = 2"))),
        "{msg}"
    );
    assert!(msg.contains("unknown field `sed`"), "{msg}");
}

#[test]
fn negative_duration_names_the_field() {
    let text = HELIX.replace("duration_s = 100.0", "duration_s = -5.0");
    let msg = parse_err(&text).to_string();
    assert!(
        msg.starts_with(&format!("bad.toml:{}:", line_of(&text, "duration_s"))),
        "{msg}"
    );
    assert!(msg.contains("duration_s"), "{msg}");
}

#[test]
fn bad_helix_period_names_the_reference() {
    let text = HELIX.replace("period_s = 50.0", "period_s = 0.0");
    let msg = parse_err(&text).to_string();
    assert!(msg.contains("reference.period_s"), "{msg}");
}

#[test]
fn wrong_type_and_unknown_controller_are_refused() {
    let msg = parse_err(&HELIX.replace("seed = 1", "seed = \"one\"")).to_string();
    assert!(msg.contains("bad.toml:") && msg.contains("seed"), "{msg}");
    let msg = parse_err(&HELIX.replace("kind = \"lqi\"", "kind = \"pid\"")).to_string();
    assert!(msg.contains("pid"), "{msg}");
}

#[test]
fn helix_reference_is_the_papers_form() {
    let (s, _) = Scenario::load("helix").expect("loads");
    let r0 = s.reference().at(0.0);
    assert_eq!(r0, [5.0, 0.0, -1.0]);
    let quarter = s.reference().at(12.5);
    assert!(quarter[0].abs() < 1e-12 && (quarter[1] - 5.0).abs() < 1e-12);
}

#[test]
fn steps_reference_is_piecewise_constant() {
    let (s, _) = Scenario::load("steps").expect("loads");
    assert_eq!(s.reference().at(5.0), [0.0; 3]);
    assert_eq!(s.reference().at(10.0), [5.0, 0.0, 0.0]);
    assert_eq!(s.reference().at(99.0), [0.0, 5.0, -2.0]);
}
