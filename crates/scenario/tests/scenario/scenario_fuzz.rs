//! Scenario files (`scenario::Scenario::parse`), fuzzed from the shipped ones and the seeds in
//! `corpus/`: edited anywhere or any text at all, they parse or are refused without a panic,
//! every refusal naming the file and a line; whatever parses keeps the checks' promises and
//! its run configuration crosses to the nodes as JSON unchanged; valid values round-trip; a
//! value made NaN is refused naming its line and field.

use fuzzkit::fuzz;
use fuzzkit::toml_edits::{KeyLine, apply, edit, key_lines};
use proptest::prelude::*;
use scenario::{RunConfig, Scenario};

const PATH: &str = "fuzzed-scenario.toml";

/// The shipped scenarios and the committed seeds.
fn seeds() -> Vec<String> {
    let mut out: Vec<String> = scenario::file::SHIPPED
        .iter()
        .map(|(_, t)| (*t).to_owned())
        .collect();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenario/corpus");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("the corpus directory")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    out.extend(
        files
            .iter()
            .map(|p| std::fs::read_to_string(p).expect("a seed")),
    );
    out
}

#[test]
fn every_seed_parses() {
    let seeds = seeds();
    assert!(
        seeds.len() >= 4,
        "shipped and corpus seeds: {}",
        seeds.len()
    );
    for text in &seeds {
        let s = Scenario::parse(text, PATH);
        assert!(s.is_ok(), "{:?}", s.err().map(|e| e.to_string()));
    }
}

/// The refusal names the file and a line within the text (or just past it).
fn names_file_and_line(message: &str, text: &str) -> bool {
    let lines = text.lines().count() + 1;
    message
        .strip_prefix(&format!("{PATH}:"))
        .and_then(|r| r.split(':').next())
        .and_then(|l| l.parse::<usize>().ok())
        .is_some_and(|l| (1..=lines).contains(&l))
}

/// What an accepted scenario promises: a positive duration of at most `MAX_TICKS` ticks of a
/// sample time in (0, 1] s, finite non-negative noise, and a run configuration that the nodes
/// read back from its JSON as it was.
fn keeps_its_promises(s: &Scenario) -> Result<(), TestCaseError> {
    let (d, ts) = (s.duration_s(), s.ts_s());
    prop_assert!(d.is_finite() && d > 0.0, "duration {}", d);
    prop_assert!(ts > 0.0 && ts <= 1.0, "ts {}", ts);
    prop_assert!(s.ticks() <= scenario::file::MAX_TICKS);
    let n = &s.noise;
    let sigmas = n.measurement_sigma_ftps.iter().chain([&n.process_sigma]);
    prop_assert!(sigmas.into_iter().all(|v| v.is_finite() && *v >= 0.0));
    let config = RunConfig::from_scenario(s);
    let json = serde_json::to_string(&config).map_err(|e| TestCaseError::fail(e.to_string()))?;
    let back: Result<RunConfig, _> = serde_json::from_str(&json);
    prop_assert!(
        back.is_ok(),
        "the nodes cannot read it: {:?}\n{}",
        back.err(),
        json
    );
    prop_assert_eq!(back.ok(), Some(config), "changed through JSON");
    Ok(())
}

#[test]
fn fuzz_scenario_file_edited_or_any_text() {
    let edited = (
        proptest::sample::select(seeds()),
        proptest::collection::vec(edit(), 1..5),
    )
        .prop_map(|(text, edits)| apply(&text, &edits));
    let strategy = prop_oneof![4 => edited, 1 => "\\PC{0,200}"];
    fuzz(file!(), "scenario file", 1024, strategy, |text| {
        match Scenario::parse(&text, PATH) {
            Ok(s) => keeps_its_promises(&s)?,
            Err(e) => {
                let m = e.to_string();
                prop_assert!(names_file_and_line(&m, &text), "{}", m);
            }
        }
        Ok(())
    });
}

/// `text` with line `k` set to `key = value`.
fn with_line(text: &str, k: &KeyLine, value: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    lines[k.line - 1] = format!("{} = {value}", k.key);
    lines.join("\n")
}

#[test]
fn fuzz_scenario_file_with_a_nan_is_refused_by_line_and_field() {
    let keyed: Vec<(String, KeyLine)> = seeds()
        .into_iter()
        .flat_map(|t| key_lines(&t).into_iter().map(move |k| (t.clone(), k)))
        // A value spread over several lines (`steps = [` …) is not one line to replace.
        .filter(|(_, k)| !k.value.starts_with('[') || k.value.ends_with(']'))
        .collect();
    let strategy = (
        proptest::sample::select(keyed),
        prop_oneof![Just("nan"), Just("inf"), Just("-inf")],
        any::<bool>(),
    );
    fuzz(
        file!(),
        "scenario file, one value non-finite",
        512,
        strategy,
        |((text, k), bad, first)| {
            // An array gets the bad value as its first element, else the whole value is replaced.
            let value = match k.value.strip_prefix('[') {
                Some(rest) if first && !rest.trim_start().starts_with(['[', '{', '"']) => {
                    let tail = rest.split_once(',').map_or("]", |(_, t)| t);
                    let sep = if tail == "]" { "" } else { "," };
                    format!("[{bad}{sep}{tail}")
                }
                _ => bad.to_owned(),
            };
            let text = with_line(&text, &k, &value);
            let e = match Scenario::parse(&text, PATH) {
                Ok(_) => return Err(TestCaseError::fail(format!("{} = {value} accepted", k.key))),
                Err(e) => e.to_string(),
            };
            let at_key = e.starts_with(&format!("{PATH}:{}:", k.line)) && e.contains(&k.key);
            // The checks of a plain table (`[noise]`) name the table at its header line.
            let (table, header) = &k.table;
            let at_table = !table.is_empty()
                && e.starts_with(&format!("{PATH}:{header}:"))
                && e.contains(&format!("field `{table}"));
            prop_assert!(
                at_key || at_table,
                "{} = {} ({}): {}",
                k.key,
                value,
                table,
                e
            );
            Ok(())
        },
    );
}

/// A helix scenario of random valid values, and the values.
fn helix() -> impl Strategy<Value = (String, (f64, u64, f64, f64, f64, f64))> {
    let kind = proptest::sample::select(vec!["lqi", "lqgi", "h2", "hinf", "mixed"]);
    (
        (0.01f64..1e4, any::<u64>(), 0.001f64..=1.0),
        (0.0f64..50.0, 0.1f64..1e3, -10.0f64..10.0),
        (kind, "[a-z0-9_-]{1,20}", "[ -~&&[^\"\\\\]]{0,60}"),
    )
        .prop_map(
            |((d, seed, ts), (v, period, climb), (kind, name, description))| {
                let text = format!(
                    "name = \"{name}\"\ndescription = \"{description}\"\nduration_s = {d:?}\n\
                 seed = {seed}\nts_s = {ts:?}\n[controller]\nkind = \"{kind}\"\n\
                 [reference]\nkind = \"helix\"\nspeed_ftps = {v:?}\nperiod_s = {period:?}\n\
                 climb_ftps = {climb:?}\n"
                );
                (text, (d, seed, ts, v, period, climb))
            },
        )
}

#[test]
fn fuzz_scenario_file_values_round_trip() {
    fuzz(
        file!(),
        "scenario file round trip",
        512,
        helix(),
        |(text, want)| {
            let (d, seed, ts, v, period, climb) = want;
            prop_assume!(d / ts <= scenario::file::MAX_TICKS as f64);
            let s = Scenario::parse(&text, PATH).map_err(|e| TestCaseError::fail(e.to_string()))?;
            prop_assert_eq!((s.duration_s(), s.seed, s.ts_s()), (d, seed, ts));
            let helix = match s.reference() {
                scenario::trajectory::Reference::Helix {
                    speed_ftps,
                    period_s,
                    climb_ftps,
                    ..
                } => (*speed_ftps, *period_s, *climb_ftps),
                other => return Err(TestCaseError::fail(format!("{other:?}"))),
            };
            prop_assert_eq!(helix, (v, period, climb));
            keeps_its_promises(&s)
        },
    );
}

#[test]
fn a_nan_weight_design_sigma_or_lead_is_refused_by_name() {
    // Found by the target above: each was accepted, and reached the nodes' configuration as
    // JSON `null` (or, for an optional sigma, as "not set").
    let helix = scenario::file::SHIPPED[0].1;
    for (from, to, field) in [
        (
            "qy = [0.1, 0.1, 0.1]",
            "qy = [nan, 0.1, 0.1]",
            "weights.lqi.qy",
        ),
        (
            "r = [2.0, 2.0, 35.0, 1.0]",
            "r = [2.0, inf, 35.0, 1.0]",
            "weights.lqi.r",
        ),
        (
            "process_entry = \"inputs\"",
            "process_entry = \"inputs\"\ndesign_process_sigma = nan",
            "noise",
        ),
        (
            "acceleration_lead_s = 0.8",
            "acceleration_lead_s = nan",
            "guidance.acceleration_lead_s",
        ),
    ] {
        assert!(helix.contains(from), "{from}");
        let text = helix.replace(from, to);
        let e = Scenario::parse(&text, PATH).expect_err(to).to_string();
        assert!(e.contains(&format!("field `{field}`")), "{to}: {e}");
    }
}

#[test]
fn a_mistyped_value_in_a_tagged_table_names_the_table() {
    // Found by the first target: inside `[reference]` (an internally tagged enum) the parser
    // points at the table's header, not the value, and its message named no field at all.
    let helix = scenario::file::SHIPPED[0].1;
    let from = "speed_ftps = 5.0";
    assert!(helix.contains(from), "{from}");
    let text = helix.replace(from, "speed_ftps = \"fast\"");
    let e = Scenario::parse(&text, PATH)
        .expect_err("a string speed")
        .to_string();
    let header = text
        .lines()
        .position(|l| l.trim() == "[reference]")
        .map(|i| i + 1)
        .expect("a [reference] header");
    assert!(
        e.starts_with(&format!("{PATH}:{header}:")) && e.contains("field `reference`"),
        "{e}"
    );
}
