//! The one runtime form every design compiles to, and the saturating, anti-windup controller
//! that runs it:
//! `x_c[k+1] = A_c x_c[k] + B_c e[k]`, `u[k] = sat(C_c x_c[k] + D_c e[k])`, `e = [r; measurement]`.

use lti::check;
use nalgebra::{DMatrix, DVector};

/// The feedback a controller's `e` carries after the reference: what the design measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Feedback {
    /// The plant's true state (full-state designs: LQI, full-information H2/H∞).
    TrueState,
    /// The Kalman estimate x̂ (LQGI).
    Estimate,
    /// The noisy measured outputs y (output-feedback H2/H∞).
    Outputs,
}

/// The runtime form of a discrete controller at sample time `ts_s`.
///
/// `e = [r; m]` stacks the reference (3 body velocities, ft/s) and the measurement `m` (see
/// [`Feedback`]). The first `n_integrators` controller states are the tracking integrators
/// `z[k+1] = z[k] + Ts (r − y)`: anti-windup holds them while an input saturates.
#[derive(Debug, Clone, PartialEq)]
pub struct RuntimeForm {
    /// Controller state matrix A_c (n_c×n_c).
    pub ac: DMatrix<f64>,
    /// Input matrix B_c (n_c×n_e).
    pub bc: DMatrix<f64>,
    /// Output matrix C_c (n_u×n_c).
    pub cc: DMatrix<f64>,
    /// Feedthrough D_c (n_u×n_e).
    pub dc: DMatrix<f64>,
    /// Sample time, s.
    pub ts_s: f64,
    /// What the measurement part of `e` is.
    pub measurement: Feedback,
    /// Number of leading controller states that are tracking integrators.
    pub n_integrators: usize,
}

/// A runtime form whose matrices do not fit together.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("runtime form: {0}")]
pub struct FormError(#[from] pub lti::LtiError);

impl RuntimeForm {
    /// Checks that the four matrices have consistent shapes and finite entries.
    ///
    /// # Errors
    /// [`FormError`] naming the matrix.
    pub fn validate(&self) -> Result<(), FormError> {
        let n = check::square("A_c", &self.ac)?;
        let ne = self.bc.ncols();
        let nu = self.cc.nrows();
        check::shape("B_c", &self.bc, n, ne, "controller states × e")?;
        check::shape("C_c", &self.cc, nu, n, "inputs × controller states")?;
        check::shape("D_c", &self.dc, nu, ne, "inputs × e")?;
        for (name, m) in [
            ("A_c", &self.ac),
            ("B_c", &self.bc),
            ("C_c", &self.cc),
            ("D_c", &self.dc),
        ] {
            check::finite(name, m)?;
        }
        check::sample_time(self.ts_s)?;
        if self.n_integrators > n {
            return Err(FormError(lti::LtiError::Argument {
                name: "n_integrators",
                value: self.n_integrators as f64,
                reason: "exceeds the number of controller states",
            }));
        }
        Ok(())
    }

    /// Length of `e`.
    pub fn n_e(&self) -> usize {
        self.bc.ncols()
    }
    /// Number of controller states.
    pub fn n_states(&self) -> usize {
        self.ac.nrows()
    }
    /// Number of plant inputs.
    pub fn n_inputs(&self) -> usize {
        self.cc.nrows()
    }
}

/// One step's output.
#[derive(Debug, Clone, PartialEq)]
pub struct StepOutput {
    /// Saturated command, rad.
    pub u_rad: DVector<f64>,
    /// The command before saturation, rad.
    pub unsaturated_rad: DVector<f64>,
    /// Whether any input hit its limit.
    pub saturated: bool,
}

/// A running controller: the runtime form, its state, the ±limit and the anti-windup switch.
#[derive(Debug, Clone)]
pub struct DiscreteController {
    form: RuntimeForm,
    x_c: DVector<f64>,
    limit_rad: f64,
    anti_windup: bool,
    /// Reused between ticks: x_c\[k+1\] while it is summed, and one product of each length
    /// (by `mul_to`, which is what `*` does: the bits of the plain expressions).
    next: DVector<f64>,
    product_state: DVector<f64>,
    product_input: DVector<f64>,
}

impl DiscreteController {
    /// Starts a controller at zero state.
    ///
    /// # Errors
    /// [`FormError`] if the form is inconsistent.
    pub fn new(form: RuntimeForm, limit_rad: f64, anti_windup: bool) -> Result<Self, FormError> {
        form.validate()?;
        let (n, nu) = (form.n_states(), form.n_inputs());
        Ok(Self {
            form,
            x_c: DVector::zeros(n),
            limit_rad,
            anti_windup,
            next: DVector::zeros(n),
            product_state: DVector::zeros(n),
            product_input: DVector::zeros(nu),
        })
    }

    /// The runtime form.
    pub fn form(&self) -> &RuntimeForm {
        &self.form
    }

    /// The controller state.
    pub fn state(&self) -> &DVector<f64> {
        &self.x_c
    }

    /// One tick: `u = sat(C_c x_c + D_c e)`, then the state update. With anti-windup on, the
    /// integrator states hold their value on a tick whose command saturated (conditional
    /// integration, Åström & Hägglund, *Advanced PID Control*, 2006, §3.5).
    ///
    /// `e` must have [`RuntimeForm::n_e`] entries (checked by the node before calling).
    pub fn step(&mut self, e: &DVector<f64>) -> StepOutput {
        let f = &self.form;
        let mut unsaturated_rad = &f.cc * &self.x_c;
        f.dc.mul_to(e, &mut self.product_input);
        unsaturated_rad += &self.product_input;
        let limit = self.limit_rad;
        let u_rad = unsaturated_rad.map(|v| v.clamp(-limit, limit));
        let saturated = unsaturated_rad.iter().any(|v| v.abs() > limit);
        f.ac.mul_to(&self.x_c, &mut self.next);
        f.bc.mul_to(e, &mut self.product_state);
        self.next += &self.product_state;
        if self.anti_windup && saturated {
            for i in 0..f.n_integrators {
                self.next[i] = self.x_c[i];
            }
        }
        std::mem::swap(&mut self.x_c, &mut self.next);
        StepOutput {
            u_rad,
            unsaturated_rad,
            saturated,
        }
    }

    /// Bumpless transfer: sets the state so that the next unsaturated output is as close as
    /// possible (least squares, minimum norm) to `u_last_rad` for the current `e`:
    /// `x_c = C_c⁺ (u_last − D_c e)`. Returns the remaining mismatch ‖C_c x_c + D_c e − u_last‖.
    pub fn initialize_bumpless(&mut self, u_last_rad: &DVector<f64>, e: &DVector<f64>) -> f64 {
        let target = u_last_rad - &self.form.dc * e;
        let svd = nalgebra::SVD::try_new(self.form.cc.clone(), true, true, f64::EPSILON, 10_000);
        if let Some(x) = svd.and_then(|svd| svd.solve(&target, 1e-12).ok()) {
            self.x_c = x;
        }
        (&self.form.cc * &self.x_c + &self.form.dc * e - u_last_rad).norm()
    }

    /// The symmetric input limit its outputs are clamped to, rad.
    pub fn limit_rad(&self) -> f64 {
        self.limit_rad
    }

    /// Euclidean norm of the controller state (reported in each `Command`).
    pub fn state_norm(&self) -> f64 {
        self.x_c.norm()
    }
}

/// What an output-feedback controller measures when a sensor drops out: each dropped channel
/// holds its last delivered value (0 before its first), the others take the new one. The
/// controller node and the in-process loop both use it, so they see the same numbers.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MeasurementHold {
    last: [f64; 3],
    /// Measurements that had at least one channel held.
    pub held: u64,
}

impl MeasurementHold {
    /// The measurement to use for `y_ftps` with `dropped_mask` (bit i: channel i dropped).
    pub fn update(&mut self, y_ftps: [f64; 3], dropped_mask: u32) -> [f64; 3] {
        let mut y = y_ftps;
        if dropped_mask & 0b111 != 0 {
            self.held += 1;
        }
        for (i, v) in y.iter_mut().enumerate() {
            if dropped_mask & (1 << i) != 0 {
                *v = self.last[i];
            }
        }
        self.last = y;
        y
    }
}

#[cfg(test)]
mod hold_tests {
    use super::MeasurementHold;

    #[test]
    fn a_dropped_channel_holds_its_last_delivered_value_and_is_counted() {
        let mut h = MeasurementHold::default();
        assert_eq!(h.update([1.0, 2.0, 3.0], 0), [1.0, 2.0, 3.0]);
        assert_eq!(h.held, 0);
        assert_eq!(h.update([9.0, 9.0, 9.0], 0b010), [9.0, 2.0, 9.0]);
        assert_eq!(h.update([5.0, 6.0, 7.0], 0b111), [9.0, 2.0, 9.0]);
        assert_eq!(h.held, 2);
        assert_eq!(h.update([5.0, 6.0, 7.0], 0), [5.0, 6.0, 7.0]);
    }

    #[test]
    fn before_any_delivery_a_dropped_channel_reads_zero() {
        let mut h = MeasurementHold::default();
        assert_eq!(h.update([4.0, 4.0, 4.0], 0b001), [0.0, 4.0, 4.0]);
    }
}
