//! The whole loop stepped in one process, without IPC: the same plant, filter and controller
//! structs, the same noise draws, in the tick order of docs/design.md. It is the yardstick the
//! multi-process rig must match, and the fast path of `compare`.

use controller::runtime::MeasurementHold;
use controller::{DiscreteController, Feedback, Kind};
use nalgebra::DVector;
use record::{N_STATES, TickRecord};
use scenario::guidance::VehiclePose;
use scenario::setup::{Setup, SetupError};

/// Wire id of the first controller of a run (the rig numbers controller processes from 1).
pub(crate) const FIRST_CONTROLLER_ID: u32 = 1;

/// Flies `setup`'s scenario with controller `kind` for `ticks` ticks and returns every tick.
///
/// # Errors
/// [`SetupError`] if the controller cannot be designed.
pub fn fly(setup: &Setup, kind: Kind, ticks: u64) -> Result<Vec<TickRecord>, SetupError> {
    fly_with(setup, setup.controller(kind)?, ticks)
}

/// Flies `setup`'s scenario with an already designed `controller` (at zero state) for `ticks`
/// ticks: [`fly`] without the design, for sweeps that fly one design on many seeds.
///
/// # Errors
/// [`SetupError`] if the run's atmosphere cannot be built (`Setup::new` has checked it).
pub fn fly_with(
    setup: &Setup,
    controller: DiscreteController,
    ticks: u64,
) -> Result<Vec<TickRecord>, SetupError> {
    let mut records = Vec::with_capacity(ticks as usize);
    fly_each(setup, controller, ticks, |r| records.push(r))?;
    Ok(records)
}

/// Flies as [`fly_with`] does and hands each tick's record to `on_tick` instead of keeping it:
/// for sweeps that want only a flight's metrics (a 100 s flight's records are 10⁴ × 1 kB).
///
/// # Errors
/// As [`fly_with`].
pub fn fly_each(
    setup: &Setup,
    mut controller: DiscreteController,
    ticks: u64,
    mut on_tick: impl FnMut(TickRecord),
) -> Result<(), SetupError> {
    let ts_s = setup.config.ts_s;
    let mut plant = setup.plant_sim();
    let mut filter = setup.filter();
    let mut disturbances = setup.disturbances()?;
    let mut hold = MeasurementHold::default();
    let guidance = setup.config.guidance_law();
    // The rig's guidance sees Truth k−1 when it sends tick k: the same pose here.
    let mut last_pose: Option<VehiclePose> = None;
    let measurement = controller.form().measurement;
    let mut u_prev = DVector::zeros(4);
    // Reused every tick: the measurement and the controller's e = [r; m].
    let mut y_vec = DVector::zeros(3);
    let mut e = DVector::zeros(controller.form().n_e());
    for k in 0..ticks {
        let t = k as f64 * ts_s;
        let td = disturbances.draw();
        let target = setup.config.reference.target_at(t);
        let reference = guidance.body_reference(k, &target, last_pose.as_ref());
        // Plant, on Tick k: measurement (through the sensors) and truth.
        let measured = plant.measure(&td.noise.v_ftps, &td.sensors);
        let y = measured.y_ftps;
        let x = to_array(plant.state());
        let position = plant.position_world_ft();
        let attitude = plant.attitude_rad();
        last_pose = Some(VehiclePose::from_state(k, position, attitude, &x));
        // Estimator, on Measurement k with Command k−1 (a dropout: prediction only).
        let est = if measured.dropped_mask != 0 {
            filter.predict(&u_prev)
        } else {
            y_vec.copy_from_slice(&y);
            filter.step(&y_vec, &u_prev)
        };
        // Controller, on Estimate k / Truth k with r_k (outputs: dropped channels held).
        let held;
        let m: &[f64] = match measurement {
            Feedback::TrueState => plant.state().as_slice(),
            Feedback::Estimate => est.x_hat.as_slice(),
            Feedback::Outputs => {
                held = hold.update(y, measured.dropped_mask);
                &held
            }
        };
        let (r, rest) = e.as_mut_slice().split_at_mut(3);
        r.copy_from_slice(&reference);
        rest.copy_from_slice(m);
        let out = controller.step(&e);
        let command = [out.u_rad[0], out.u_rad[1], out.u_rad[2], out.u_rad[3]];
        // Plant, on Command k: the servos, then the step with the air.
        let applied = plant.apply(Some(command), &td.noise.w, &td.air);
        on_tick(TickRecord {
            tick: k,
            sim_time_s: t,
            reference_ftps: reference,
            measured_ftps: y,
            true_state: x,
            estimate: to_array(&est.x_hat),
            command_rad: command,
            demand_rad: [
                out.unsaturated_rad[0],
                out.unsaturated_rad[1],
                out.unsaturated_rad[2],
                out.unsaturated_rad[3],
            ],
            applied_rad: applied.u_rad,
            held: applied.held,
            saturated_mask: applied.saturated_mask,
            controller_id: FIRST_CONTROLLER_ID,
            position_world_ft: position,
            attitude_rad: attitude,
            target_world_ft: target.position_world_ft,
            loop_latency_us: 0.0,
            tick_jitter_us: 0.0,
            servo_demand_rad: applied.demand_rad,
            rate_limited_mask: applied.rate_limited_mask,
            dropped_mask: measured.dropped_mask,
            innovation_ftps: [est.innovation[0], est.innovation[1], est.innovation[2]],
            nis: est.nis,
            gust_body_ftps: td.air.gust_body_ftps,
            wind_ned_ftps: td.air.wind_ned_ftps,
        });
        u_prev = out.u_rad;
    }
    Ok(())
}

fn to_array(v: &DVector<f64>) -> [f64; N_STATES] {
    let mut a = [0.0; N_STATES];
    for (dst, src) in a.iter_mut().zip(v.iter()) {
        *dst = *src;
    }
    a
}
