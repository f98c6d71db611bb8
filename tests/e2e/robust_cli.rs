//! `helirig margins` and `helirig robust` end to end: the real binary's JSON, a sharded sweep
//! merged against the unsharded one, and the flags it refuses with exit code 2.

use crate::common::{helirig, scratch, shared, text};

fn json(out: &std::process::Output) -> serde_json::Value {
    assert!(out.status.success(), "{}", text(out));
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

#[test]
fn margins_json_has_every_loop_of_one_design() {
    let _machine = shared();
    let v = json(&helirig(&["margins", "--controller", "hinf", "--json"]));
    let d = &v[0];
    assert_eq!(d["design"], "hinf");
    assert_eq!(d["input"]["loops"].as_array().map(Vec::len), Some(4));
    assert_eq!(d["output"]["loops"].as_array().map(Vec::len), Some(3));
    let sim = d["input"]["simultaneous"]["disk"]["alpha"]
        .as_f64()
        .expect("α");
    for l in d["input"]["loops"].as_array().expect("loops") {
        assert!(sim <= l["disk"]["alpha"].as_f64().expect("loop α") + 1e-12);
    }
    let table = helirig(&["margins", "--controller", "all"]);
    assert!(table.status.success(), "{}", text(&table));
    let t = String::from_utf8_lossy(&table.stdout);
    for name in ["lqi", "lqgi", "h2", "hinf", "mixed", "simultaneous"] {
        assert!(t.contains(name), "{name} missing from\n{t}");
    }
}

#[test]
fn a_sharded_sweep_merges_into_the_unsharded_report() {
    let _machine = shared();
    let dir = scratch("robust_cli");
    let common = [
        "robust",
        "--samples",
        "4",
        "--duration",
        "2",
        "--seed",
        "3",
        "--jobs",
        "2",
    ];
    let whole = json(&helirig(&[&common[..], &["--json"]].concat()));
    let mut files = Vec::new();
    for i in 0..2 {
        let file = dir.join(format!("s{i}.json"));
        let f = file.to_str().expect("utf-8").to_owned();
        let shard = format!("{i}/2");
        let out = helirig(&[&common[..], &["--shard", &shard, "--results", &f]].concat());
        assert!(out.status.success(), "{}", text(&out));
        files.push(f);
    }
    let merged = json(&helirig(&[
        "robust", "merge", &files[1], &files[0], "--json",
    ]));
    assert_eq!(merged, whole);
    assert_eq!(whole["designs"].as_array().map(Vec::len), Some(5));
    assert!(["agree", "disagree"].contains(&whole["finding"]["verdict"].as_str().unwrap_or("")));
    let missing = helirig(&["robust", "merge", &files[0]]);
    assert_eq!(missing.status.code(), Some(2), "{}", text(&missing));
}

#[test]
fn bad_flags_exit_with_two() {
    let _machine = shared();
    for args in [
        &["robust", "--samples", "0"][..],
        &["robust", "--shard", "2/2"],
        &["robust", "--shard", "x"],
        &["robust", "--engine", "cloud"],
        &["margins", "--controller", "pid"],
        &["margins", "--skew", "2"],
    ] {
        let out = helirig(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", text(&out));
    }
}
