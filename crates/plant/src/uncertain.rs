//! One identified parameter of a model file and how far it may be off: a plain number, or a
//! table with its nominal value and a range (relative, absolute, or explicit). A leaf module:
//! the parameter file ([`crate::params`]) and the sweep over uncertain plants read it.
//!
//! ```toml
//! xu = -0.05046                                   # nominal only
//! xu = { value = -0.05046, relative = 0.2 }       # ±20 % of |value|
//! xu = { value = -0.05046, absolute = 0.01 }      # ±0.01 (the parameter's unit)
//! xu = { value = -0.05046, range = [-0.06, -0.04] }  # an explicit interval holding value
//! ```

use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::{Deserialize, Serialize};

/// How far a parameter may be from its nominal value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Spread {
    /// `±fraction · |value|` (0.2 is ±20 %).
    Relative(f64),
    /// `±half_width` in the parameter's unit.
    Absolute(f64),
    /// The interval `[lo, hi]`, which must hold the value.
    Range([f64; 2]),
}

/// A parameter: its nominal value and, if the file gives one, its uncertainty.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Param {
    /// The nominal (identified) value.
    pub value: f64,
    /// How far it may be off (`None`: known exactly, as far as the file says).
    pub spread: Option<Spread>,
}

impl Param {
    /// A parameter known exactly.
    pub fn exact(value: f64) -> Self {
        Self {
            value,
            spread: None,
        }
    }

    /// The interval `[lo, hi]` the parameter may take (`[value, value]` without a spread).
    pub fn interval(&self) -> [f64; 2] {
        spread_interval(self.value, self.spread)
    }

    /// What is wrong with this parameter, if anything: a non-finite number, a negative
    /// relative or absolute width, or a range that is reversed or does not hold the value.
    pub fn problem(&self) -> Option<String> {
        let v = self.value;
        if !v.is_finite() {
            return Some(format!("{v} is not a finite number"));
        }
        match self.spread? {
            Spread::Relative(r) | Spread::Absolute(r) if !(r.is_finite() && r >= 0.0) => {
                Some(format!("the width {r} must be a finite number ≥ 0"))
            }
            Spread::Range([lo, hi]) if !(lo.is_finite() && hi.is_finite()) => {
                Some(format!("range [{lo}, {hi}] must be finite"))
            }
            Spread::Range([lo, hi]) if !(lo <= v && v <= hi) => Some(format!(
                "range [{lo}, {hi}] must hold the value {v} (lo ≤ value ≤ hi)"
            )),
            _ => None,
        }
    }
}

/// The interval of `value` under `spread`.
pub fn spread_interval(value: f64, spread: Option<Spread>) -> [f64; 2] {
    match spread {
        None => [value, value],
        Some(Spread::Relative(r)) => [value - r * value.abs(), value + r * value.abs()],
        Some(Spread::Absolute(h)) => [value - h, value + h],
        Some(Spread::Range(r)) => r,
    }
}

const TABLE_KEYS: &[&str] = &["value", "relative", "absolute", "range"];
const EXPECTED: &str =
    "a number, or a table { value = …, relative = … | absolute = … | range = [lo, hi] }";

impl<'de> Deserialize<'de> for Param {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(ParamVisitor)
    }
}

struct ParamVisitor;

impl<'de> Visitor<'de> for ParamVisitor {
    type Value = Param;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(EXPECTED)
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Param, E> {
        Ok(Param::exact(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Param, E> {
        Ok(Param::exact(v as f64))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Param, E> {
        Ok(Param::exact(v as f64))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Param, A::Error> {
        let mut value = None;
        let mut spread: Option<(&'static str, Spread)> = None;
        while let Some(key) = map.next_key::<String>()? {
            let this = match key.as_str() {
                "value" => {
                    if value.replace(map.next_value::<f64>()?).is_some() {
                        return Err(de::Error::duplicate_field("value"));
                    }
                    continue;
                }
                "relative" => ("relative", Spread::Relative(map.next_value()?)),
                "absolute" => ("absolute", Spread::Absolute(map.next_value()?)),
                "range" => ("range", Spread::Range(map.next_value()?)),
                other => return Err(de::Error::unknown_field(other, TABLE_KEYS)),
            };
            if let Some((first, _)) = spread {
                return Err(de::Error::custom(format!(
                    "give only one of relative, absolute or range (found {first} and {})",
                    this.0
                )));
            }
            spread = Some(this);
        }
        let value = value.ok_or_else(|| de::Error::missing_field("value"))?;
        Ok(Param {
            value,
            spread: spread.map(|(_, s)| s),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Deserialize)]
    struct One {
        x: Param,
    }

    fn parse(text: &str) -> Result<Param, String> {
        toml::from_str::<One>(text)
            .map(|o| o.x)
            .map_err(|e| e.message().to_owned())
    }

    #[test]
    fn every_form_parses_to_its_interval() {
        assert_eq!(parse("x = -2.5").map(|p| p.interval()), Ok([-2.5, -2.5]));
        assert_eq!(parse("x = 3").map(|p| p.interval()), Ok([3.0, 3.0]));
        let rel = parse("x = { value = -2.0, relative = 0.25 }").map(|p| p.interval());
        assert_eq!(rel, Ok([-2.5, -1.5]));
        let abs = parse("x = { value = 1.0, absolute = 0.5 }").map(|p| p.interval());
        assert_eq!(abs, Ok([0.5, 1.5]));
        let range = parse("x = { value = 1.0, range = [0.0, 4.0] }").map(|p| p.interval());
        assert_eq!(range, Ok([0.0, 4.0]));
        assert_eq!(parse("x = { value = 7.0 }"), Ok(Param::exact(7.0)));
    }

    #[test]
    fn malformed_tables_say_what_is_wrong() {
        let both = parse("x = { value = 1.0, relative = 0.1, absolute = 0.2 }");
        assert!(
            both.as_ref()
                .is_err_and(|m| m.contains("only one of relative, absolute or range")),
            "{both:?}"
        );
        let missing = parse("x = { relative = 0.1 }");
        assert!(
            missing
                .as_ref()
                .is_err_and(|m| m.contains("missing field `value`")),
            "{missing:?}"
        );
        let unknown = parse("x = { value = 1.0, percent = 10 }");
        assert!(
            unknown
                .as_ref()
                .is_err_and(|m| m.contains("unknown field `percent`")),
            "{unknown:?}"
        );
        let text = parse("x = \"big\"");
        assert!(
            text.as_ref()
                .is_err_and(|m| m.contains("a number, or a table")),
            "{text:?}"
        );
    }

    #[test]
    fn problems_are_found() {
        let p = |value, spread| {
            Param {
                value,
                spread: Some(spread),
            }
            .problem()
        };
        assert!(p(1.0, Spread::Relative(-0.1)).is_some());
        assert!(p(1.0, Spread::Absolute(f64::NAN)).is_some());
        assert!(p(1.0, Spread::Range([2.0, 3.0])).is_some_and(|m| m.contains("must hold")));
        assert!(p(1.0, Spread::Range([3.0, 0.0])).is_some());
        assert_eq!(p(1.0, Spread::Range([0.0, 3.0])), None);
        assert!(Param::exact(f64::INFINITY).problem().is_some());
    }
}
