//! Model files (`plant::params::ModelParams::parse`), fuzzed from the shipped ones: edited
//! anywhere (values replaced by hostile ones, lines deleted, duplicated, swapped, garbage
//! inserted, the text cut) or any text at all, they parse or are refused without a panic, every
//! refusal naming the file and a line, and every accepted file assembles into a finite model;
//! any finite values round-trip; a value made NaN is refused naming its line and field.

use fuzzkit::fuzz;
use fuzzkit::toml_edits::{apply, edit, key_lines};
use plant::model::R50Model;
use plant::params::ModelParams;
use proptest::prelude::*;

const SHIPPED: [&str; 2] = [
    include_str!("../../../../models/r50-cruise.toml"),
    include_str!("../../../../models/r50-hover.toml"),
];
const PATH: &str = "fuzzed-model.toml";

/// The refusal names the file and a line within the text (or just past it).
fn names_file_and_line(message: &str, text: &str) -> bool {
    let lines = text.lines().count() + 1;
    message
        .strip_prefix(&format!("{PATH}:"))
        .and_then(|r| r.split(':').next())
        .and_then(|l| l.parse::<usize>().ok())
        .is_some_and(|l| (1..=lines).contains(&l))
}

/// An accepted model assembles without an error and every matrix entry is finite.
fn assembles(p: &ModelParams) -> Result<(), TestCaseError> {
    let m = R50Model::from_params(p).map_err(|e| TestCaseError::fail(format!("assembly: {e}")))?;
    let ss = &m.continuous;
    let finite = [ss.a(), ss.b(), ss.c()]
        .iter()
        .all(|x| x.iter().all(|v| v.is_finite()));
    prop_assert!(finite, "a non-finite matrix from an accepted file");
    Ok(())
}

#[test]
fn fuzz_model_file_edited_or_any_text() {
    let edited = (
        proptest::sample::select(SHIPPED.to_vec()),
        proptest::collection::vec(edit(), 1..5),
    )
        .prop_map(|(text, edits)| apply(text, &edits));
    let strategy = prop_oneof![4 => edited, 1 => "\\PC{0,200}"];
    fuzz(file!(), "model file", 1024, strategy, |text| {
        match ModelParams::parse(&text, PATH) {
            Ok(p) => assembles(&p)?,
            Err(e) => {
                let m = e.to_string();
                prop_assert!(names_file_and_line(&m, &text), "{}", m);
            }
        }
        Ok(())
    });
}

/// The shipped text with every number replaced by one of `values` (cycled); time constants and
/// gravity get its magnitude plus a margin, as they must be positive.
fn with_values(text: &str, values: &[f64]) -> (String, Vec<(String, f64)>) {
    let mut out: Vec<String> = text.lines().map(str::to_owned).collect();
    let mut set = Vec::new();
    for (i, k) in key_lines(text).iter().enumerate() {
        if k.value.parse::<f64>().is_err() {
            continue;
        }
        let v = values[i % values.len()];
        let v = if matches!(k.key.as_str(), "tau_f_s" | "tau_s_s" | "gravity_ftps2") {
            v.abs() + 0.01
        } else {
            v
        };
        out[k.line - 1] = format!("{} = {v:?}", k.key);
        let dotted = if k.table.0.is_empty() {
            k.key.clone()
        } else {
            format!("{}.{}", k.table.0, k.key)
        };
        set.push((dotted, v));
    }
    (out.join("\n"), set)
}

/// The value parsed for a dotted field (the fields the round trip checks).
fn value_of(p: &ModelParams, field: &str) -> Option<f64> {
    // Every parameter but gravity may carry a range: its nominal value is what was written.
    let v = |s: &toml::Spanned<plant::uncertain::Param>| Some(s.get_ref().value);
    match field {
        "gravity_ftps2" => Some(*p.gravity_ftps2.get_ref()),
        "trim.u0_ftps" => v(&p.trim.u0_ftps),
        "fuselage.xu" => v(&p.fuselage.xu),
        "fuselage.ma" => v(&p.fuselage.ma),
        "rotor.tau_f_s" => v(&p.rotor.tau_f_s),
        "rotor.blon" => v(&p.rotor.blon),
        "stabilizer_bar.tau_s_s" => v(&p.stabilizer_bar.tau_s_s),
        "heave.zcol" => v(&p.heave.zcol),
        "yaw.krfb" => v(&p.yaw.krfb),
        _ => None,
    }
}

#[test]
fn fuzz_model_file_values_round_trip() {
    let strategy = (
        proptest::sample::select(SHIPPED.to_vec()),
        proptest::collection::vec(-1e3f64..1e3, 1..40),
    );
    fuzz(
        file!(),
        "model file round trip",
        256,
        strategy,
        |(text, values)| {
            let (text, set) = with_values(text, &values);
            let p =
                ModelParams::parse(&text, PATH).map_err(|e| TestCaseError::fail(e.to_string()))?;
            let mut checked = 0;
            for (field, want) in &set {
                if let Some(got) = value_of(&p, field) {
                    prop_assert_eq!(got, *want, "{}", field);
                    checked += 1;
                }
            }
            prop_assert_eq!(checked, 9, "the checked fields are all in the file");
            assembles(&p)
        },
    );
}

#[test]
fn fuzz_model_file_with_a_nan_is_refused_by_line_and_field() {
    let strategy = (
        proptest::sample::select(SHIPPED.to_vec()),
        any::<proptest::sample::Index>(),
        prop_oneof![Just("nan"), Just("inf"), Just("-inf")],
    );
    fuzz(
        file!(),
        "model file, one value non-finite",
        256,
        strategy,
        |(text, at, bad)| {
            let keys = key_lines(text);
            let k = &keys[at.index(keys.len())];
            let mut lines: Vec<&str> = text.lines().collect();
            let edited = format!("{} = {bad}", k.key);
            lines[k.line - 1] = &edited;
            let text = lines.join("\n");
            let e = match ModelParams::parse(&text, PATH) {
                Ok(_) => return Err(TestCaseError::fail(format!("{} = {bad} accepted", k.key))),
                Err(e) => e.to_string(),
            };
            prop_assert!(e.starts_with(&format!("{PATH}:{}:", k.line)), "{}", e);
            prop_assert!(e.contains(&k.key), "{}", e);
            Ok(())
        },
    );
}

#[test]
fn fuzz_model_file_with_an_extreme_finite_value_is_refused_or_finite() {
    let extreme = prop_oneof![
        Just(1e-320),
        Just(5e-324),
        Just(1e308),
        Just(-1e308),
        Just(1e-300),
        Just(1e300),
        (-1e6f64..1e6),
    ];
    let strategy = (
        proptest::sample::select(SHIPPED.to_vec()),
        any::<proptest::sample::Index>(),
        extreme,
    );
    fuzz(
        file!(),
        "model file, one value extreme",
        256,
        strategy,
        |(text, at, v)| {
            let keys: Vec<_> = key_lines(text)
                .into_iter()
                .filter(|k| k.value.parse::<f64>().is_ok())
                .collect();
            let k = &keys[at.index(keys.len())];
            let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
            lines[k.line - 1] = format!("{} = {v:e}", k.key);
            let text = lines.join("\n");
            match ModelParams::parse(&text, PATH) {
                Ok(p) => assembles(&p)
                    .map_err(|e| TestCaseError::fail(format!("{} = {v:e}: {e}", k.key))),
                Err(e) => {
                    let e = e.to_string();
                    prop_assert!(e.starts_with(&format!("{PATH}:{}:", k.line)), "{}", e);
                    prop_assert!(e.contains(&k.key), "{}", e);
                    Ok(())
                }
            }
        },
    );
}

#[test]
fn a_derivative_of_1e308_is_refused_by_name() {
    // Found by the target above: Ab = 1e308 was finite, so accepted, and A held inf.
    let text = SHIPPED[0].replace("ab = -0.1892", "ab = 1e308");
    let e = ModelParams::parse(&text, PATH).expect_err("refused");
    let line = text
        .lines()
        .position(|l| l.starts_with("ab = "))
        .expect("present")
        + 1;
    let e = e.to_string();
    assert!(
        e.starts_with(&format!("{PATH}:{line}: field `rotor.ab`")),
        "{e}"
    );
    let text = SHIPPED[0].replace("tau_f_s = 0.04631", "tau_f_s = 1e-320");
    let e = ModelParams::parse(&text, PATH)
        .expect_err("refused")
        .to_string();
    assert!(
        e.contains("rotor.tau_f_s") && e.contains("shorter than"),
        "{e}"
    );
}
