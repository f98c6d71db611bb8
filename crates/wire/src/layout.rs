//! The memory layout of every sample as the compiler and iceoryx2 see it — sizes, alignments,
//! field offsets (`core::mem::offset_of!`), field types and iceoryx2 type names — and the
//! protocol's numbers (topics, sizing, event ids), for mirrors in other languages to be
//! checked against (`helirig wire-layout` prints it as JSON; the Python package's test
//! compares its ctypes mirrors with it).

use core::mem::{align_of, offset_of, size_of};

use iceoryx2::prelude::ZeroCopySend;
use iceoryx2::service::static_config::message_type_details::{TypeDetail, TypeVariant};

use crate::control::{Control, SwapRequest, SwapResponse};
use crate::samples::{Command, Estimate, Measurement, SampleHeader, Tick, Truth};

/// One field of a sample.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldLayout {
    /// The Rust field name.
    pub name: &'static str,
    /// Byte offset in the struct.
    pub offset: usize,
    /// Size, bytes.
    pub size: usize,
    /// The Rust type (`core::any::type_name`: `u64`, `[f64; 3]`, `wire::samples::SampleHeader`).
    pub rust_type: &'static str,
}

/// One sample type.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SampleLayout {
    /// The Rust struct name.
    pub name: &'static str,
    /// The type name iceoryx2 compares when a service is opened.
    pub type_name: String,
    /// Size, bytes (as iceoryx2 records it).
    pub size: usize,
    /// Alignment, bytes (as iceoryx2 records it).
    pub align: usize,
    /// The fields in declaration order.
    pub fields: Vec<FieldLayout>,
}

fn field_of<T, F>(_: fn(&T) -> &F) -> (usize, &'static str) {
    (size_of::<F>(), core::any::type_name::<F>())
}

macro_rules! fields {
    ($t:ty: $($f:ident),+ $(,)?) => {
        vec![$({
            let (size, rust_type) = field_of(|s: &$t| &s.$f);
            FieldLayout { name: stringify!($f), offset: offset_of!($t, $f), size, rust_type }
        }),+]
    };
}

fn sample<T: ZeroCopySend>(name: &'static str, fields: Vec<FieldLayout>) -> SampleLayout {
    // The payload detail iceoryx2 builds for a service of `T` (name, size, alignment).
    let detail = TypeDetail::new::<T>(TypeVariant::FixedSize);
    debug_assert_eq!(
        (detail.size(), detail.alignment()),
        (size_of::<T>(), align_of::<T>())
    );
    SampleLayout {
        name,
        type_name: detail.type_name().to_string(),
        size: detail.size(),
        align: detail.alignment(),
        fields,
    }
}

/// Every sample of the wire, in the order of `samples.rs`.
pub fn samples() -> Vec<SampleLayout> {
    vec![
        sample::<SampleHeader>(
            "SampleHeader",
            fields!(SampleHeader: tick, sim_time_s, sent_mono_ns, run_token),
        ),
        sample::<Tick>(
            "Tick",
            fields!(Tick: header, reference_body_ftps, process_noise, measurement_noise_ftps,
                process_noise_len, active_controller_id, flags, shadow_controller_id,
                sensor_dropout_mask, fallback_controller_id, gust_body_ftps, gust_roll_radps,
                wind_ned_ftps, sensor_drift_draws),
        ),
        sample::<Measurement>(
            "Measurement",
            fields!(Measurement: header, y_body_ftps, dropped_mask, _reserved),
        ),
        sample::<Truth>(
            "Truth",
            fields!(Truth: header, x, position_world_ft, attitude_rad, applied_u_rad,
                servo_demand_rad, applied_from_tick, applied_mono_ns, n_states, held,
                saturated_mask, rate_limited_mask),
        ),
        sample::<Estimate>(
            "Estimate",
            fields!(Estimate: header, x_hat, p_diag, innovation_ftps, nis, n_states, flags),
        ),
        sample::<Command>(
            "Command",
            fields!(Command: header, u_rad, demand_rad, internal_state_norm, controller_id,
                _reserved),
        ),
        sample::<Control>(
            "Control",
            fields!(Control: header, from_tick, kind, controller_id),
        ),
        sample::<SwapRequest>("SwapRequest", fields!(SwapRequest: kind, command)),
        sample::<SwapResponse>(
            "SwapResponse",
            fields!(SwapResponse: tick, from_kind, to_kind, reason, ok, _reserved),
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fields_tile_each_sample_without_gaps() {
        // repr(C) without implicit padding: each field starts where the previous one ends
        // and the last ends at the size. A field missing from the table above breaks this.
        for s in samples() {
            let mut end = 0;
            for f in &s.fields {
                assert_eq!(
                    f.offset, end,
                    "{}.{} starts at {}",
                    s.name, f.name, f.offset
                );
                end = f.offset + f.size;
            }
            assert_eq!(end, s.size, "{}: fields end at {end} of {}", s.name, s.size);
            assert_eq!(s.type_name, format!("helirig.{}", s.name));
        }
        let tick = samples()
            .into_iter()
            .find(|s| s.name == "Tick")
            .expect("Tick");
        assert_eq!(tick.fields[1].rust_type, "[f64; 3]");
        assert_eq!((tick.size, tick.align), (crate::TICK_SIZE, 8));
    }
}
