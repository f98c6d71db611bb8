//! The run token: a secret every sample of a run carries, handed to each node through its
//! environment, drawn from the operating system's random source. A leaf module.

use crate::error::WireError;

/// The environment variable through which the supervisor hands a node its run token. Not a
/// command-line argument: `/proc/PID/cmdline` is readable by every user of the machine, a
/// process's environment (`/proc/PID/environ`, mode 0400) only by its owner.
pub const TOKEN_ENV: &str = "HELIRIG_RUN_TOKEN";

/// The run token this process was started with ([`TOKEN_ENV`], a decimal `u64`).
///
/// # Errors
/// [`WireError::Token`] if it is missing or not a number.
pub fn token_from_env() -> Result<u64, WireError> {
    let text = std::env::var(TOKEN_ENV).map_err(|e| WireError::Token {
        reason: format!("{TOKEN_ENV}: {e} (the supervisor sets it for every node it starts)"),
    })?;
    text.trim().parse::<u64>().map_err(|e| WireError::Token {
        reason: format!("{TOKEN_ENV}: {e}"),
    })
}

/// A fresh run token: 64 bits from the operating system's random source (`getrandom`, i.e.
/// Linux's `getrandom(2)`), so it is independent of the run id, the pid and the clock, which
/// every user of the machine can see in the names under `/dev/shm`.
///
/// # Errors
/// [`WireError::Token`] if the OS has no random source to give.
pub fn generate() -> Result<u64, WireError> {
    let mut bytes = [0u8; 8];
    getrandom::fill(&mut bytes).map_err(|e| WireError::Token {
        reason: format!("the operating system's random source failed: {e}"),
    })?;
    Ok(u64::from_le_bytes(bytes))
}

#[cfg(test)]
mod tests;
