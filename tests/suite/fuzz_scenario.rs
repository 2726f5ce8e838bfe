//! Property tests: `doublet::input::parse` returns `Ok` or `Err` on any text and never
//! panics; a scenario it accepts (small enough to solve quickly) solves to finite loads.
//!
//! Inputs: (a) random bytes, random text and random TOML-ish token soup; (b) valid scenarios
//! mutated by deleting, duplicating or swapping lines, replacing a number (NaN, inf, huge,
//! tiny, negative, 0, random), replacing a string value, truncating, or swapping two keys.
//!
//! Every accepted scenario that is small enough to solve must give finite loads.

use std::ops::Range;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

use doublet::input::{MAX_ELEMENTS, parse};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

use crate::common::Edit;

/// Mutated scenarios with more elements than this are parsed but not solved (debug-mode
/// speed: the AIC has n² entries).
const SOLVE_AT_MOST: usize = 200;

const FILE: &str = "fuzz/case.toml";

/// The contract's sample: a mirrored wing with a flap (symmetric reduction).
const SAMPLE: &str = r#"[reference]
semichord = 1.0
[flow]
mach = 0.6
[[surface]]
name = "wing"
root_le = [0.0, 0.0]
root_chord = 2.5
tip_le = [2.8, 4.0]
tip_chord = 1.5
nchord = 4
nspan = 5
mirror = true
[[control_surface]]
name = "flap"
surface = "wing"
span = [0.4, 0.8]
hinge_chord_fraction = 0.75
[aero]
k = [0.0, 0.3]
moment_axis_x = 1.25
[[aero.mode]]
name = "flap"
kind = "control"
surface = "flap"
"#;

/// Every mode kind, division lists, a pointed tip, and a second unmirrored surface (full
/// system): 6 primary elements, 10 in all.
const EVERY_KIND: &str = r#"name = "every-kind"
[reference]
semichord = 0.5
[flow]
mach = 0.3
[[surface]]
name = "wing"
root_le = [0.0, 0.0]
root_chord = 1.0
tip_le = [0.5, 2.0]
tip_chord = 0.0
chord_divisions = [0.0, 0.5, 1.0]
span_divisions = [0.0, 0.6, 1.0]
mirror = true
[[surface]]
name = "tail"
root_le = [3.0, 0.0]
root_chord = 0.5
tip_le = [3.2, 0.8]
tip_chord = 0.3
nchord = 2
nspan = 1
[[control_surface]]
name = "elevator"
surface = "tail"
span = [0.0, 1.0]
hinge_chord_fraction = 0.5
[aero]
k = [0.2, 0.0]
moment_axis_x = 0.25
[[aero.mode]]
name = "heave"
kind = "heave"
[[aero.mode]]
name = "pitch"
kind = "pitch"
axis_x = 0.5
[[aero.mode]]
name = "gust"
kind = "gust"
x_gust = -1.0
[[aero.mode]]
name = "elevator"
kind = "control"
surface = "elevator"
[[aero.mode]]
name = "shape"
kind = "tabulated"
h_upwash = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
slope_upwash = [0.0, -0.1, 0.0, -0.1, 0.2, 0.2]
h_doublet = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
"#;

/// An antisymmetric half model with a swept flap on a reversed (tip inboard) surface.
const ANTISYMMETRIC: &str = r#"[reference]
semichord = 2.0
[flow]
mach = 0.0
[[surface]]
name = "w"
root_le = [1.0, 3.0]
root_chord = 1.0
tip_le = [0.0, 0.0]
tip_chord = 3.0
nchord = 3
nspan = 3
mirror = true
[[control_surface]]
name = "aileron"
surface = "w"
span = [0.0, 0.6666666666666666]
hinge_chord_fraction = 0.6666666666666666
[aero]
k = [1.0]
symmetry = "antisymmetric"
[[aero.mode]]
name = "roll-ish"
kind = "pitch"
axis_x = 0.0
[[aero.mode]]
name = "aileron"
kind = "control"
surface = "aileron"
"#;

const BASES: [&str; 3] = [SAMPLE, EVERY_KIND, ANTISYMMETRIC];

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "(non-string panic payload)".to_string()
    }
}

/// Parses `text`: never a panic; an error names the file; an accepted scenario is within
/// the limits and, when small, solves at its first reduced frequency to finite loads.
fn check(text: &str, solve: bool) -> Result<(), TestCaseError> {
    let parsed = catch_unwind(AssertUnwindSafe(|| parse(text, Path::new(FILE)))).map_err(|p| {
        TestCaseError::fail(format!(
            "parse panicked: {}\n--- input ---\n{text}\n--- end ---",
            panic_message(p.as_ref())
        ))
    })?;
    let scenario = match parsed {
        Err(e) => {
            let message = e.to_string();
            prop_assert!(
                message.contains(FILE),
                "error does not name the file: {message}\n--- input ---\n{text}"
            );
            return Ok(());
        }
        Ok(s) => s,
    };
    let model = &scenario.model;
    let n = model.mesh.elements.len();
    prop_assert!(n <= MAX_ELEMENTS, "{n} elements accepted");
    prop_assert!(!scenario.reduced_frequencies.is_empty());
    prop_assert!(!model.modes.is_empty());
    if !solve || n > SOLVE_AT_MOST {
        return Ok(());
    }
    let k = scenario.reduced_frequencies[0];
    let result = catch_unwind(AssertUnwindSafe(|| model.solve(k))).map_err(|p| {
        TestCaseError::fail(format!(
            "solve(k = {k}) panicked: {}\n--- input ---\n{text}\n--- end ---",
            panic_message(p.as_ref())
        ))
    })?;
    prop_assert_eq!(result.loads.len(), model.modes.len());
    for (mode, loads) in model.modes.iter().zip(&result.loads) {
        let cl = loads.cl;
        prop_assert!(
            cl.re.is_finite() && cl.im.is_finite(),
            "mode `{}`: CL = {} at k = {}, {} elements\n--- input ---\n{}\n--- end ---",
            mode.name,
            cl,
            k,
            n,
            text
        );
    }
    Ok(())
}

// ---- Locating the pieces of a scenario text ---------------------------------------------

/// Byte ranges of the double-quoted strings (contents only) and of the numbers outside
/// strings and comments.
fn tokens(text: &str) -> (Vec<Range<usize>>, Vec<Range<usize>>) {
    let bytes = text.as_bytes();
    let (mut strings, mut numbers) = (Vec::new(), Vec::new());
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if c == b'"' {
            let start = i + 1;
            let mut j = start;
            while j < bytes.len() && bytes[j] != b'"' && bytes[j] != b'\n' {
                j += if bytes[j] == b'\\' { 2 } else { 1 };
            }
            let end = j.min(bytes.len());
            strings.push(start..end);
            i = end + 1;
        } else if c == b'#' {
            while i < bytes.len() && bytes[i] != b'\n' {
                i += 1;
            }
        } else if (c.is_ascii_digit()
            || (c == b'-' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit)))
            && (i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_'))
        {
            let start = i;
            i += 1;
            while i < bytes.len()
                && (bytes[i].is_ascii_digit()
                    || matches!(bytes[i], b'.' | b'e' | b'E' | b'_')
                    || (matches!(bytes[i], b'+' | b'-') && matches!(bytes[i - 1], b'e' | b'E')))
            {
                i += 1;
            }
            numbers.push(start..i);
        } else {
            i += 1;
        }
    }
    (strings, numbers)
}

/// `key = value` lines: (line index, byte length of the key).
fn key_lines(lines: &[&str]) -> Vec<(usize, usize)> {
    lines
        .iter()
        .enumerate()
        .filter_map(|(i, l)| {
            let key_len = l
                .bytes()
                .take_while(|b| b.is_ascii_alphanumeric() || *b == b'_')
                .count();
            (key_len > 0 && l[key_len..].starts_with(" =")).then_some((i, key_len))
        })
        .collect()
}

// ---- Mutations ---------------------------------------------------------------------------

#[derive(Debug, Clone)]
enum Number {
    Float(f64),
    Int(i64),
}

impl Number {
    fn toml(&self) -> String {
        match *self {
            Number::Int(i) => i.to_string(),
            Number::Float(f) if f.is_nan() => "nan".into(),
            Number::Float(f) if f.is_infinite() => if f > 0.0 { "inf" } else { "-inf" }.into(),
            Number::Float(f) => format!("{f:?}"),
        }
    }
}

fn number() -> impl Strategy<Value = Number> {
    prop_oneof![
        3 => prop::sample::select(vec![
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.0,
            -0.0,
            f64::MAX,
            f64::MIN,
            1e300,
            -1e300,
            1e-300,
            5e-324,
            f64::EPSILON,
            1e-9,
            1e-6,
            1.0,
            0.999_999_999,
            1e6,
            1e9,
            -1.0,
            0.5,
        ])
        .prop_map(Number::Float),
        2 => (-10.0..10.0f64).prop_map(Number::Float),
        1 => any::<f64>().prop_map(Number::Float),
        2 => (-2i64..12).prop_map(Number::Int),
        1 => any::<i64>().prop_map(Number::Int),
    ]
}

fn string_value() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => prop::sample::select(vec![
            "", "wing", "flap", "tail", "elevator", "w", "aileron", "heave", "pitch",
            "control", "gust", "tabulated", "symmetric", "antisymmetric", "..", "../up",
            "a/b", "/etc", ".hidden", "x.y", "ü", "a b", "\\\\", "\\\"",
        ])
        .prop_map(str::to_string),
        // Escaped so that the value stays a TOML string.
        1 => "\\PC{0,12}".prop_map(|s| s.replace('\\', "\\\\").replace('"', "\\\"")),
    ]
}

#[derive(Debug, Clone)]
enum Mutation {
    DeleteLine(usize),
    DuplicateLine(usize),
    SwapLines(usize, usize),
    ReplaceNumber(usize, Number),
    ReplaceString(usize, String),
    Truncate(usize),
    SwapKeys(usize, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let index = any::<usize>();
    prop_oneof![
        2 => index.prop_map(Mutation::DeleteLine),
        2 => index.prop_map(Mutation::DuplicateLine),
        1 => (index, index).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        6 => (index, number()).prop_map(|(i, n)| Mutation::ReplaceNumber(i, n)),
        3 => (index, string_value()).prop_map(|(i, s)| Mutation::ReplaceString(i, s)),
        1 => index.prop_map(Mutation::Truncate),
        2 => (index, index).prop_map(|(a, b)| Mutation::SwapKeys(a, b)),
    ]
}

fn splice(text: &str, range: Range<usize>, with: &str) -> String {
    format!("{}{}{}", &text[..range.start], with, &text[range.end..])
}

fn apply(text: &str, m: &Mutation) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let join = |lines: Vec<&str>| lines.join("\n") + "\n";
    if lines.is_empty() {
        return text.to_string();
    }
    match m {
        Mutation::DeleteLine(i) => {
            let mut l = lines.clone();
            l.remove(i % lines.len());
            join(l)
        }
        Mutation::DuplicateLine(i) => {
            let mut l = lines.clone();
            let i = i % lines.len();
            l.insert(i, lines[i]);
            join(l)
        }
        Mutation::SwapLines(a, b) => {
            let mut l = lines.clone();
            l.swap(a % lines.len(), b % lines.len());
            join(l)
        }
        Mutation::ReplaceNumber(i, n) => {
            let (_, numbers) = tokens(text);
            if numbers.is_empty() {
                return text.to_string();
            }
            splice(text, numbers[i % numbers.len()].clone(), &n.toml())
        }
        Mutation::ReplaceString(i, s) => {
            let (strings, _) = tokens(text);
            if strings.is_empty() {
                return text.to_string();
            }
            splice(text, strings[i % strings.len()].clone(), s)
        }
        Mutation::Truncate(i) => {
            let mut cut = i % (text.len() + 1);
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
            text[..cut].to_string()
        }
        Mutation::SwapKeys(a, b) => {
            let keyed = key_lines(&lines);
            if keyed.len() < 2 {
                return text.to_string();
            }
            let (ia, la) = keyed[a % keyed.len()];
            let (ib, lb) = keyed[b % keyed.len()];
            let (line_a, line_b) = (lines[ia], lines[ib]);
            let new_a = format!("{}{}", &line_b[..lb], &line_a[la..]);
            let new_b = format!("{}{}", &line_a[..la], &line_b[lb..]);
            let mut l: Vec<&str> = lines.clone();
            l[ia] = &new_a;
            l[ib] = &new_b;
            join(l)
        }
    }
}

// ---- Random text -------------------------------------------------------------------------

const VOCABULARY: &[&str] = &[
    "[reference]",
    "[flow]",
    "[[surface]]",
    "[[control_surface]]",
    "[aero]",
    "[[aero.mode]]",
    "[aero.mode]",
    "[surface]",
    "[[",
    "]]",
    "[",
    "]",
    "{",
    "}",
    "=",
    " = ",
    ",",
    "\n",
    "\n",
    "\"",
    "'",
    "'''",
    "\"\"\"",
    "#",
    ".",
    "name",
    "semichord",
    "mach",
    "root_le",
    "root_chord",
    "tip_le",
    "tip_chord",
    "nchord",
    "nspan",
    "chord_divisions",
    "span_divisions",
    "mirror",
    "span",
    "surface",
    "hinge_chord_fraction",
    "k",
    "moment_axis_x",
    "symmetry",
    "mode",
    "kind",
    "axis_x",
    "x_gust",
    "h_upwash",
    "slope_upwash",
    "h_doublet",
    "\"wing\"",
    "\"flap\"",
    "\"heave\"",
    "\"pitch\"",
    "\"control\"",
    "\"gust\"",
    "\"tabulated\"",
    "\"symmetric\"",
    "true",
    "false",
    "0",
    "1",
    "4",
    "-1",
    "0.0",
    "0.5",
    "1.0",
    "2.5",
    "1e300",
    "-0.0",
    "nan",
    "inf",
    "-inf",
    "+inf",
    "1979-05-27",
    "0x1f",
    "1_000",
    "[0.0, 1.0]",
    "[0.0, 0.5, 1.0]",
    "[0.4, 0.8]",
    "[]",
    "[[0.0]]",
];

fn toml_soup() -> impl Strategy<Value = String> {
    prop::collection::vec(prop::sample::select(VOCABULARY), 0..120).prop_map(|t| t.concat())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        // No regression files written into the source tree.
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..600)) {
        check(&String::from_utf8_lossy(&bytes), true)?;
    }

    #[test]
    fn random_text_never_panics(text in "\\PC{0,300}") {
        check(&text, true)?;
    }

    #[test]
    fn toml_soup_never_panics(text in toml_soup()) {
        check(&text, true)?;
    }

    /// A random prefix of the sample followed by token soup: gets past the first tables.
    #[test]
    fn valid_prefix_then_soup_never_panics(
        base in 0..BASES.len(),
        cut in any::<usize>(),
        tail in toml_soup(),
    ) {
        let text = BASES[base];
        let mut cut = cut % (text.len() + 1);
        while !text.is_char_boundary(cut) {
            cut -= 1;
        }
        check(&format!("{}{tail}", &text[..cut]), true)?;
    }

    #[test]
    fn mutated_scenarios_parse_or_fail_cleanly_and_solve_finitely(
        base in 0..BASES.len(),
        mutations in prop::collection::vec(mutation(), 1..4),
    ) {
        let text = mutations.iter().fold(BASES[base].to_string(), |t, m| apply(&t, m));
        check(&text, true)?;
    }
}

/// The bases themselves are valid and solve, and the token finder sees their numbers and
/// strings (else the mutations would do nothing).
#[test]
fn the_bases_are_valid_and_the_mutations_bite() {
    for base in BASES {
        let s = parse(base, Path::new(FILE)).expect("a valid base");
        assert!(s.model.mesh.elements.len() <= SOLVE_AT_MOST);
        check(base, true).expect("a base solves to finite loads");
        let (strings, numbers) = tokens(base);
        assert!(strings.len() >= 3 && numbers.len() >= 10);
        for r in strings.iter().chain(&numbers) {
            assert!(!base[r.clone()].contains('\n') && !base[r.clone()].contains('='));
        }
        assert!(key_lines(&base.lines().collect::<Vec<_>>()).len() >= 10);
    }
    // Replacing the Mach number with NaN is caught by the validator, not a panic.
    let (_, numbers) = tokens(SAMPLE);
    let mach = numbers
        .iter()
        .position(|r| &SAMPLE[r.clone()] == "0.6")
        .unwrap();
    let text = apply(
        SAMPLE,
        &Mutation::ReplaceNumber(mach, Number::Float(f64::NAN)),
    );
    assert!(text.contains("mach = nan"));
    let e = parse(&text, Path::new(FILE)).unwrap_err().to_string();
    assert!(e.contains("flow.mach"), "{e}");
    // Swapping two keys keeps both values.
    let lines: Vec<&str> = SAMPLE.lines().collect();
    let keyed = key_lines(&lines);
    let swapped = apply(SAMPLE, &Mutation::SwapKeys(0, 1));
    assert_ne!(swapped, SAMPLE);
    assert_eq!(keyed[0].0, 1);
}

/// The sample wing at k = 8: k ρ reaches 160, where only the kernel's asymptotic branch is
/// accurate (the paper's series alone overflows).
#[test]
fn sample_wing_at_high_reduced_frequency_solves_finitely() {
    let s = parse(&SAMPLE.edit("k = [0.0, 0.3]", "k = [8.0]"), Path::new(FILE)).unwrap();
    let cl = s.model.solve(8.0).loads[0].cl;
    assert!(cl.re.is_finite() && cl.im.is_finite(), "CL = {cl}");
}

/// Near M = 1 the Prandtl-Glauert stretch 1 / beta^2 takes X out of the kernel's range.
#[test]
fn near_sonic_mach_solves_finitely() {
    let s = parse(
        &SAMPLE.edit("mach = 0.6", "mach = 0.999999999"),
        Path::new(FILE),
    )
    .unwrap();
    let cl = s.model.solve(0.3).loads[0].cl;
    assert!(cl.re.is_finite() && cl.im.is_finite(), "CL = {cl}");
}

/// A subnormal k: k^2 ln(k / 2) is evaluated as 0 * (-inf).
#[test]
fn subnormal_reduced_frequency_solves_finitely() {
    let s = parse(SAMPLE, Path::new(FILE)).unwrap();
    let cl = s.model.solve(5e-324).loads[0].cl;
    assert!(cl.re.is_finite() && cl.im.is_finite(), "CL = {cl}");
}
