//! The end-of-run table `helirig run` prints: the summary's figures, one line per concern.

use super::RunSummary;

/// The end-of-run table.
pub fn table(s: &RunSummary) -> String {
    let mut out = figures(s);
    if let Some(safety) = &s.safety {
        let p = &safety.peaks;
        let trips: Vec<String> = safety
            .trips
            .iter()
            .map(|t| {
                format!(
                    "tick {} {} {:.3} > {} ({} -> {})",
                    t.tick, t.limit, t.value, t.bound, t.from, t.to
                )
            })
            .collect();
        out.push_str(&format!(
            "\nsafety net           {} trip(s){}{}\n\
             its peaks            attitude {:.1} deg  velocity error {:.2} ft/s  position error {:.2} ft  \
             saturated {:.2} s  mean NIS {:.2}  held {} a window",
            trips.len(),
            if trips.is_empty() { "" } else { ": " },
            trips.join("; "),
            p.attitude_deg,
            p.velocity_error_ftps,
            p.position_error_ft,
            p.saturated_s,
            p.mean_nis,
            p.held_ticks,
        ));
    }
    if let Some(b) = &s.bridge {
        out.push_str(&format!(
            "\nbridge, p50 / p99    link round trip {:.1} / {:.1}   remote controller {:.1} / {:.1} us \
             (inside plant → command; {}, remote domain {}, {} frames refused)",
            b.link_round_trip_us.p50,
            b.link_round_trip_us.p99,
            b.remote_node_us.p50,
            b.remote_node_us.p99,
            b.endpoint,
            b.remote_domain,
            b.rejected_frames
        ));
    }
    out
}

fn figures(s: &RunSummary) -> String {
    let deg = |r: f64| r.to_degrees();
    format!(
        "run {} ({}, {}): {} ticks in {:.2} s wall ({:.0} ticks/s)\n\
         controller {}, seed {}\n\
         rms tracking error   u {:.3}  v {:.3}  w {:.3} ft/s\n\
         max |input|          lat {:.2}  lon {:.2}  ped {:.2}  col {:.2} deg (limit 30)\n\
         max |demand|         lat {:.2}  lon {:.2}  ped {:.2}  col {:.2} deg\n\
         saturated            {:.1} % of ticks\n\
         held / misses        {} / {}   rejected samples {}   incomplete records {}\n\
         loop latency         p50 {:.1}  p99 {:.1}  max {:.1} us\n\
         its hops, p50 / p99  tick → plant {:.1} / {:.1}   plant → command {:.1} / {:.1}   \
         command → plant {:.1} / {:.1} us\n\
         tick jitter          p50 {:.1}  p99 {:.1}  max {:.1} us\n\
         scheduling           {}\n\
         final position       [{:.1}, {:.1}, {:.1}] ft (north, east, down)\n\
         position error       horizontal rms {:.2}  max {:.2}  final {:.2}   \
         vertical rms {:.2}  final {:.2} ft ({} frame)",
        s.run_id,
        s.scenario,
        s.mode,
        s.ticks,
        s.wall_time_s,
        s.ticks_per_s,
        s.controller,
        s.seed,
        s.rms_error.u,
        s.rms_error.v,
        s.rms_error.w,
        deg(s.max_abs_input_rad.lat),
        deg(s.max_abs_input_rad.lon),
        deg(s.max_abs_input_rad.ped),
        deg(s.max_abs_input_rad.col),
        deg(s.max_abs_demand_rad.lat),
        deg(s.max_abs_demand_rad.lon),
        deg(s.max_abs_demand_rad.ped),
        deg(s.max_abs_demand_rad.col),
        100.0 * s.saturated_fraction,
        s.held_ticks,
        s.deadline_misses,
        s.rejected_samples,
        s.incomplete_records,
        s.loop_latency_us.p50,
        s.loop_latency_us.p99,
        s.loop_latency_us.max,
        s.hop_latency_us.tick_to_plant.p50,
        s.hop_latency_us.tick_to_plant.p99,
        s.hop_latency_us.plant_to_command.p50,
        s.hop_latency_us.plant_to_command.p99,
        s.hop_latency_us.command_to_plant.p50,
        s.hop_latency_us.command_to_plant.p99,
        s.tick_jitter_us.p50,
        s.tick_jitter_us.p99,
        s.tick_jitter_us.max,
        s.scheduling.line(),
        s.final_position_ft[0],
        s.final_position_ft[1],
        s.final_position_ft[2],
        s.position_error_ft.rms_horizontal,
        s.position_error_ft.max_horizontal,
        s.position_error_ft.final_horizontal,
        s.position_error_ft.rms_vertical,
        s.position_error_ft.final_vertical,
        s.frame,
    )
}
