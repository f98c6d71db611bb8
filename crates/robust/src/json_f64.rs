//! JSON numbers that may be infinite: a margin without a crossover is ∞, which JSON has no
//! number for. Serialized as the strings `"inf"` and `"-inf"` (NaN as `"nan"`), finite values
//! as numbers; read back exactly (`serde_json`'s `float_roundtrip`). A leaf module.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

#[derive(Serialize, Deserialize)]
#[serde(untagged)]
enum Repr {
    Number(f64),
    Word(String),
}

/// Writes `v`: a number, or `"inf"`, `"-inf"`, `"nan"`.
///
/// # Errors
/// The serializer's.
pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    let word = |w: &str| Repr::Word(w.to_owned());
    let r = if v.is_finite() {
        Repr::Number(*v)
    } else if v.is_nan() {
        word("nan")
    } else if *v > 0.0 {
        word("inf")
    } else {
        word("-inf")
    };
    r.serialize(s)
}

/// Reads what [`serialize`] writes.
///
/// # Errors
/// Any other string, or not a number.
pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    match Repr::deserialize(d)? {
        Repr::Number(v) => Ok(v),
        Repr::Word(w) => match w.as_str() {
            "inf" => Ok(f64::INFINITY),
            "-inf" => Ok(f64::NEG_INFINITY),
            "nan" => Ok(f64::NAN),
            other => Err(serde::de::Error::custom(format!(
                "{other:?} is not a number, \"inf\", \"-inf\" or \"nan\""
            ))),
        },
    }
}

#[cfg(test)]
mod tests {
    #[derive(serde::Serialize, serde::Deserialize, Debug, PartialEq)]
    struct W(#[serde(with = "super")] f64);

    #[test]
    fn infinities_round_trip_and_numbers_stay_numbers() {
        for v in [1.5, -0.25, f64::INFINITY, f64::NEG_INFINITY, 1e-300] {
            let text = serde_json::to_string(&W(v)).expect("json");
            assert_eq!(
                serde_json::from_str::<W>(&text).expect("back"),
                W(v),
                "{text}"
            );
        }
        assert_eq!(
            serde_json::to_string(&W(f64::INFINITY)).expect("json"),
            "\"inf\""
        );
        assert_eq!(serde_json::to_string(&W(2.0)).expect("json"), "2.0");
        let nan: W = serde_json::from_str("\"nan\"").expect("nan");
        assert!(nan.0.is_nan());
        assert!(serde_json::from_str::<W>("\"big\"").is_err());
    }
}
