//! Scenario files: the shipped ones load, broken ones are refused naming file, line and field.

use scenario::trajectory::Frame;
use scenario::{Scenario, ScenarioError};

#[test]
fn shipped_scenarios_load_with_the_paper_defaults() {
    for (name, _) in scenario::file::SHIPPED {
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

const HELIX: &str = include_str!("../../../../scenarios/helix.toml");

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
    let r0 = s.reference().target_at(0.0);
    assert_eq!(r0.velocity_ftps, [5.0, 0.0, -1.0]);
    assert_eq!(r0.position_world_ft, [0.0, 0.0, 0.0]);
    let quarter = s.reference().target_at(12.5);
    let v = quarter.velocity_ftps;
    assert!(v[0].abs() < 1e-12 && (v[1] - 5.0).abs() < 1e-12);
    // Half a turn (25 s of a 50 s turn at 5 ft/s): the far side of a circle of radius
    // V·T/2π = 39.79 ft, 25 ft up.
    let half = s.reference().target_at(25.0).position_world_ft;
    let radius = 5.0 * 50.0 / std::f64::consts::TAU;
    assert!(half[0].abs() < 1e-9, "{half:?}");
    assert!((half[1] - 2.0 * radius).abs() < 1e-9, "{half:?}");
    assert!((half[2] + 25.0).abs() < 1e-12, "{half:?}");
    assert_eq!(s.reference().frame(), Frame::World);
}

#[test]
fn helix_position_is_the_integral_of_its_velocity() {
    let (s, _) = Scenario::load("helix").expect("loads");
    let r = s.reference();
    // Trapezoidal integration of the velocity, 1 ms steps, against the closed-form position.
    let (dt, mut p) = (1e-3, [0.0; 3]);
    for k in 0..37_000 {
        let (a, b) = (r.target_at(k as f64 * dt), r.target_at((k + 1) as f64 * dt));
        for (i, p) in p.iter_mut().enumerate() {
            *p += 0.5 * dt * (a.velocity_ftps[i] + b.velocity_ftps[i]);
        }
    }
    let exact = r.target_at(37.0).position_world_ft;
    for i in 0..3 {
        assert!((p[i] - exact[i]).abs() < 1e-6, "{p:?} vs {exact:?}");
    }
}

#[test]
fn steps_reference_is_piecewise_constant_and_read_in_body_axes() {
    let (s, _) = Scenario::load("steps").expect("loads");
    let r = s.reference();
    assert_eq!(r.frame(), Frame::Body);
    assert_eq!(r.target_at(5.0).velocity_ftps, [0.0; 3]);
    assert_eq!(r.target_at(10.0).velocity_ftps, [5.0, 0.0, 0.0]);
    assert_eq!(r.target_at(99.0).velocity_ftps, [0.0, 5.0, -2.0]);
    // Position: 5 ft/s north from 10 s; from 30 s also 5 ft/s east; from 50 s 2 ft/s up;
    // from 70 s no more north. At 80 s: north 5·60 = 300, east 5·50 = 250, down −2·30 = −60.
    assert_eq!(r.target_at(80.0).position_world_ft, [300.0, 250.0, -60.0]);
    assert_eq!(r.target_at(10.0).position_world_ft, [0.0; 3]);
}

#[test]
fn waypoints_are_joined_by_straight_segments_at_constant_speed() {
    let text = r#"
name = "wp"
description = "waypoints"
duration_s = 30.0
[reference]
kind = "waypoints"
points = [[0.0, 0.0, 0.0, 0.0], [10.0, 50.0, 0.0, -10.0], [20.0, 50.0, 40.0, -10.0]]
"#;
    let s = Scenario::parse(text, "wp.toml").expect("parses");
    let r = s.reference();
    assert_eq!(r.frame(), Frame::World);
    let mid = r.target_at(5.0);
    assert_eq!(mid.position_world_ft, [25.0, 0.0, -5.0]);
    assert_eq!(mid.velocity_ftps, [5.0, 0.0, -1.0]);
    let second = r.target_at(15.0);
    assert_eq!(second.position_world_ft, [50.0, 20.0, -10.0]);
    assert_eq!(second.velocity_ftps, [0.0, 4.0, 0.0]);
    // After the last point: hold it.
    let after = r.target_at(25.0);
    assert_eq!(after.position_world_ft, [50.0, 40.0, -10.0]);
    assert_eq!(after.velocity_ftps, [0.0; 3]);
}

#[test]
fn waypoints_come_from_a_csv_file_next_to_the_scenario() {
    let dir = std::env::temp_dir().join(format!("helirig-wp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    std::fs::write(
        dir.join("path.csv"),
        "t_s,north_ft,east_ft,down_ft\n0,0,0,0\n# a comment\n4, 8, -4, 0\n",
    )
    .expect("csv");
    let scenario = dir.join("wp.toml");
    std::fs::write(
        &scenario,
        "name = \"wp\"\ndescription = \"csv\"\nduration_s = 5.0\n\
         [reference]\nkind = \"waypoints\"\ncsv = \"path.csv\"\n",
    )
    .expect("toml");
    let (s, _) = Scenario::load(scenario.to_str().expect("utf-8")).expect("loads");
    let t = s.reference().target_at(2.0);
    assert_eq!(t.position_world_ft, [4.0, -2.0, 0.0]);
    assert_eq!(t.velocity_ftps, [2.0, -1.0, 0.0]);

    std::fs::write(dir.join("path.csv"), "0,0,0,0\n1,2,x,4\n").expect("csv");
    let err = Scenario::load(scenario.to_str().expect("utf-8"))
        .expect_err("a bad number is refused")
        .to_string();
    assert!(
        err.contains("path.csv:2") && err.contains("not a number"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn waypoints_out_of_time_order_or_missing_are_refused() {
    let base = "name = \"wp\"\ndescription = \"x\"\nduration_s = 5.0\n[reference]\n\
                kind = \"waypoints\"\n";
    let msg = parse_err(&format!(
        "{base}points = [[1.0, 0, 0, 0], [0.5, 1, 1, 1]]\n"
    ))
    .to_string();
    assert!(
        msg.contains("reference.points") && msg.contains("comes after"),
        "{msg}"
    );
    let msg = parse_err(base).to_string();
    assert!(msg.contains("reference.points"), "{msg}");
}

#[test]
fn bad_guidance_gains_are_refused_with_their_line() {
    let text = HELIX.replace(
        "position_gain_per_s = [0.18, 0.18, 0.18]",
        "position_gain_per_s = [0.18, -1.0, 0.18]",
    );
    let msg = parse_err(&text).to_string();
    assert!(msg.contains("guidance.position_gain_per_s"), "{msg}");
    let line = HELIX
        .lines()
        .position(|l| l.starts_with("[guidance]"))
        .expect("the helix has [guidance]")
        + 1;
    assert!(msg.contains(&format!("bad.toml:{line}")), "{msg}");
}

#[test]
fn bad_noise_and_controller_tables_are_refused_with_their_own_line() {
    let text = HELIX.replace(
        "measurement_sigma_ftps = [1.0, 1.0, 1.0]",
        "measurement_sigma_ftps = [1.0, -1.0, 1.0]",
    );
    assert_ne!(text, HELIX, "the helix sets measurement_sigma_ftps");
    let msg = parse_err(&text).to_string();
    assert!(msg.contains("noise"), "{msg}");
    assert!(
        msg.starts_with(&format!("bad.toml:{}:", line_of(&text, "[noise]"))),
        "{msg}"
    );

    let text = HELIX.replacen("[controller]", "[controller]\ncommand = []", 1);
    assert_ne!(text, HELIX, "the helix has [controller]");
    let msg = parse_err(&text).to_string();
    assert!(msg.contains("controller.command"), "{msg}");
    assert!(
        msg.starts_with(&format!("bad.toml:{}:", line_of(&text, "[controller]"))),
        "{msg}"
    );
}

#[test]
fn a_bad_safety_limit_names_file_line_and_field() {
    let text = format!("{HELIX}\n[safety]\nmax_attitude_deg = -3.0\n");
    let msg = parse_err(&text).to_string();
    assert!(
        msg.starts_with(&format!("bad.toml:{}:", line_of(&text, "[safety]"))),
        "{msg}"
    );
    assert!(msg.contains("safety.max_attitude_deg"), "{msg}");
    let text = format!("{HELIX}\n[safety]\nfallback = \"pid\"\n");
    let msg = parse_err(&text).to_string();
    assert!(
        msg.contains(&format!("bad.toml:{}:", line_of(&text, "fallback"))),
        "{msg}"
    );
    let text = format!("{HELIX}\n[safety]\nmax_atitude_deg = 20.0\n");
    let msg = parse_err(&text).to_string();
    assert!(msg.contains("unknown field `max_atitude_deg`"), "{msg}");
}

#[test]
fn the_safety_defaults_apply_to_an_empty_section() {
    let s = Scenario::parse(&format!("{HELIX}\n[safety]\n"), "ok.toml").expect("loads");
    let config = scenario::RunConfig::from_scenario(&s);
    assert_eq!(
        config.safety,
        Some(scenario::safety::SafetySettings::default())
    );
    let s = Scenario::parse(HELIX, "ok.toml").expect("loads");
    assert_eq!(
        scenario::RunConfig::from_scenario(&s).safety,
        None,
        "no section, no net"
    );
}
