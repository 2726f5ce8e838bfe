//! Progress of long work (frequency sweeps, time simulations, the cases of a sweep), told to an
//! observer the caller chooses: the `doublet` binary draws bars on stderr, a library caller
//! passes [`Silent`] or its own. The library itself never prints.

/// Observes long work. Tasks may nest (a sweep's fit inside the sweep); each `start` is closed
/// by one `finish`. Calls may come from several threads (the frequencies are solved in
/// parallel), hence `Sync`.
pub trait Progress: Sync {
    /// A task of `len` steps begins; `unit` names a step ("k", "steps", "cases").
    fn start(&self, _message: &str, _len: u64, _unit: &str) {}
    /// `steps` more steps of the innermost task are done.
    fn advance(&self, _steps: u64) {}
    /// The innermost task ended.
    fn finish(&self) {}
    /// A stage of the work begins (one line, such as "fit 2/3: M = 0.5").
    fn stage(&self, _message: &str) {}
}

/// Reports nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {}
