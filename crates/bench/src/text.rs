//! `helirig bench`'s report as text: each figure beside its floor, with the ratio.

use crate::{BenchReport, RealTimePart};

/// The report as text.
pub fn text(r: &BenchReport) -> String {
    let mut out = format!(
        "helirig bench: {} CPUs, controller {}\n\ndesign              median ms   min ms\n",
        r.cpus,
        r.controller.name()
    );
    for d in &r.designs {
        out.push_str(&format!(
            "{:<17} {:>10.3} {:>8.3}\n",
            d.design, d.median_ms, d.min_ms
        ));
    }
    out.push_str(&format!(
        "\nin-process loop        {:>10.0} ticks/s\n\
         lockstep, 4 processes  {:>10.0} ticks/s   ({:.4} of in-process)\n\
         ring floor, 4 processes {:>9.0} laps/s    (lockstep {:.3}× the ring)\n\n\
         real time beside {} busy process(es); {}\n",
        r.in_process_ticks_per_s,
        r.lockstep_ticks_per_s,
        r.lockstep_ratio,
        r.ring_laps_per_s,
        r.lockstep_to_ring,
        r.load,
        r.kernel.describe(),
    ));
    if let Some(f) = &r.link_floor {
        out.push_str(&format!(
            "  raw Zenoh ping-pong on the bridge's endpoint, {} pings: round trip p50 {:.1}  p99 {:.1}  max {:.1} us, {} lost\n",
            f.pings, f.round_trip_us.p50, f.round_trip_us.p99, f.round_trip_us.max, f.lost
        ));
    }
    for (i, p) in r.real_time.iter().enumerate() {
        out.push_str(&part_text(p));
        // The safety net's run follows the same run without it: the cost, side by side.
        if p.safety_net
            && let Some(plain) = i.checked_sub(1).and_then(|j| r.real_time.get(j))
        {
            // The host's wake-up floor moves between two runs of a sitting: the same
            // ratio over each run's own floor takes that out.
            let (lf, pf) = (&p.loop_latency_to_floor, &plain.loop_latency_to_floor);
            out.push_str(&format!(
                "    the safety net's cost: loop latency p50 {:.3}×, p99 {:.3}× the run without it; \
                 over each run's own floor p50 {:.3}×, p99 {:.3}×\n",
                p.loop_latency_us.p50 / plain.loop_latency_us.p50,
                p.loop_latency_us.p99 / plain.loop_latency_us.p99,
                lf.p50 / pf.p50,
                lf.p99 / pf.p99,
            ));
        }
    }
    out
}

fn part_text(p: &RealTimePart) -> String {
    let (l, f, h, j, c) = (
        &p.loop_latency_us,
        &p.one_wake_floor_us,
        &p.hop_latency_us,
        &p.tick_jitter_us,
        &p.scheduling.clock_thread,
    );
    let net = if p.safety_net {
        ", with the safety net (warm fallback)"
    } else {
        ""
    };
    let asked = match (p.rt_requested, &p.bridge) {
        (true, None) => "real-time scheduling".to_owned(),
        (false, None) => "normal priority (--no-rt)".to_owned(),
        (true, Some(b)) => format!(
            "real-time scheduling, controller behind the bridge ({})",
            b.endpoint
        ),
        (false, Some(b)) => format!(
            "normal priority (--no-rt), controller behind the bridge ({})",
            b.endpoint
        ),
    };
    let bridge = p.bridge.as_ref().map_or(String::new(), |b| {
        let over = p.link_round_trip_to_floor.map_or(String::new(), |r| {
            format!(
                "    link round trip over the raw Zenoh ping-pong: p50 {:.2}×  p99 {:.2}×  max {:.2}×\n",
                r.p50, r.p99, r.max
            )
        });
        format!(
            "    bridge: link round trip p50 {:.1}  p99 {:.1} us, remote controller p50 {:.1}  p99 {:.1} us\n{over}",
            b.link_round_trip_us.p50,
            b.link_round_trip_us.p99,
            b.remote_node_us.p50,
            b.remote_node_us.p99
        )
    });
    let text = format!(
        "  {asked}{net}, {} ticks: {}\n\
         \x20   loop latency p50 {:.1}  p99 {:.1}  max {:.1} us\n\
         \x20   one-wake floor p50 {:.1}  p99 {:.1}  max {:.1} us ({}); loop latency over it: \
         p50 {:.2}×  p99 {:.2}×  max {:.2}×\n\
         \x20   one hop, tick → plant     p50 {:.1}  p99 {:.1} us\n\
         \x20   one hop, command → plant  p50 {:.1}  p99 {:.1} us\n\
         \x20   plant → command           p50 {:.1}  p99 {:.1} us (the controller's hop and compute)\n\
         \x20   tick jitter  p50 {:.1}  p99 {:.1}  max {:.1} us   deadline misses {}\n\
         \x20   clock thread: {} page faults, {} preemptions; steal {} ms\n",
        p.ticks,
        p.scheduling.line(),
        l.p50,
        l.p99,
        l.max,
        f.p50,
        f.p99,
        f.max,
        p.one_wake_floor_granted.policy_line(),
        p.loop_latency_to_floor.p50,
        p.loop_latency_to_floor.p99,
        p.loop_latency_to_floor.max,
        h.tick_to_plant.p50,
        h.tick_to_plant.p99,
        h.command_to_plant.p50,
        h.command_to_plant.p99,
        h.plant_to_command.p50,
        h.plant_to_command.p99,
        j.p50,
        j.p99,
        j.max,
        p.deadline_misses,
        c.minor_faults + c.major_faults,
        c.involuntary_switches,
        p.scheduling
            .steal_ms
            .map_or("?".to_owned(), |s| format!("{s:.0}")),
    );
    text + &bridge
}
