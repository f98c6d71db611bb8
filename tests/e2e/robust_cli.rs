//! `helirig margins` and `helirig robust` end to end: the real binary's JSON, a sharded sweep
//! merged against the unsharded one, the rig-flown sweep against the in-process one, and the
//! flags it refuses with exit code 2.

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
    let report = dir.join("report");
    let report_dir = report.to_str().expect("utf-8");
    let merged = json(&helirig(&[
        "robust", "merge", &files[1], &files[0], "--json", "--report", report_dir,
    ]));
    assert_eq!(merged, whole);
    // The merged report's directory: its figures, linked from report.md.
    let md = std::fs::read_to_string(report.join("report.md")).expect("report.md");
    for stem in ["margins", "nyquist-worst-loops", "sweep-spread"] {
        for ext in ["png", "svg"] {
            let file = format!("figures/{stem}.{ext}");
            let len = std::fs::metadata(report.join(&file)).map_or(0, |m| m.len());
            assert!(len > 10_000, "{file}: {len} bytes");
            assert!(md.contains(&format!("]({file})")), "{file} not linked");
        }
    }
    assert_eq!(whole["designs"].as_array().map(Vec::len), Some(5));
    assert!(["agree", "disagree"].contains(&whole["finding"]["verdict"].as_str().unwrap_or("")));
    let missing = helirig(&["robust", "merge", &files[0]]);
    assert_eq!(missing.status.code(), Some(2), "{}", text(&missing));
}

/// The raw per-sample results of `robust --samples 2 --duration 3` flown by `engine`: as the
/// one shard of one (`--shard 0/1`), which writes them without computing the report's margins.
fn raw_results(dir: &std::path::Path, engine: &str) -> serde_json::Value {
    let file = dir.join(format!("{engine}.json"));
    let f = file.to_str().expect("utf-8");
    let out = helirig(&[
        "robust",
        "--samples",
        "2",
        "--duration",
        "3",
        "--seed",
        "5",
        "--jobs",
        "1",
        "--engine",
        engine,
        "--shard",
        "0/1",
        "--results",
        f,
    ]);
    assert!(out.status.success(), "{}", text(&out));
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&file).expect("results file")).expect("JSON");
    assert_eq!(v["sweep"]["engine"], engine);
    v["results"].clone()
}

/// `--engine rig` flies each stable sample as four processes in lockstep, with the sample's
/// parameters in the run's configuration, where `inproc` flies the sample's plant in this
/// process. Lockstep runs the in-process loop's arithmetic in the same order (the engines give
/// the same records, as `rig_compare.rs` checks for `compare`'s flights), so the verdicts and the
/// flights' metrics must be the same bits, not merely close: a difference means the rig flew
/// another plant (an override lost on the way) or another loop.
#[test]
fn the_rig_flies_the_samples_as_the_inproc_engine_does() {
    let _machine = shared();
    let dir = scratch("robust_cli_rig");
    let rig = raw_results(&dir, "rig");
    let inproc = raw_results(&dir, "inproc");
    let (rig, inproc) = (
        rig.as_array().expect("results"),
        inproc.as_array().expect("results"),
    );
    assert_eq!(rig.len(), 2 * 5, "2 samples × 5 designs");
    assert_eq!(rig.len(), inproc.len());
    let mut flown = 0;
    for (r, i) in rig.iter().zip(inproc) {
        let what = format!("sample {}, {}", r["sample"], r["design"]);
        assert_eq!((&r["sample"], &r["design"]), (&i["sample"], &i["design"]));
        assert_eq!(r["stable"], i["stable"], "{what}: stability");
        assert_eq!(r["flight"], i["flight"], "{what}: the flights' metrics");
        if let Some(rms) = r["flight"]["position_rms_ft"].as_f64() {
            assert!(rms.is_finite() && rms > 0.0, "{what}: position RMS {rms}");
            assert_eq!(r["flight"]["diverged"], false, "{what}");
            flown += 1;
        }
    }
    assert!(flown > 0, "no stable sample was flown");
    // The two samples are different plants, and each engine flew each of them: the same
    // design's position error differs between the samples.
    let rms = |k: usize| rig[k]["flight"]["position_rms_ft"].as_f64();
    assert!(
        (0..5).any(|d| matches!((rms(d), rms(5 + d)), (Some(a), Some(b)) if a != b)),
        "every design flew the same position error on both samples: the overrides were not flown"
    );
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
