//! Each design's loop-at-a-time margins against python-control's `stability_margins` and
//! `disk_margins` on the same loops, to 1e-6 relative.
//!
//! The loops are written by the ignored test `write_design_loops` (`HELIRIG_LOOPS_DIR=DIR cargo
//! test -p robust --test robust -- --ignored write_design_loops`), one JSON file per design,
//! and the references below by `tools/gen_margin_refs.py --design DIR/KIND.json --name KIND`
//! (its design mode; the versions are in the block).

#[rustfmt::skip]
#[path = "design_refs_data.rs"]
mod data;

use crate::common::setup;
use controller::Kind;
use nalgebra::DMatrix;
use robust::loops::design_loop;

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

#[test]
#[ignore = "writes the designs' loops for tools/gen_margin_refs.py"]
fn write_design_loops() {
    let dir = std::env::var("HELIRIG_LOOPS_DIR").expect("HELIRIG_LOOPS_DIR");
    let s = setup();
    for kind in Kind::ALL {
        let form = s.design(kind).expect("design").form;
        let lp = design_loop(&s, kind, &form).expect("loop");
        let (p, k) = (&lp.plant, &lp.controller);
        let json = serde_json::json!({
            "Ts": s.config.ts_s,
            "F": rows(p.a()), "G": rows(p.b()), "H": rows(p.c()), "J": rows(p.d()),
            "Ac": rows(k.a()), "Bc": rows(k.b()), "Cc": rows(k.c()), "Dc": rows(k.d()),
            "output_channels": lp.output_channels,
        });
        let path = std::path::Path::new(&dir).join(format!("{}.json", kind.name()));
        std::fs::write(&path, json.to_string()).expect("write");
    }
}

/// python-control's margins of one loop (loop-at-a-time); frequencies rad/s, phases degrees.
#[allow(dead_code)] // every field the script prints; the test reads the worst ones
struct Loop {
    wpc: &'static [f64],
    gm: &'static [f64],
    wgc: &'static [f64],
    pm: &'static [f64],
    gm_worst: f64,
    wpc_worst: f64,
    pm_worst: f64,
    wgc_worst: f64,
    sm: f64,
    wsm: f64,
    /// The global minimum of |1 + L| (AB13DD, polished).
    sm_hinf: f64,
    wsm_hinf: f64,
    delay_s: f64,
    disk: Disk,
}

/// python-control's disk margin (DM = α, DGM in dB, DPM in degrees) and its frequency.
struct Disk {
    skew: f64,
    dm: f64,
    dgm_db: f64,
    dpm_deg: f64,
    w: f64,
}

/// Relative tolerance of the comparison (the 1e-6).
const TOL: f64 = 1e-6;

fn close(what: &str, got: f64, want: f64) {
    let ok = if want.is_finite() {
        (got - want).abs() <= TOL * want.abs().max(1e-300)
    } else {
        got == want || (got.is_nan() && want.is_nan())
    };
    assert!(ok, "{what}: helirig {got}, python-control {want}");
}

fn close_disk(what: &str, got: &robust::margins::Disk, want: &Disk) {
    assert_eq!(got.skew, want.skew, "{what}");
    close(&format!("{what} α"), got.alpha, want.dm);
    close(&format!("{what} DGM dB"), got.gain_margin_db, want.dgm_db);
    close(&format!("{what} DPM"), got.phase_margin_deg, want.dpm_deg);
    close(&format!("{what} frequency"), got.frequency_rad_s, want.w);
}

fn close_loops(what: &str, got: &robust::margins::SideReport, want: &[Loop], mimo: &Disk) {
    assert_eq!(got.loops.len(), want.len(), "{what}");
    for (g, w) in got.loops.iter().zip(want) {
        let name = format!("{what} {}", g.name);
        // python-control 0.10.2 leaves a phase crossover at the Nyquist frequency out of its
        // list; compare the gain margin where both found the same crossover.
        if w.wpc.iter().any(|&x| {
            g.phase_crossover_rad_s
                .is_some_and(|y| (x - y).abs() <= TOL * x)
        }) {
            close(&format!("{name} GM"), g.gain_margin, w.gm_worst);
        }
        close(&format!("{name} PM"), g.phase_margin_deg, w.pm_worst);
        close(
            &format!("{name} ω_gc"),
            g.gain_crossover_rad_s.unwrap_or(f64::NAN),
            w.wgc_worst,
        );
        close(&format!("{name} min|1+L|"), g.stability_margin, w.sm_hinf);
        close(&format!("{name} delay"), g.delay_margin_s, w.delay_s);
        close_disk(&format!("{name} disk"), &g.disk, &w.disk);
    }
    close_disk(
        &format!("{what} simultaneous"),
        &got.simultaneous.disk,
        mimo,
    );
}

fn check(kind: Kind, inputs: &[Loop], in_mimo: &Disk, outputs: &[Loop], out_mimo: &Disk) {
    let m = robust::margins::design_margins(&setup(), kind, 0.0).expect("margins");
    close_loops(&format!("{kind} input"), &m.input, inputs, in_mimo);
    close_loops(&format!("{kind} output"), &m.output, outputs, out_mimo);
}

#[test]
fn lqi_margins_match_python_control() {
    check(
        Kind::Lqi,
        data::LQI_IN,
        &data::LQI_IN_MIMO,
        data::LQI_OUT,
        &data::LQI_OUT_MIMO,
    );
}

#[test]
fn lqgi_margins_match_python_control() {
    check(
        Kind::Lqgi,
        data::LQGI_IN,
        &data::LQGI_IN_MIMO,
        data::LQGI_OUT,
        &data::LQGI_OUT_MIMO,
    );
}

#[test]
fn h2_margins_match_python_control() {
    check(
        Kind::H2,
        data::H2_IN,
        &data::H2_IN_MIMO,
        data::H2_OUT,
        &data::H2_OUT_MIMO,
    );
}

#[test]
fn hinf_margins_match_python_control() {
    check(
        Kind::Hinf,
        data::HINF_IN,
        &data::HINF_IN_MIMO,
        data::HINF_OUT,
        &data::HINF_OUT_MIMO,
    );
}

#[test]
fn mixed_margins_match_python_control() {
    check(
        Kind::Mixed,
        data::MIXED_IN,
        &data::MIXED_IN_MIMO,
        data::MIXED_OUT,
        &data::MIXED_OUT_MIMO,
    );
}
