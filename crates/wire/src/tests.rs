//! Unit tests: fixed layouts, names, run isolation, version check, in-process round trips.
#![allow(clippy::unwrap_used, clippy::panic)]

use core::time::Duration;

use iceoryx2::port::update_connections::UpdateConnections;

use crate::ports::{self, NODE_SUBSCRIBER_BUFFER};
use crate::*;

/// A run unique to this test process and test name; its domain is closed when the test ends
/// (declared before the test's nodes, it is dropped after them).
struct TestRun(RunDomain);

impl core::ops::Deref for TestRun {
    type Target = RunDomain;
    fn deref(&self) -> &RunDomain {
        &self.0
    }
}

impl Drop for TestRun {
    fn drop(&mut self) {
        // A test that failed may still hold a node here; its domain then stays (the census
        // refuses), which is what a human debugging it wants.
        let _ = self.0.close_domain();
    }
}

fn test_run(name: &str) -> TestRun {
    TestRun(RunDomain::new(
        RunId::new(&format!("t{}-{name}", std::process::id())).unwrap(),
    ))
}

fn header(tick: u64) -> SampleHeader {
    SampleHeader::new(tick, tick as f64 * 0.01, 42)
}

#[test]
fn sizes_and_alignment_are_fixed() {
    use core::mem::{align_of, size_of};
    assert_eq!(size_of::<SampleHeader>(), 32);
    assert_eq!(size_of::<Tick>(), TICK_SIZE);
    assert_eq!(TICK_SIZE, 312);
    assert_eq!(size_of::<Measurement>(), 64);
    assert_eq!(size_of::<Truth>(), 304);
    assert_eq!(size_of::<Estimate>(), 328);
    assert_eq!(size_of::<Command>(), 112);
    assert_eq!(size_of::<Control>(), 48);
    assert_eq!(size_of::<SwapRequest>(), 272);
    assert_eq!(size_of::<SwapResponse>(), 144);
    assert_eq!(align_of::<Estimate>(), 8);
    assert_eq!((MAX_STATES, N_INPUTS, N_OUTPUTS), (16, 4, 3));
}

#[test]
fn service_names_unique_within_and_across_runs() {
    let a = ServiceNames::new(&RunId::new("abc").unwrap());
    let b = ServiceNames::new(&RunId::new("abd").unwrap());
    let (na, nb) = (a.all(), b.all());
    let set_a: std::collections::HashSet<_> = na.iter().collect();
    assert_eq!(set_a.len(), na.len(), "duplicate name in {na:?}");
    assert!(nb.iter().all(|n| !set_a.contains(n)));
    assert_eq!(a.topic(Topic::Command), "helirig/abc/command");
    assert_eq!(a.wake(Role::Plant), "helirig/abc/wake/plant");
    assert_eq!(a.swap(), "helirig/abc/swap");
    for t in Topic::ALL {
        assert_eq!(Topic::from_event_id(t.event_id()), Some(t));
    }
}

#[test]
fn run_config_round_trips_through_cli_arg() {
    let run = RunDomain::generate();
    let parsed: RunDomain = run.to_arg().parse().unwrap();
    assert_eq!(parsed, run);
    assert_ne!(RunDomain::generate().prefix(), "");
    assert!(RunId::new("Bad Id").is_err());
    assert!(RunId::new("").is_err());
    assert!(RunId::new(&"x".repeat(33)).is_err());
    let cfg = run.iceoryx2_config().unwrap();
    assert_eq!(cfg.global.prefix.to_string(), run.prefix());
}

#[test]
fn fixed_strings_and_finiteness() {
    let r = SwapRequest::new("hinf");
    assert_eq!(r.kind(), "hinf");
    let long = "é".repeat(60); // 120 bytes, truncated at a char boundary
    let resp = SwapResponse::new(false, 0, "lqi", "hinf", &long);
    assert_eq!(resp.reason().len(), 96);
    assert!(!resp.is_ok());
    let mut c = Command::new(header(1), 7, [0.1, 0.2, 0.3, 0.4]);
    assert!(c.is_finite());
    c.u_rad[2] = f64::NAN;
    assert!(!c.is_finite());
    let mut t = Tick::new(header(1), 1);
    t.process_noise_len = 17;
    assert!(!t.is_finite());
    let e = Estimate::new(header(2), &[1.0; 13], &[2.0; 13]);
    assert_eq!(e.x_hat().len(), 13);
    assert!(e.is_finite());
}

#[test]
fn version_mismatch_is_rejected_with_named_error() {
    let run = test_run("version");
    let names = ServiceNames::new(&run.run_id);
    let creator = ports::create_node(&run, "creator").unwrap();
    let opener = ports::create_node(&run, "opener").unwrap();
    let _svc = ports::open_pubsub_versioned::<Command>(&creator, &names, 3).unwrap();
    let err = ports::open_pubsub_versioned::<Command>(&opener, &names, 4).unwrap_err();
    assert_eq!(
        err,
        WireError::VersionMismatch {
            service: names.topic(Topic::Command),
            found: "3".into(),
            expected: 4,
        }
    );
    assert_eq!(
        err.to_string(),
        format!(
            "service helirig/{}/command: wire version 3, expected 4",
            run.run_id
        )
    );
    // the same version opens fine
    assert!(ports::open_pubsub_versioned::<Command>(&opener, &names, 3).is_ok());
}

#[test]
fn runs_are_isolated() {
    let run_a = test_run("iso-a");
    let run_b = test_run("iso-b");
    // same service *names* in both domains: only the prefix differs
    let names = ServiceNames::new(&RunId::new("shared").unwrap());
    let a = ports::create_node(&run_a, "a").unwrap();
    let b = ports::create_node(&run_b, "b").unwrap();
    let _va = ports::open_pubsub_versioned::<Tick>(&a, &names, 1).unwrap();
    // a different version in run b is fine: it never sees run a's service
    let _vb = ports::open_pubsub_versioned::<Tick>(&b, &names, 2).unwrap();
    assert_eq!(
        run_a.list_services().unwrap(),
        vec![names.topic(Topic::Tick)]
    );
    assert_eq!(run_b.node_census().unwrap().alive, 1);
}

#[test]
fn pubsub_and_wake_event_round_trip_in_process() {
    let run = test_run("roundtrip");
    let names = ServiceNames::new(&run.run_id);
    {
        let ctrl = ports::create_node(&run, "controller").unwrap();
        let plant = ports::create_node(&run, "plant").unwrap();

        let cmd_tx = ports::open_pubsub::<Command>(&ctrl, &names).unwrap();
        let cmd_rx = ports::open_pubsub::<Command>(&plant, &names).unwrap();
        let publisher = ports::publisher(&cmd_tx).unwrap();
        let subscriber = ports::subscriber(&cmd_rx, NODE_SUBSCRIBER_BUFFER).unwrap();
        let wake_tx = ports::open_wake_event(&ctrl, &names, Role::Plant).unwrap();
        let wake_rx = ports::open_wake_event(&plant, &names, Role::Plant).unwrap();
        let notifier = ports::notifier(&wake_tx).unwrap();
        let listener = ports::listener(&wake_rx).unwrap();

        for k in 1..=3u64 {
            let mut c = Command::new(header(k), 7, [0.01 * k as f64, 0.0, -0.02, 0.5]);
            c.internal_state_norm = 1.5;
            assert_eq!(ports::send(&publisher, c).unwrap(), 1);
            ports::notify(&notifier, Topic::Command).unwrap();

            let mut woke_for = Vec::new();
            listener
                .timed_wait(|ev| woke_for.push(ev.id), Duration::from_secs(1))
                .unwrap();
            assert_eq!(woke_for, vec![Topic::Command.event_id()]);
            let got = ports::receive_latest(&subscriber).unwrap().unwrap();
            assert_eq!(got, c);
            assert!(got.is_finite());
        }

        // history 1: a late subscriber gets the last command
        // (the publisher delivers history when it updates its connections: on its next
        // send or an explicit update_connections())
        let late = ports::subscriber(&cmd_rx, NODE_SUBSCRIBER_BUFFER).unwrap();
        assert!(ports::receive_latest(&late).unwrap().is_none());
        publisher.update_connections().unwrap();
        let last = ports::receive_latest(&late).unwrap().unwrap();
        assert_eq!(last.header.tick, 3);
    }
    // everything dropped: no node and no service of the run remains
    assert_eq!(run.node_census().unwrap(), NodeCensus::default());
    assert!(run.list_services().unwrap().is_empty());
    assert_eq!(run.cleanup_dead_nodes().unwrap(), 0);
}

#[test]
fn swap_request_response_round_trip_in_process() {
    let run = test_run("swap");
    let names = ServiceNames::new(&run.run_id);
    let sup = ports::create_node(&run, "supervisor").unwrap();
    let cli = ports::create_node(&run, "swap-cli").unwrap();
    let server = ports::open_swap(&sup, &names)
        .unwrap()
        .server_builder()
        .create()
        .unwrap();
    let client = ports::open_swap(&cli, &names)
        .unwrap()
        .client_builder()
        .create()
        .unwrap();

    let pending = client.send_copy(SwapRequest::new("hinf")).unwrap();
    let request = server.receive().unwrap().unwrap();
    assert_eq!(request.kind(), "hinf");
    request
        .send_copy(SwapResponse::new(true, 1234, "lqi", "hinf", "ok"))
        .unwrap();
    let response = pending.receive().unwrap().unwrap();
    assert!(response.is_ok());
    assert_eq!(response.tick, 1234);
    assert_eq!(response.reason(), "ok");
}
