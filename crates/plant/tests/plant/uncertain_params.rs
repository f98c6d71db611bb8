//! Model files whose parameters carry ranges: the forms parse, the ranges are listed by
//! section, bad ranges are refused naming file, line and field, and a perturbed copy
//! (`with_values`) assembles the model with the new values.

use plant::params::Section;
use plant::source::SHIPPED;
use plant::{ModelFileError, ModelParams, R50Model};
use std::collections::BTreeMap;

fn cruise_text() -> &'static str {
    SHIPPED
        .iter()
        .find(|(n, _)| *n == "r50-cruise")
        .map(|(_, t)| *t)
        .expect("shipped cruise model")
}

/// The shipped cruise file with one line replaced.
fn edited(from: &str, to: &str) -> String {
    let text = cruise_text();
    assert!(text.contains(from), "the shipped file has {from:?}");
    text.replacen(from, to, 1)
}

#[test]
fn the_shipped_files_list_every_parameter_without_a_range() {
    let p = ModelParams::parse(cruise_text(), "cruise").expect("parses");
    let entries = p.parameters();
    // trim 3, fuselage 10, rotor 9, stabilizer bar 3, heave 2, yaw 5.
    assert_eq!(entries.len(), 32);
    assert!(entries.iter().all(|e| e.param.spread.is_none()));
    let xu = entries
        .iter()
        .find(|e| e.dotted() == "fuselage.xu")
        .expect("xu");
    assert_eq!((xu.section, xu.param.value), (Section::Fuselage, -0.05046));
    assert_eq!(xu.param.interval(), [-0.05046, -0.05046]);
}

#[test]
fn ranges_in_every_form_are_read() {
    let text = edited("xu = -0.05046", "xu = { value = -0.05046, relative = 0.2 }")
        .replacen(
            "ab = -0.1892",
            "ab = { value = -0.1892, absolute = 0.05 }",
            1,
        )
        .replacen(
            "zw = -0.6141",
            "zw = { value = -0.6141, range = [-0.8, -0.5] }",
            1,
        );
    let p = ModelParams::parse(&text, "ranges.toml").expect("parses");
    let get = |name: &str| {
        p.parameters()
            .into_iter()
            .find(|e| e.dotted() == name)
            .expect(name)
    };
    let [lo, hi] = get("fuselage.xu").param.interval();
    assert!((lo - -0.05046 * 1.2).abs() < 1e-15 && (hi - -0.05046 * 0.8).abs() < 1e-15);
    let [lo, hi] = get("rotor.ab").param.interval();
    assert!((lo - -0.2392).abs() < 1e-15 && (hi - -0.1392).abs() < 1e-15);
    assert_eq!(get("heave.zw").param.interval(), [-0.8, -0.5]);
    // The nominal model is the file's values whatever the ranges.
    let nominal =
        R50Model::from_params(&ModelParams::parse(cruise_text(), "c").expect("c")).expect("model");
    let ranged = R50Model::from_params(&p).expect("model");
    assert_eq!(nominal.continuous.a(), ranged.continuous.a());
}

fn refused(text: &str) -> (usize, String, String) {
    match ModelParams::parse(text, "bad.toml") {
        Err(ModelFileError::Invalid {
            path,
            line,
            field,
            message,
        }) => {
            assert_eq!(path, "bad.toml");
            (line, field, message)
        }
        other => unreachable!("expected an invalid field, got {other:?}"),
    }
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).expect("line") + 1
}

#[test]
fn bad_ranges_name_the_file_line_and_field() {
    let text = edited(
        "tau_f_s = 0.04631",
        "tau_f_s = { value = 0.04631, relative = 1.5 }",
    );
    let (line, field, message) = refused(&text);
    assert_eq!(
        (line, field.as_str()),
        (line_of(&text, "tau_f_s"), "rotor.tau_f_s")
    );
    assert!(
        message.contains("positive over its whole range"),
        "{message}"
    );
    let text = edited(
        "lb = 166.1",
        "lb = { value = 166.1, range = [170.0, 180.0] }",
    );
    let (line, field, message) = refused(&text);
    assert_eq!(
        (line, field.as_str()),
        (line_of(&text, "lb = "), "fuselage.lb")
    );
    assert!(message.contains("must hold the value 166.1"), "{message}");
    let text = edited("nr = -4.129", "nr = { value = -4.129, relative = -0.1 }");
    let (_, field, message) = refused(&text);
    assert_eq!(field, "yaw.nr");
    assert!(message.contains("≥ 0"), "{message}");
}

#[test]
fn malformed_tables_are_parse_errors_on_their_line() {
    let text = edited(
        "ma = 82.57",
        "ma = { value = 82.57, relative = 0.1, range = [80.0, 90.0] }",
    );
    let e = ModelParams::parse(&text, "bad.toml");
    let Err(ModelFileError::Parse { line, message, .. }) = e else {
        unreachable!("expected a parse error, got {e:?}");
    };
    assert_eq!(line, line_of(&text, "ma = "));
    assert!(message.contains("only one of"), "{message}");
}

#[test]
fn with_values_perturbs_only_the_named_parameters() {
    let p = ModelParams::parse(cruise_text(), "cruise").expect("parses");
    let values = BTreeMap::from([
        ("fuselage.xu".to_owned(), -0.06),
        ("rotor.tau_f_s".to_owned(), 0.05),
    ]);
    let q = p.with_values(&values).expect("known parameters");
    let (a0, a1) = (
        R50Model::from_params(&p).expect("model"),
        R50Model::from_params(&q).expect("model"),
    );
    let (a0, a1) = (a0.continuous.a(), a1.continuous.a());
    assert_eq!(a1[(0, 0)], -0.06);
    assert_eq!(a1[(8, 8)], -1.0 / 0.05);
    let changed = (0..13 * 13)
        .filter(|&i| a0[(i / 13, i % 13)] != a1[(i / 13, i % 13)])
        .count();
    // xu, and the four τf entries of row a (−1/τf, Ab/τf, Ac/τf) and of row b (−1/τf, Ba/τf, Bd/τf).
    assert_eq!(changed, 7);
    for bad in ["fuselage.nope", "xu", "hover_coupling.nv", "rotor.tau_f_s"] {
        let v = if bad == "rotor.tau_f_s" { -1.0 } else { 0.1 };
        let e = p.with_values(&BTreeMap::from([(bad.to_owned(), v)]));
        assert!(e.is_err(), "{bad}");
    }
}
