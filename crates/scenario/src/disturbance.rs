//! Everything a tick carries from outside the loop, drawn in one fixed order so that a seed
//! fixes a whole run: the process and measurement noise ([`crate::noise`]), the air (the
//! `atmosphere` crate: turbulence, discrete gusts, steady wind) and the sensors' draws (the
//! drift's unit normals and the dropouts). The supervisor and the in-process loop both draw from
//! a [`Disturbances`], so the four-process rig and the one-process loop fly the same air.
//!
//! Each part has a random stream of its own, split off the run's seed
//! (`atmosphere::stream`): the noise is Xoshiro256++ seeded with the seed, the atmosphere the
//! same generator jumped 2^128 draws ahead, the sensors 2·2^128. Turning the air or the
//! sensors on therefore changes no noise draw, and a run without them is the run of before.

use crate::noise::{NoiseSource, TickNoise};
use atmosphere::stream::{self, Stream};
use atmosphere::{Atmosphere, GustSample};
use plant::sensor::{DropoutSettings, SensorBankSettings, is_dropped};
use plant::sim::{AirInput, SensorInput};
use rand::rngs::Xoshiro256PlusPlus;
use rand_distr::{Distribution, StandardNormal, Uniform};

/// What tick k carries from outside the loop.
#[derive(Debug, Clone, PartialEq)]
pub struct TickDisturbance {
    /// The process noise w_k and the measurement noise v_k.
    pub noise: TickNoise,
    /// The air: turbulence plus discrete gusts (body axes) and the steady wind (NED).
    pub air: AirInput,
    /// The turbulence's roll rate, rad/s (recorded; this model has no entry for it).
    pub gust_roll_radps: f64,
    /// The sensors' drift draws and dropouts.
    pub sensors: SensorInput,
}

/// The sensors' draws of a run: per tick three unit normals (the drift of u, v, w) and three
/// uniforms on [0, 1) (the dropout probability), always, so the stream does not depend on the
/// settings; the dropout of channel i at tick k is `plant::sensor::is_dropped`.
#[derive(Debug, Clone)]
struct SensorDraws {
    rng: Xoshiro256PlusPlus,
    dropout: [DropoutSettings; 3],
}

impl SensorDraws {
    fn new(seed: u64, sensors: &SensorBankSettings) -> Self {
        Self {
            rng: stream::generator(seed, Stream::Sensors),
            dropout: [
                sensors.u.dropout.clone(),
                sensors.v.dropout.clone(),
                sensors.w.dropout.clone(),
            ],
        }
    }

    fn draw(&mut self, time_s: f64) -> SensorInput {
        let mut drift_draws = [0.0; 3];
        for d in &mut drift_draws {
            *d = StandardNormal.sample(&mut self.rng);
        }
        let mut dropout_mask = 0;
        let unit = Uniform::new(0.0, 1.0).ok();
        for (i, dropout) in self.dropout.iter().enumerate() {
            let u: f64 = unit.map_or(1.0, |u| u.sample(&mut self.rng));
            if is_dropped(time_s, dropout, u) {
                dropout_mask |= 1 << i;
            }
        }
        SensorInput {
            drift_draws,
            dropout_mask,
        }
    }
}

/// The disturbances of one run, stepped once per tick from tick 0.
#[derive(Debug, Clone)]
pub struct Disturbances {
    noise: NoiseSource,
    air: Option<Atmosphere>,
    sensors: SensorDraws,
    ts_s: f64,
    tick: u64,
}

impl Disturbances {
    /// The disturbances of a run with `seed` and tick period `ts_s`: `noise` (the run's noise
    /// source), `air` (its atmosphere, `None` in calm air) and its `sensors`' settings.
    pub fn new(
        noise: NoiseSource,
        air: Option<Atmosphere>,
        sensors: &SensorBankSettings,
        (seed, ts_s): (u64, f64),
    ) -> Self {
        Self {
            noise,
            air,
            sensors: SensorDraws::new(seed, sensors),
            ts_s,
            tick: 0,
        }
    }

    /// The next tick's disturbances (tick 0 first).
    pub fn draw(&mut self) -> TickDisturbance {
        let time_s = self.tick as f64 * self.ts_s;
        self.tick += 1;
        let noise = self.noise.draw();
        let (air, gust_roll_radps) = match self.air.as_mut().map(Atmosphere::step) {
            Some(g) => (air_input(&g), g.turbulence_roll_radps),
            None => (AirInput::default(), 0.0),
        };
        TickDisturbance {
            noise,
            air,
            gust_roll_radps,
            sensors: self.sensors.draw(time_s),
        }
    }

    /// The σ of the air the run has flown so far, per axis (u, v, w, p), ft/s and rad/s;
    /// `None` in calm air.
    pub fn realized_sigma(&self) -> Option<[f64; 4]> {
        self.air.as_ref().map(|a| a.realized().sigma())
    }
}

/// The plant's view of one tick's air: turbulence and gusts summed in body axes, the wind as it
/// is (the plant turns it with its own attitude).
fn air_input(g: &GustSample) -> AirInput {
    AirInput {
        gust_body_ftps: std::array::from_fn(|i| g.turbulence_body_ftps[i] + g.gust_body_ftps[i]),
        wind_ned_ftps: g.wind_ned_ftps,
    }
}
