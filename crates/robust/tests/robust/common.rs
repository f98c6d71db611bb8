//! What the tests share: the shipped helix's setup and a small sweep of it.

use robust::{Engine, Sweep};
use scenario::uncertainty::UncertaintySettings;
use scenario::{RunConfig, Scenario, Setup};

/// The shipped helix, as `helirig robust` flies it.
pub fn helix() -> (RunConfig, UncertaintySettings) {
    let (s, _) = Scenario::load("helix").expect("the shipped helix");
    let u = s
        .uncertainty
        .as_ref()
        .map(|u| u.get_ref().clone())
        .expect("the helix has an [uncertainty] section");
    (RunConfig::from_scenario(&s), u)
}

/// The helix's nominal setup.
pub fn setup() -> Setup {
    Setup::new(&helix().0).expect("setup")
}

/// A sweep of `n` samples of the helix, flown `duration_s`.
pub fn sweep(n: usize, duration_s: f64) -> Sweep {
    let (mut c, u) = helix();
    c.duration_s = duration_s;
    Sweep::new(c, u, n, 7, Engine::Inproc).expect("sweep")
}
