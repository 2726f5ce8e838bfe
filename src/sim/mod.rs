//! Time simulation: the signals that drive the aeroelastic model ([`gust`], [`turbulence`],
//! [`command`]; [`gust_filter`] puts the turbulence filter in front of the model) and the
//! integration of its state space ([`integrate`], [`simulate`]).

pub mod batch;
pub mod command;
pub mod gust;
pub mod gust_filter;
pub mod integrate;
pub mod simulate;
pub mod turbulence;

use crate::key_error::KeyError;

/// The keys of a `kind`-selected input table (`[gust]`, `[[command]]`): `kinds` lists each
/// kind with the keys it uses. Gives those keys, or the offending key (`"kind"` for an unknown
/// kind) and the message saying what is allowed.
pub(crate) fn kind_keys<'a>(
    what: &str,
    kinds: &[(&str, &'a [&'a str])],
    kind: &str,
    given: &[&str],
) -> Result<&'a [&'a str], KeyError> {
    let Some((_, allowed)) = kinds.iter().find(|(k, _)| *k == kind) else {
        let names: Vec<String> = kinds.iter().map(|(k, _)| format!("\"{k}\"")).collect();
        return Err(KeyError::new(
            "kind",
            format!(
                "unknown {what} kind \"{kind}\"; allowed: {}",
                names.join(", ")
            ),
        ));
    };
    match given.iter().find(|k| !allowed.contains(k)) {
        Some(extra) => Err(KeyError::new(
            *extra,
            format!(
                "not used by kind \"{kind}\"; its keys are: {}",
                allowed.join(", ")
            ),
        )),
        None => Ok(allowed),
    }
}

#[cfg(test)]
mod tests {
    use super::{KeyError, kind_keys};

    const KINDS: &[(&str, &[&str])] = &[("step", &["amplitude", "start"]), ("table", &["file"])];

    #[test]
    fn kind_keys_name_the_offending_key_and_what_is_allowed() {
        assert_eq!(
            kind_keys("command", KINDS, "step", &["start"]),
            Ok(&["amplitude", "start"][..])
        );
        assert_eq!(
            kind_keys("command", KINDS, "ramp", &[]),
            Err(KeyError::new(
                "kind",
                "unknown command kind \"ramp\"; allowed: \"step\", \"table\"".to_string()
            ))
        );
        assert_eq!(
            kind_keys("command", KINDS, "table", &["file", "start"]),
            Err(KeyError::new(
                "start",
                "not used by kind \"table\"; its keys are: file".to_string()
            ))
        );
    }
}
