//! An external controller for helirig that uses only the `wire` crate: it reads a design from
//! `helirig design --controller lqi --json` output and runs its runtime form
//! (x_c ← A_c x_c + B_c e, u = sat(C_c x_c + D_c e), e = [r; x]) on the true state.
//!
//! Build: `cargo build --release --example lqi_controller`. Use it from a scenario:
//! ```toml
//! [controller]
//! command = ["target/release/examples/lqi_controller", "--gains", "lqi.json"]
//! ```
//! The supervisor appends `--run ID --id N` and sets the run token in `HELIRIG_RUN_TOKEN`. See README, "Writing your own controller".

use std::process::ExitCode;
use std::time::Duration;
use wire::ports::{
    NODE_SUBSCRIBER_BUFFER, SamplePublisher, SampleSubscriber, WakeNotifier, notify, receive_next,
    send,
};
use wire::{
    Command, Control, ControlKind, Endpoint, N_INPUTS, NodeTask, Pass, Role, RunDomain,
    SampleHeader, Tick, Topic, Truth, WireError,
};

/// The plant's input limit, rad (±30°).
const LIMIT_RAD: f64 = std::f64::consts::PI / 6.0;

type Matrix = Vec<Vec<f64>>;

struct Args {
    gains: String,
    run: String,
    token: u64,
    id: u32,
}

fn parse_args() -> Result<Args, String> {
    let mut it = std::env::args().skip(1);
    let (mut gains, mut run, mut id) = (None, None, None);
    while let Some(a) = it.next() {
        let mut value = || it.next().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--gains" => gains = Some(value()?),
            "--run" => run = Some(value()?),
            "--id" => id = Some(value()?.parse::<u32>().map_err(|e| e.to_string())?),
            other => return Err(format!("unknown argument {other}")),
        }
    }
    Ok(Args {
        gains: gains.ok_or("--gains FILE is required")?,
        run: run.ok_or("--run is required")?,
        // The token comes in the environment, never on the command line (others can read that).
        token: wire::token_from_env().map_err(|e| e.to_string())?,
        id: id.ok_or("--id is required")?,
    })
}

fn matrix(v: &serde_json::Value, name: &str) -> Result<Matrix, String> {
    v["controller"][name]
        .as_array()
        .ok_or(format!("controller.{name} missing"))?
        .iter()
        .map(|row| {
            row.as_array()
                .ok_or(format!("controller.{name}: not a matrix"))?
                .iter()
                .map(|x| x.as_f64().ok_or(format!("controller.{name}: not a number")))
                .collect()
        })
        .collect()
}

fn mul(m: &Matrix, v: &[f64]) -> Vec<f64> {
    m.iter()
        .map(|row| row.iter().zip(v).map(|(a, b)| a * b).sum())
        .collect()
}

struct Law {
    ac: Matrix,
    bc: Matrix,
    cc: Matrix,
    dc: Matrix,
    x: Vec<f64>,
}

impl Law {
    /// One step: returns u (limited) and the demand before the limit.
    fn step(&mut self, e: &[f64]) -> ([f64; N_INPUTS], [f64; N_INPUTS]) {
        let (cx, de) = (mul(&self.cc, &self.x), mul(&self.dc, e));
        let mut u = [0.0; N_INPUTS];
        let mut demand = [0.0; N_INPUTS];
        for i in 0..N_INPUTS {
            demand[i] = cx.get(i).copied().unwrap_or(0.0) + de.get(i).copied().unwrap_or(0.0);
            u[i] = demand[i].clamp(-LIMIT_RAD, LIMIT_RAD);
        }
        // Anti-windup: the LQI's states are all integrators; hold them while saturated.
        if demand.iter().all(|d| d.abs() <= LIMIT_RAD) {
            let (ax, be) = (mul(&self.ac, &self.x), mul(&self.bc, e));
            self.x = ax.iter().zip(&be).map(|(a, b)| a + b).collect();
        }
        (u, demand)
    }
}

/// The example's ports and state, run by `wire::run_task` like helirig's own nodes.
struct LqiTask<'a> {
    args: &'a Args,
    law: Law,
    schedule: wire::TickSchedule,
    reference: Option<Tick>,
    truth: Option<Truth>,
    last: Option<u64>,
    ticks: SampleSubscriber<Tick>,
    truths: SampleSubscriber<Truth>,
    controls: SampleSubscriber<Control>,
    commands: SamplePublisher<Command>,
    wake_plant: WakeNotifier,
    wake_supervisor: WakeNotifier,
}

impl NodeTask for LqiTask<'_> {
    type Report = ();

    // In real time the next tick's time is known: sleep until shortly before it, then poll
    // (a cold wake from a blocking wait costs over 100 µs on a small machine).
    fn next_due_ns(&self) -> Option<u64> {
        self.schedule.next_due_ns()
    }

    fn pass(&mut self) -> Result<Pass, WireError> {
        let (id, token) = (self.args.id, self.args.token);
        let mut stop = false;
        while let Some(c) = receive_next(&self.controls)? {
            let mine = c.controller_id == id || c.controller_id == 0;
            stop |= mine && c.header.run_token == token && c.kind() == Some(ControlKind::Stop);
        }
        while let Some(t) = receive_next(&self.ticks)? {
            if t.header.run_token == token && t.is_finite() {
                stop |= t.is_stop();
                self.schedule.observe(&t);
                self.reference = Some(t);
            }
        }
        while let Some(x) = receive_next(&self.truths)? {
            if x.header.run_token == token && x.is_finite() {
                self.truth = Some(x);
            }
        }
        if stop {
            return Ok(Pass::Stop);
        }
        // Command k once Tick k and Truth k are both in.
        let (Some(t), Some(x)) = (self.reference, self.truth) else {
            return Ok(Pass::Idle);
        };
        let k = t.header.tick;
        if x.header.tick != k || self.last.is_some_and(|l| l >= k) {
            return Ok(Pass::Idle);
        }
        let e: Vec<f64> = t.reference_body_ftps.iter().chain(x.x()).copied().collect();
        let (u, demand) = self.law.step(&e);
        let mut c = Command::new(SampleHeader::new(k, t.header.sim_time_s, token), id, u);
        c.demand_rad = demand;
        send(&self.commands, c)?;
        notify(&self.wake_plant, Topic::Command)?;
        notify(&self.wake_supervisor, Topic::Command)?;
        self.last = Some(k);
        Ok(Pass::Progress)
    }

    fn report(&self) {}
}

fn fly(args: &Args) -> Result<(), String> {
    let text = std::fs::read_to_string(&args.gains).map_err(|e| format!("{}: {e}", args.gains))?;
    let design: serde_json::Value = serde_json::from_str(&text).map_err(|e| e.to_string())?;
    let ac = matrix(&design, "ac")?;
    let law = Law {
        x: vec![0.0; ac.len()],
        ac,
        bc: matrix(&design, "bc")?,
        cc: matrix(&design, "cc")?,
        dc: matrix(&design, "dc")?,
    };
    let run: RunDomain = args.run.parse().map_err(|e| format!("{e}"))?;
    let name = format!("controller-{}", args.id);
    let ep =
        Endpoint::open(&run, Role::Controller, &name, Duration::ZERO).map_err(|e| e.to_string())?;
    let open = || -> Result<LqiTask<'_>, WireError> {
        Ok(LqiTask {
            args,
            law,
            schedule: wire::TickSchedule::default(),
            reference: None,
            truth: None,
            last: None,
            ticks: ep.subscriber::<Tick>(NODE_SUBSCRIBER_BUFFER)?,
            truths: ep.subscriber::<Truth>(NODE_SUBSCRIBER_BUFFER)?,
            controls: ep.subscriber::<Control>(NODE_SUBSCRIBER_BUFFER)?,
            commands: ep.publisher::<Command>()?,
            wake_plant: ep.wake_notifier(Role::Plant)?,
            wake_supervisor: ep.wake_notifier(Role::Supervisor)?,
        })
    };
    let mut task = open().map_err(|e| e.to_string())?;
    ep.announce_ready().map_err(|e| e.to_string())?;
    wire::run_task(&ep, &mut task).map_err(|e| e.to_string())?;
    Ok(())
}

fn main() -> ExitCode {
    match parse_args().and_then(|a| fly(&a)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: lqi_controller: {e}");
            ExitCode::FAILURE
        }
    }
}
