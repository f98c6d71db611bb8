//! Each limit of the envelope trips on its own, at the tick its bound is first passed, and only
//! once; the grace keeps the tracking limits quiet at the start and after a re-arm; a dropout's
//! predicted estimates are not counted as χ² draws.

use super::*;

const TS: f64 = 0.01;

/// A record of tick `k` in the middle of the envelope: tracking, level, on the target.
fn calm(k: u64) -> TickRecord {
    TickRecord {
        tick: k,
        sim_time_s: k as f64 * TS,
        nis: 3.0,
        ..TickRecord::default()
    }
}

fn monitor() -> SafetyMonitor {
    SafetyMonitor::new(&SafetySettings::default(), TS, true, 1)
}

/// Feeds `monitor` calm records until the grace (2 s) is over, then `bad(k)` from tick 300 on;
/// the first breach.
fn first_breach(mut m: SafetyMonitor, bad: impl Fn(u64) -> TickRecord) -> Option<Breach> {
    for k in 0..300 {
        assert_eq!(m.check(&calm(k)), None, "tick {k} is calm");
    }
    (300..2000).find_map(|k| m.check(&bad(k)))
}

#[test]
fn calm_flight_never_trips() {
    let mut m = monitor();
    assert!((0..10_000).all(|k| m.check(&calm(k)).is_none()));
    assert!(!m.tripped());
}

#[test]
fn attitude_trips_at_once_even_in_the_grace() {
    let mut m = monitor();
    let mut r = calm(5);
    r.attitude_rad[1] = 31f64.to_radians();
    let b = m.check(&r).expect("trips");
    assert_eq!((b.tick, b.limit), (5, Limit::Attitude));
    assert!((b.value - 31.0).abs() < 1e-12 && b.bound == 30.0);
    r.tick = 6;
    assert_eq!(m.check(&r), None, "once, until re-armed");
    assert!(m.tripped());
}

#[test]
fn a_nan_or_insane_command_trips_at_once() {
    for bad in [f64::NAN, 11.0, f64::NEG_INFINITY] {
        let mut m = monitor();
        let mut r = calm(1);
        r.command_rad[2] = bad;
        let b = m.check(&r).expect("trips");
        assert_eq!(b.limit, Limit::BadCommand);
        assert!(b.value > 10.0, "{bad}: {b:?}");
    }
}

#[test]
fn a_bad_command_of_the_active_controller_trips_as_it_arrives_and_another_ids_does_not() {
    let mut m = monitor();
    assert_eq!(m.check_command(1, 7, &[0.1, 0.0, 0.0, 0.0]), None, "sane");
    assert_eq!(m.check_command(2, 7, &[f64::NAN; 4]), None, "a shadow's");
    let b = m
        .check_command(1, 7, &[0.0, f64::NAN, 0.0, 0.0])
        .expect("trips");
    assert_eq!((b.tick, b.limit, b.bound), (7, Limit::BadCommand, 10.0));
    assert_eq!(m.check_command(1, 8, &[f64::NAN; 4]), None, "once");
    // After the takeover the new active id is the one watched.
    m.rearm(9, 0, 2);
    assert_eq!(
        m.check_command(1, 9, &[f64::NAN; 4]),
        None,
        "the old controller's"
    );
    assert!(m.check_command(2, 9, &[0.0, 0.0, 12.0, 0.0]).is_some());
}

#[test]
fn velocity_error_trips_after_the_grace_at_its_bound() {
    let b = first_breach(monitor(), |k| {
        let mut r = calm(k);
        r.reference_ftps[1] = 0.01 * (k - 299) as f64; // grows 1 ft/s per second
        r
    })
    .expect("trips");
    assert_eq!(b.limit, Limit::VelocityError);
    assert_eq!(b.tick, 299 + 1501, "the first tick past 15 ft/s");
    // Within the grace the same error is ignored.
    let mut m = monitor();
    let mut r = calm(10);
    r.reference_ftps[0] = 20.0;
    assert_eq!(m.check(&r), None);
}

#[test]
fn position_error_trips_in_the_world_frame_only() {
    let far = |k: u64| {
        let mut r = calm(k);
        r.position_world_ft = [25.0, 25.0, 0.0]; // 35.4 ft from the target at the origin
        r
    };
    let b = first_breach(monitor(), far).expect("trips");
    assert_eq!((b.tick, b.limit), (300, Limit::PositionError));
    assert!((b.value - 25.0f64.hypot(25.0)).abs() < 1e-12);
    let body = SafetyMonitor::new(&SafetySettings::default(), TS, false, 1);
    assert_eq!(first_breach(body, far), None, "no target in the body frame");
}

#[test]
fn saturation_trips_after_two_seconds_without_a_break() {
    let b = first_breach(monitor(), |k| {
        let mut r = calm(k);
        r.saturated_mask = 0b0010;
        r
    })
    .expect("trips");
    assert_eq!(b.limit, Limit::Saturation);
    assert_eq!(b.tick, 300 + 200, "201 ticks = 2.01 s > 2 s");
    // A break resets the count: saturated 150 ticks, free 1, saturated 150: no trip.
    let b = first_breach(monitor(), |k| {
        let mut r = calm(k);
        if (k - 300) % 151 != 150 {
            r.saturated_mask = 0b1000;
        }
        r
    });
    assert_eq!(b, None);
    // An input held at the limit by the controller itself counts as well.
    let b = first_breach(monitor(), |k| {
        let mut r = calm(k);
        r.applied_rad[0] = -plant::model::INPUT_LIMIT_RAD;
        r
    });
    assert_eq!(b.map(|b| (b.limit, b.tick)), Some((Limit::Saturation, 500)));
}

#[test]
fn the_innovation_trips_on_its_window_mean() {
    let b = first_breach(monitor(), |k| {
        let mut r = calm(k);
        r.nis = 20.0;
        r
    })
    .expect("trips");
    assert_eq!(b.limit, Limit::Innovation);
    // The window holds 100 updates: 3 before, 20 after; the mean passes 12 after 53 of them.
    let mean_after = |n: f64| (n * 20.0 + (100.0 - n) * 3.0) / 100.0;
    let n = (b.tick - 299) as f64;
    assert!(mean_after(n) > 12.0 && mean_after(n - 1.0) <= 12.0, "{b:?}");
}

#[test]
fn predicted_estimates_are_not_chi_square_draws() {
    // A long dropout: NIS 0 on every predicted tick must not pull the mean down, nor count.
    let b = first_breach(monitor(), |k| {
        let mut r = calm(k);
        r.dropped_mask = 0b111;
        r.nis = 0.0;
        r
    });
    assert_eq!(b, None);
}

#[test]
fn held_ticks_trip_past_ten_in_a_second() {
    let b = first_breach(monitor(), |k| {
        let mut r = calm(k);
        r.held = (k - 300) % 9 == 0; // 12 held ticks in every 100
        r
    })
    .expect("trips");
    assert_eq!(b.limit, Limit::HeldTicks);
    assert_eq!(b.value, 11.0);
    let b = first_breach(monitor(), |k| {
        let mut r = calm(k);
        r.held = (k - 300) % 11 == 0; // 10 held ticks in every 100 at most
        r
    });
    assert_eq!(b, None);
}

#[test]
fn rearming_starts_the_grace_over_and_forgets_the_windows() {
    let mut m = monitor();
    let mut r = calm(400);
    r.reference_ftps[2] = 16.0;
    assert!(m.check(&r).is_some());
    m.rearm(401, 200, 1);
    assert!(!m.tripped());
    for k in 401..601 {
        let mut r = calm(k);
        r.reference_ftps[2] = 16.0;
        assert_eq!(m.check(&r), None, "tick {k}: in the grace");
    }
    let mut r = calm(601);
    r.reference_ftps[2] = 16.0;
    assert_eq!(m.check(&r).map(|b| b.limit), Some(Limit::VelocityError));
}

#[test]
fn after_a_trip_the_old_controllers_records_are_ignored_and_the_recovery_watches_only_commands() {
    let mut m = monitor();
    let tilted = |k: u64| {
        let mut r = calm(k);
        r.attitude_rad[0] = 35f64.to_radians();
        r
    };
    assert_eq!(
        m.check(&tilted(500)).map(|b| b.limit),
        Some(Limit::Attitude)
    );
    // The fallback (id 2) flies from tick 502 with 10 s of recovery.
    m.rearm(502, 1000, 2);
    assert_eq!(m.check(&tilted(501)), None, "the offender's last record");
    for k in 502..1502 {
        assert_eq!(m.check(&tilted(k)), None, "tick {k}: recovering");
    }
    let mut r = calm(1000);
    r.command_rad[0] = f64::NAN;
    assert_eq!(
        m.check(&r).map(|b| b.limit),
        Some(Limit::BadCommand),
        "watched throughout"
    );
    m.rearm(1001, 500, 2);
    assert_eq!(
        m.check(&tilted(1501)).map(|b| b.limit),
        Some(Limit::Attitude),
        "recovered"
    );
}
