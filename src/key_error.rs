//! A bad value of one key of an input table: the key's path and what is allowed. The domain
//! modules that read their own tables ([`crate::structure`], [`crate::sim::gust`],
//! [`crate::sim::command`]) return it; [`crate::input`] adds the scenario file
//! ([`crate::input::InputError`]).

/// `key`: the dotted path of the offending key (relative to the table until
/// [`KeyError::under`] places it); `message`: what is wrong and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{key}`: {message}")]
pub struct KeyError {
    pub key: String,
    pub message: String,
}

impl KeyError {
    pub fn new(key: impl Into<String>, message: impl Into<String>) -> KeyError {
        KeyError {
            key: key.into(),
            message: message.into(),
        }
    }

    /// The same error with its key placed under `table` (`gust` + `gradient` ->
    /// `gust.gradient`; an empty key names the table itself).
    pub fn under(self, table: &str) -> KeyError {
        let key = if self.key.is_empty() {
            table.to_string()
        } else {
            format!("{table}.{}", self.key)
        };
        KeyError { key, ..self }
    }
}
