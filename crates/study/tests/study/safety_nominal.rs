//! No false alarm: the safety net's default limits never trip on today's nominal flights — the
//! five designs on the paper's steps, the helix as body-frame references and the helix as a
//! world-frame target, eight seeds each, in the in-process loop the rig reproduces record for
//! record. The worst reading of each limit is printed (the margins `docs/swaps-and-faults.md`
//! quotes) and checked to be a real reading, not an unwatched zero.

use scenario::{RunConfig, Scenario};
use study::compare::{self, Campaign, Engine, safety, shard::Shard};

fn shipped(name: &str) -> RunConfig {
    let (s, _) = Scenario::load(name).expect("shipped scenario");
    RunConfig::from_scenario(&s)
}

#[test]
fn the_default_limits_raise_no_alarm_on_five_designs_three_stages_and_eight_seeds() {
    let steps = shipped("steps");
    let campaign = Campaign {
        first_seed: steps.seed,
        steps,
        helix: shipped("helix"),
        seeds: 8,
        engine: Engine::Inproc,
        turbulence: Vec::new(),
        turbulence_altitude_ft: compare::DEFAULT_TURBULENCE_ALTITUDE_FT,
    };
    let jobs = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    let exe = std::path::Path::new("unused-by-the-in-process-engine");
    let flown = compare::engine::fly(&campaign, Shard::WHOLE, jobs, exe, &|_| false, &|_, _| {})
        .expect("the campaign flies");
    let results: Vec<_> = flown.into_iter().map(|f| f.result).collect();
    let report = compare::report::Report::new(&campaign, &results);
    let (header, rows) = safety::table(&report).expect("checked runs");
    eprintln!("{}", header.join(" | "));
    for row in &rows {
        eprintln!("{}", row.join(" | "));
    }
    let stages = safety::rows(&report);
    assert_eq!(stages.len(), 3, "steps, helix body, helix world");
    for s in &stages {
        assert_eq!(s.runs, 5 * 8, "{:?}: every design and seed", s.stage);
        let tripped: Vec<_> = report
            .runs
            .iter()
            .filter(|r| r.stage == s.stage)
            .filter_map(|r| Some((r.controller, r.seed, r.safety.as_ref()?.trip?)))
            .collect();
        assert!(
            tripped.is_empty(),
            "{:?}: false alarms {tripped:?}",
            s.stage
        );
        // The readings are real: every flight tilts, tracks with some error and has
        // innovations whose mean NIS is near its χ²(3) mean of 3.
        let w = &s.worst;
        assert!(
            w.attitude_deg > 0.5 && w.velocity_error_ftps > 0.1,
            "{:?}: {w:?}",
            s.stage
        );
        assert!(
            w.mean_nis > 2.0 && w.mean_nis < 12.0,
            "{:?}: {w:?}",
            s.stage
        );
    }
    let world = stages
        .iter()
        .find(|s| s.stage == study::findings::Stage::HelixWorld);
    assert!(
        world.is_some_and(|s| s.worst.position_error_ft > 1.0),
        "the position limit is read"
    );
}
