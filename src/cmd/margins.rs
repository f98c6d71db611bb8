//! `helirig margins`: every stability margin of each design's nominal discrete loop
//! (`robust::margins`, computed by `lti::margins`), as a table or JSON.

use crate::cli::KindArg;
use anyhow::Result;
use robust::margins::{DesignMargins, design_margins};

#[derive(clap::Args)]
pub(crate) struct MarginsArgs {
    /// The design (default: all five).
    #[arg(long, value_enum, value_name = "KIND|all")]
    controller: Option<KindOrAll>,
    /// The scenario whose model, weights and noise the designs are built on.
    #[arg(long, default_value = "helix", value_name = "NAME|FILE")]
    scenario: String,
    /// Override the scenario's model (a shipped name or a path).
    #[arg(long, value_name = "NAME|FILE")]
    model: Option<String>,
    /// Skew σ of the disk margins, in [-1, 1] (0: balanced; 1: 1/‖S‖∞; −1: 1/‖T‖∞).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true, value_parser = skew)]
    skew: f64,
    /// Print JSON (one object per design) instead of the table.
    #[arg(long)]
    json: bool,
}

/// `--controller`: one design or all.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum KindOrAll {
    /// Discrete LQI on the true state.
    Lqi,
    /// LQI gain on the Kalman estimate.
    Lqgi,
    /// H2-optimal output feedback.
    H2,
    /// H∞ output feedback.
    Hinf,
    /// Mixed H2/H∞.
    Mixed,
    /// Every design.
    All,
}

fn skew(s: &str) -> std::result::Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if (-1.0..=1.0).contains(&v) => Ok(v),
        Ok(v) => Err(format!("{v} is not a skew in [-1, 1]")),
        Err(e) => Err(format!("{s:?}: {e}")),
    }
}

fn kinds(k: Option<KindOrAll>) -> Vec<controller::Kind> {
    let one = |k: KindArg| vec![k.into()];
    match k.unwrap_or(KindOrAll::All) {
        KindOrAll::Lqi => one(KindArg::Lqi),
        KindOrAll::Lqgi => one(KindArg::Lqgi),
        KindOrAll::H2 => one(KindArg::H2),
        KindOrAll::Hinf => one(KindArg::Hinf),
        KindOrAll::Mixed => one(KindArg::Mixed),
        KindOrAll::All => controller::Kind::ALL.to_vec(),
    }
}

pub(crate) fn run(args: &MarginsArgs) -> Result<()> {
    let (scenario, _) = scenario::Scenario::load(&args.scenario)?;
    let mut config = scenario::RunConfig::from_scenario(&scenario);
    if let Some(m) = &args.model {
        config.model = m.clone();
    }
    let setup = scenario::Setup::new(&config)?;
    let margins = kinds(args.controller)
        .into_iter()
        .map(|k| design_margins(&setup, k, args.skew))
        .collect::<Result<Vec<DesignMargins>, _>>()?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&margins)?);
    } else {
        println!(
            "Margins of each design's discrete loop (Ts = {} s, z = e^(jωTs)), model {}, \
             loops broken at the plant inputs (in) and outputs u, v, w (out), loop-at-a-time; \
             GM is the worst gain factor (<1: a reduction), delays in s and samples",
            config.ts_s, config.model
        );
        print!("{}", robust::table::margins_text(&margins));
    }
    Ok(())
}
