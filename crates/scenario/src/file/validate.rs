//! Checking a parsed scenario: every field whose value TOML cannot refuse by its type alone,
//! each problem named by its field and the span of the text to change.

use super::Scenario;

impl Scenario {
    /// Every check, in the order of the file's sections; the first problem found.
    pub(super) fn check(&mut self, text: &str, base_dir: &std::path::Path) -> Result<(), Problem> {
        self.check_reference(base_dir)?;
        self.check_timing()?;
        self.check_noise_and_faults(text)?;
        self.check_controllers(text)?;
        self.check_remote(text, base_dir)?;
        self.check_weights(text)?;
        self.check_realtime()?;
        self.check_air_and_instruments(text)?;
        self.check_uncertainty(text)
    }

    /// `[uncertainty]`: every group's half-width in [0, 1); the span is the group's line.
    fn check_uncertainty(&self, text: &str) -> Result<(), Problem> {
        if let Some(u) = &self.uncertainty
            && let Some((group, message)) = u.get_ref().problem()
        {
            let span = key_span_after(text, u.span().start, &group).unwrap_or(u.span());
            return Err(problem(&format!("uncertainty.{group}"), span, message));
        }
        Ok(())
    }

    /// `[reference]` (loading its CSV, next to the scenario) and `[guidance]`.
    fn check_reference(&mut self, base_dir: &std::path::Path) -> Result<(), Problem> {
        let reference_span = self.reference.span();
        if let Err(m) = self.reference.get_mut().load_csv(base_dir) {
            return Err(problem("reference.csv", reference_span, m));
        }
        if let Some(g) = &self.guidance
            && let Some((field, message)) = g.get_ref().problem()
        {
            return Err(problem(&format!("guidance.{field}"), g.span(), message));
        }
        if let Some((field, message)) = self.reference.get_ref().problem() {
            return Err(problem(
                &format!("reference.{field}"),
                self.reference.span(),
                message,
            ));
        }
        Ok(())
    }

    /// `duration_s` and `ts_s`.
    fn check_timing(&self) -> Result<(), Problem> {
        let duration = *self.duration_s.get_ref();
        if !(duration.is_finite() && duration > 0.0) {
            return Err(problem(
                "duration_s",
                self.duration_s.span(),
                format!("{duration} must be a positive number of seconds"),
            ));
        }
        let ts = *self.ts_s.get_ref();
        if !(ts.is_finite() && ts > 0.0 && ts <= 1.0) {
            return Err(problem(
                "ts_s",
                self.ts_s.span(),
                format!("{ts} must be in (0, 1] s"),
            ));
        }
        if duration / ts > crate::file::MAX_TICKS as f64 {
            return Err(problem(
                "duration_s",
                self.duration_s.span(),
                format!(
                    "{duration} s is more than {} ticks of {ts} s",
                    crate::file::MAX_TICKS
                ),
            ));
        }
        Ok(())
    }

    /// `[noise]` and every `[[fault]]`.
    fn check_noise_and_faults(&self, text: &str) -> Result<(), Problem> {
        let n = &self.noise;
        let sigmas_ok = n
            .measurement_sigma_ftps
            .iter()
            .chain(std::iter::once(&n.process_sigma))
            // The design's own sigmas too (a NaN there reached the nodes as JSON null).
            .chain(n.design_measurement_sigma_ftps.iter().flatten())
            .chain(n.design_process_sigma.iter())
            .all(|v| v.is_finite() && *v >= 0.0);
        if !sigmas_ok {
            return Err(problem(
                "noise",
                table_span(text, "noise"),
                "noise standard deviations must be finite and non-negative".to_owned(),
            ));
        }
        for f in &self.fault {
            if let Some(m) = f.get_ref().problem() {
                return Err(problem("fault", f.span(), m));
            }
        }
        Ok(())
    }

    /// `[controller]`, `[controllers.NAME]` and every `[[swap]]`.
    fn check_controllers(&self, text: &str) -> Result<(), Problem> {
        for (name, c) in &self.controllers {
            let wrong = crate::controllers::name_problem(name).or_else(|| {
                c.get_ref()
                    .command
                    .is_empty()
                    .then(|| "command must name a program: [\"path\", \"args\"...]".to_owned())
            });
            if let Some(m) = wrong {
                return Err(problem(&format!("controllers.{name}"), c.span(), m));
            }
        }
        let declared = self.declared_controllers();
        if let Some(name) = &self.controller.named
            && !declared.contains_key(name)
        {
            let m = format!("{name:?} is not a [controllers.NAME] entry of this scenario");
            return Err(problem(
                "controller.named",
                table_span(text, "controller"),
                m,
            ));
        }
        for w in &self.swap {
            let at = w.get_ref().at_s;
            if !(at.is_finite() && at >= 0.0) {
                return Err(problem(
                    "swap.at_s",
                    w.span(),
                    format!("{at} must be a non-negative number of seconds"),
                ));
            }
            if let Err(m) = crate::controllers::resolve(&declared, &w.get_ref().to) {
                return Err(problem("swap.to", w.span(), m));
            }
        }
        if let Some(c) = &self.controller.command
            && c.is_empty()
        {
            return Err(problem(
                "controller.command",
                table_span(text, "controller"),
                "must name a program: [\"path\", \"args\"...]".to_owned(),
            ));
        }
        if let Some(m) = self.controller.remote.as_deref().and_then(endpoint_problem) {
            return Err(problem(
                "controller.remote",
                table_span(text, "controller"),
                m,
            ));
        }
        Ok(())
    }

    /// `[realtime]`.
    fn check_realtime(&self) -> Result<(), Problem> {
        if let Some((field, message)) = self.realtime.get_ref().problem() {
            return Err(problem(
                &format!("realtime.{field}"),
                self.realtime.span(),
                message,
            ));
        }
        Ok(())
    }

    /// `[atmosphere]`, `[servo.*]`, `[sensor.*]`: each error names its key; the span is the
    /// section's (the line to change).
    fn check_air_and_instruments(&self, text: &str) -> Result<(), Problem> {
        if let Some(a) = &self.atmosphere
            && let Err(e) = a.get_ref().validate()
        {
            let key = error_key(&e.to_string());
            // The line of the value's own table (`[[atmosphere.gust]]` number N,
            // `[atmosphere.turbulence]`), not `[atmosphere]`'s ten lines above (found by
            // fuzzing the scenario file); `[atmosphere]`'s when written inline.
            let span = Some(atmosphere_table_span(text, &key))
                .filter(|s| *s != (0..0))
                .unwrap_or(a.span());
            return Err(problem(&key, span, e.to_string()));
        }
        let servos = [
            ("lat", &self.servo.lat),
            ("lon", &self.servo.lon),
            ("ped", &self.servo.ped),
            ("col", &self.servo.col),
        ];
        for (name, s) in servos {
            if let Err(e) = s.validate(name) {
                let section = format!("servo.{name}");
                let key = error_key(&e.to_string());
                return Err(problem(&key, table_span(text, &section), e.to_string()));
            }
        }
        if let Some(safety) = &self.safety
            && let Some((field, message)) = safety.get_ref().problem()
        {
            return Err(problem(&format!("safety.{field}"), safety.span(), message));
        }
        let sensors = [
            ("u", &self.sensor.u),
            ("v", &self.sensor.v),
            ("w", &self.sensor.w),
        ];
        for (name, s) in sensors {
            if let Err(e) = s.validate(name) {
                let section = format!("sensor.{name}");
                let key = error_key(&e.to_string());
                return Err(problem(&key, table_span(text, &section), e.to_string()));
            }
        }
        Ok(())
    }
}

/// The span of the header of the table that holds `key` (`atmosphere.gust[1].start_s` → the
/// second `[[atmosphere.gust]]`, `atmosphere.turbulence.model` → `[atmosphere.turbulence]`),
/// `0..0` if it has none of its own.
fn atmosphere_table_span(text: &str, key: &str) -> std::ops::Range<usize> {
    let Some((table, _field)) = key.rsplit_once('.') else {
        return 0..0;
    };
    let Some((array, index)) = table
        .strip_suffix(']')
        .and_then(|t| t.split_once('['))
        .and_then(|(name, i)| Some((name, i.parse::<usize>().ok()?)))
    else {
        return table_span(text, table);
    };
    let mut offset = 0;
    let mut seen = 0;
    for line in text.split_inclusive('\n') {
        let t = line.trim_start();
        let header = t
            .strip_prefix("[[")
            .and_then(|r| r.split("]]").next())
            .is_some_and(|h| h.trim() == array);
        if header {
            if seen == index {
                let start = offset + (line.len() - t.len());
                return start..start + t.trim_end().len();
            }
            seen += 1;
        }
        offset += line.len();
    }
    0..0
}

/// The dotted key an instrument or atmosphere error starts with (`servo.lat.rate_limit_radps
/// = -1 is not …` → `servo.lat.rate_limit_radps`).
fn error_key(message: &str) -> String {
    message
        .split([' ', ':'])
        .next()
        .unwrap_or_default()
        .to_owned()
}

/// A scenario problem: the field, where it is in the text, what is wrong.
pub(super) type Problem = (String, std::ops::Range<usize>, String);

/// A [`Problem`].
pub(super) fn problem(field: &str, span: std::ops::Range<usize>, message: String) -> Problem {
    (field.to_owned(), span, message)
}

/// Where table `name` starts in a scenario's text: its `[name]` header, or the first
/// `name = …` / `name.key = …` line (an inline or dotted table); the file's start if neither is
/// there. The tables that are plain structs (`[noise]`, `[controller]`) carry no span of their
/// own, and an error must name the line the user has to change.
pub(super) fn table_span(text: &str, name: &str) -> std::ops::Range<usize> {
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let t = line.trim_start();
        let header = t
            .strip_prefix('[')
            .and_then(|r| r.split(']').next())
            .is_some_and(|h| h.trim() == name);
        let key = t
            .strip_prefix(name)
            .is_some_and(|r| r.trim_start().starts_with('=') || r.starts_with('.'));
        if header || key {
            let start = offset + (line.len() - t.len());
            return start..start + t.trim_end().len();
        }
        offset += line.len();
    }
    0..0
}

/// The first line at or after byte `from` of `text` that sets `key` (`key = …`).
fn key_span_after(text: &str, from: usize, key: &str) -> Option<std::ops::Range<usize>> {
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let t = line.trim_start();
        let sets = t
            .strip_prefix(key)
            .is_some_and(|r| r.trim_start().starts_with('='));
        if offset + line.len() > from && sets {
            let start = offset + (line.len() - t.len());
            return Some(start..start + t.trim_end().len());
        }
        offset += line.len();
    }
    None
}

/// What is wrong with a bridge endpoint, if anything: it must be `tls/HOST:PORT`, or the plain
/// `tcp/HOST:PORT` or `udp/HOST:PORT` (see `wire::remote::link`).
pub fn endpoint_problem(endpoint: &str) -> Option<String> {
    wire::remote::LinkEndpoint::parse(endpoint)
        .err()
        .map(|e| e.to_string())
}
