//! The estimator and controller node logic without processes: they pair samples by tick and
//! give what the in-process loop gives.

use controller::Kind;
use controller::node::ControllerNode;
use estimator::EstimatorNode;
use scenario::{RunConfig, Scenario, Setup};
use wire::{Command, Measurement, SampleHeader, Tick, Truth};

const TOKEN: u64 = 5;

fn setup() -> Setup {
    let (s, _) = Scenario::load("helix").expect("scenario");
    Setup::new(&RunConfig::from_scenario(&s)).expect("setup")
}

fn header(k: u64) -> SampleHeader {
    SampleHeader::new(k, k as f64 * 0.01, TOKEN)
}

#[test]
fn estimator_pairs_measurement_k_with_the_active_command_of_k_minus_1() {
    let s = setup();
    let mut node = EstimatorNode::new(s.filter(), TOKEN);
    let mut reference = s.filter();
    node.on_tick(&Tick::new(header(0), 1));
    let e0 = node
        .on_measurement(&Measurement::new(header(0), [1.0, 0.0, 0.0]))
        .expect("estimate 0");
    // Two controllers command tick 0; controller 1 is active.
    node.on_command(&Command::new(header(0), 2, [0.3; 4]));
    node.on_command(&Command::new(header(0), 1, [0.01, 0.02, 0.0, 0.0]));
    node.on_tick(&Tick::new(header(1), 1));
    let e1 = node
        .on_measurement(&Measurement::new(header(1), [1.1, 0.1, 0.0]))
        .expect("estimate 1");
    let y = |v: [f64; 3]| nalgebra::DVector::from_row_slice(&v);
    let u = |v: [f64; 4]| nalgebra::DVector::from_row_slice(&v);
    let r0 = reference.step(&y([1.0, 0.0, 0.0]), &u([0.0; 4]));
    let r1 = reference.step(&y([1.1, 0.1, 0.0]), &u([0.01, 0.02, 0.0, 0.0]));
    assert_eq!(e0.x_hat(), r0.x_hat.as_slice());
    assert_eq!(e1.x_hat(), r1.x_hat.as_slice());
    assert_eq!(node.counters().missing_command, 0);
    assert!(
        node.on_measurement(&Measurement::new(header(1), [0.0; 3]))
            .is_none(),
        "stale"
    );
    let mut foreign = Measurement::new(header(2), [0.0; 3]);
    foreign.header.run_token = 99;
    assert!(node.on_measurement(&foreign).is_none());
    assert_eq!(node.counters().rejected, 1);
}

#[test]
fn controller_waits_for_reference_and_measurement_of_the_same_tick() {
    let s = setup();
    let mut node = ControllerNode::new(s.controller(Kind::Lqi).expect("lqi"), 1, TOKEN);
    let mut reference = s.controller(Kind::Lqi).expect("lqi");
    let mut tick = Tick::new(header(0), 1);
    tick.reference_body_ftps = [5.0, 0.0, -1.0];
    node.on_tick(&tick);
    assert!(node.try_command().is_none(), "no truth yet");
    let x = [
        0.5, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ];
    let mut old = Truth::new(header(0), &x);
    old.header.tick = 7; // another tick's truth does not pair
    node.on_truth(&old);
    assert!(node.try_command().is_none());
    node.on_truth(&Truth::new(header(0), &x));
    let c = node.try_command().expect("command 0");
    assert!(node.try_command().is_none(), "one command per tick");
    let e = nalgebra::DVector::from_iterator(16, [5.0, 0.0, -1.0].into_iter().chain(x));
    let want = reference.step(&e);
    assert_eq!(c.u_rad.to_vec(), want.u_rad.as_slice().to_vec());
    assert_eq!((c.header.tick, c.controller_id), (0, 1));
}

/// A bumpless LQI shadowing a loop whose applied input is far from its own output (4 inputs,
/// 3 integrator states: the state cannot absorb it): its first active command is the applied
/// input exactly, and the offset decays with `TAKEOVER_DECAY_S` towards the design's own output.
#[test]
fn a_takeover_continues_the_applied_input_and_hands_over_to_the_design_in_a_few_tenths_of_a_second()
{
    let s = setup();
    let mut node =
        ControllerNode::new(s.controller(Kind::Lqi).expect("lqi"), 2, TOKEN).with_bumpless(true);
    let x = [
        4.0, -3.0, 1.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ];
    let applied = [0.5, -0.5, 0.4, -0.3];
    let step = |node: &mut ControllerNode, k: u64, active: u32| {
        let mut tick = Tick::new(header(k), active);
        tick.shadow_controller_id = 2;
        tick.reference_body_ftps = [10.0, 0.0, 0.0];
        node.on_tick(&tick);
        let mut t = Truth::new(header(k), &x);
        t.applied_u_rad = applied;
        node.on_truth(&t);
        node.try_command().expect("command")
    };
    let shadow = step(&mut node, 0, 1);
    let mismatch = (0..4)
        .map(|i| (shadow.u_rad[i] - applied[i]).abs())
        .fold(0.0, f64::max);
    assert!(
        mismatch > 0.05,
        "the state alone leaves a residual: {mismatch}"
    );
    let first = step(&mut node, 1, 2);
    for (u, want) in first.u_rad.iter().zip(applied) {
        assert!((u - want).abs() <= 1e-12, "{:?}", first.u_rad);
    }
    // From then on it flies (no more tracking); its state evolves, the offset decays as
    // exp(−t/τ): at 1 s (10 τ) it is below 5e-5 of the residual.
    let mut bare = s.controller(Kind::Lqi).expect("lqi");
    let e = nalgebra::DVector::from_iterator(16, [10.0, 0.0, 0.0].into_iter().chain(x));
    bare.initialize_bumpless(&nalgebra::DVector::from_row_slice(&applied), &e);
    let own_first = bare.step(&e);
    for k in 2..=101 {
        let c = step(&mut node, k, 2);
        let own = bare.step(&e);
        let w = (-((k - 1) as f64 * 0.01) / controller::node::TAKEOVER_DECAY_S).exp();
        for (i, u_last) in applied.iter().enumerate() {
            let offset = u_last - own_first.u_rad[i];
            let want = (own.u_rad[i] + offset * w).clamp(-bare.limit_rad(), bare.limit_rad());
            assert!(
                (c.u_rad[i] - want).abs() <= 1e-9 * (1.0 + want.abs()),
                "tick {k} input {i}"
            );
            if k == 101 {
                assert!((c.u_rad[i] - own.u_rad[i]).abs() <= 1e-4 * offset.abs().max(1e-3));
            }
        }
    }
}
