//! Nastran bulk data as users keep it (MSC/NX Nastran Quick Reference Guide, "Bulk Data Entry
//! Format"): a deck is read into cards, each a name and its fields as written, with the file
//! and line it came from.
//!
//! - Sections: with a `BEGIN BULK` line, the executive and case control before it are skipped
//!   (their `SOL` is kept, [`Deck::solution`]); without one, the whole file is bulk data.
//!   `ENDDATA` ends it. `$` starts a comment; blank lines are skipped.
//! - Small field: 8-column fields, the name in columns 1-8, data in 9-72 (8 fields), a
//!   continuation marker in 73-80.
//! - Large field: the name ends with `*`; data in 4 fields of 16 columns; its continuation lines
//!   start with `*`.
//! - Free field: fields separated by commas (a name ending with `*` is large-field free form);
//!   a card longer than one line continues on lines that start with `+`, `*` or `,`.
//! - Continuations: a line whose first field starts with `+` or `*`, or is blank, continues the
//!   card before it (the markers themselves are not matched against each other).
//! - `INCLUDE 'path'`: the file (relative to the including file's folder) is read in its place.
//!
//! Numbers are read as Nastran writes them ([`parse_real`]): `1.3+4`, `1.145-7`, `.45`,
//! `1.E-3`, `7.`, `1.0D0`.

use std::fmt;
use std::path::{Path, PathBuf};

/// Where a card starts.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    pub file: PathBuf,
    /// 1-based.
    pub line: usize,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.file.display(), self.line)
    }
}

/// One bulk data entry: its name (upper case, without the large-field `*`) and its data fields
/// (field 2 onwards, continuations appended, markers dropped), trimmed; blank fields are "".
#[derive(Debug, Clone, PartialEq)]
pub struct Card {
    pub name: String,
    pub fields: Vec<String>,
    pub location: Location,
}

/// A bad deck: where, which card, what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct DeckError {
    pub location: Location,
    /// The card (or the line's first field) it concerns.
    pub card: String,
    pub message: String,
}

impl fmt::Display for DeckError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}: {}", self.location, self.card, self.message)
    }
}

impl std::error::Error for DeckError {}

/// A deck's bulk data.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Deck {
    pub cards: Vec<Card>,
    /// `SOL` of the executive control, as written (e.g. "145"), when there is one.
    pub solution: Option<String>,
    /// The executive and case control lines before `BEGIN BULK` (comments stripped,
    /// trimmed), with their locations: [`Deck::case_control`] reads them.
    pub control: Vec<(String, Location)>,
}

/// INCLUDE files may nest this deep (a cycle is caught before).
pub const MAX_INCLUDE_DEPTH: usize = 16;

impl Deck {
    /// Reads the deck `path` (and the files it includes).
    pub fn read(path: &Path) -> Result<Deck, DeckError> {
        let mut reader = Reader::default();
        reader.file(
            path,
            &Location {
                file: path.to_path_buf(),
                line: 0,
            },
        )?;
        Ok(reader.deck)
    }

    /// Parses deck text (`path` names it in messages and resolves INCLUDE).
    pub fn parse(text: &str, path: &Path) -> Result<Deck, DeckError> {
        let mut reader = Reader::default();
        reader.stack.push(canonical(path));
        reader.text(text, path)?;
        Ok(reader.deck)
    }

    /// The value of the first case control line `KEY = value` (e.g. `FMETHOD = 30`), key
    /// case-insensitive, with where it is.
    pub fn case_control(&self, key: &str) -> Option<(&str, &Location)> {
        self.control.iter().find_map(|(line, at)| {
            let (k, v) = line.split_once('=')?;
            k.trim().eq_ignore_ascii_case(key).then(|| (v.trim(), at))
        })
    }

    /// The cards named `name`.
    pub fn cards<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Card> + 'a {
        self.cards.iter().filter(move |c| c.name == name)
    }
}

#[derive(Default)]
struct Reader {
    deck: Deck,
    /// None until the first line tells (a `BEGIN BULK` later means the start was control).
    in_bulk: Option<bool>,
    /// The files being read, for cycles.
    stack: Vec<PathBuf>,
}

impl Reader {
    fn file(&mut self, path: &Path, from: &Location) -> Result<(), DeckError> {
        let err = |message: String| DeckError {
            location: from.clone(),
            card: "INCLUDE".into(),
            message,
        };
        if self.stack.len() >= MAX_INCLUDE_DEPTH {
            return Err(err(format!(
                "includes nest deeper than {MAX_INCLUDE_DEPTH} files"
            )));
        }
        let canonical = canonical(path);
        if self.stack.contains(&canonical) {
            return Err(err(format!("{} includes itself", path.display())));
        }
        let text = std::fs::read_to_string(path)
            .map_err(|e| err(format!("cannot read {}: {e}", path.display())))?;
        self.stack.push(canonical);
        let r = self.text(&text, path);
        self.stack.pop();
        r
    }

    fn text(&mut self, text: &str, path: &Path) -> Result<(), DeckError> {
        // Whether the file is bulk data from its first line: only if it has no BEGIN BULK.
        if self.in_bulk.is_none() {
            let has_begin = text.lines().any(|l| is_begin_bulk(strip_comment(l)));
            self.in_bulk = Some(!has_begin);
        }
        let mut current: Option<(Card, bool)> = None; // (card, large field)
        for (index, raw) in text.lines().enumerate() {
            let line_no = index + 1;
            let line = strip_comment(raw.trim_end_matches('\r'));
            if line.trim().is_empty() {
                continue;
            }
            let location = Location {
                file: path.to_path_buf(),
                line: line_no,
            };
            if self.in_bulk != Some(true) {
                if is_begin_bulk(line) {
                    self.in_bulk = Some(true);
                } else if let Some(sol) = line
                    .trim()
                    .strip_prefix("SOL ")
                    .or(line.trim().strip_prefix("sol "))
                {
                    self.deck.solution = Some(sol.trim().to_string());
                } else {
                    self.deck.control.push((line.trim().to_string(), location));
                }
                continue;
            }
            let upper = line.trim_start().to_ascii_uppercase();
            if upper.starts_with("ENDDATA") {
                break;
            }
            if upper.starts_with("INCLUDE") {
                self.finish(&mut current);
                let target = include_path(line, &location)?;
                let full = path.parent().unwrap_or(Path::new(".")).join(target);
                self.file(&full, &location)?;
                continue;
            }
            let first = first_field(line);
            let continues = first.starts_with('+')
                || first.starts_with('*')
                || first.trim().is_empty()
                || line.starts_with(',');
            if continues {
                let Some((card, large)) = current.as_mut() else {
                    return Err(DeckError {
                        location,
                        card: first.trim().to_string(),
                        message: "a continuation line with no card before it".into(),
                    });
                };
                card.fields
                    .extend(data_fields(line, *large || first.starts_with('*')));
                continue;
            }
            self.finish(&mut current);
            let name_field = first.trim().to_ascii_uppercase();
            let large = name_field.ends_with('*');
            let name = name_field.trim_end_matches('*').to_string();
            if name.is_empty() || !name.chars().next().is_some_and(|c| c.is_ascii_alphabetic()) {
                return Err(DeckError {
                    location,
                    card: name_field,
                    message: "not a card name (a letter, then letters and digits)".into(),
                });
            }
            let card = Card {
                name,
                fields: data_fields(line, large),
                location,
            };
            current = Some((card, large));
        }
        self.finish(&mut current);
        Ok(())
    }

    fn finish(&mut self, current: &mut Option<(Card, bool)>) {
        if let Some((mut card, _)) = current.take() {
            while card.fields.last().is_some_and(String::is_empty) {
                card.fields.pop();
            }
            self.deck.cards.push(card);
        }
    }
}

/// The path as the file system names it (for cycles of INCLUDE), or as given.
fn canonical(path: &Path) -> PathBuf {
    path.canonicalize().unwrap_or_else(|_| path.to_path_buf())
}

fn strip_comment(line: &str) -> &str {
    match line.find('$') {
        Some(i) => &line[..i],
        None => line,
    }
}

fn is_begin_bulk(line: &str) -> bool {
    let words: Vec<String> = line
        .split_whitespace()
        .map(|w| w.to_ascii_uppercase())
        .collect();
    words.len() >= 2 && words[0] == "BEGIN" && words[1].starts_with("BULK")
}

/// The first field: up to a comma (free field) or 8 columns.
fn first_field(line: &str) -> &str {
    if let Some(i) = line.find(',') {
        return &line[..i];
    }
    let end = line.char_indices().nth(8).map_or(line.len(), |(i, _)| i);
    &line[..end]
}

/// The data fields of a line: after the first field, without the continuation marker, padded
/// to whole card images (8 fields, 4 in large field) so that continuations line up.
fn data_fields(line: &str, large: bool) -> Vec<String> {
    let per_image = if large { 4 } else { 8 };
    if line.contains(',') {
        // Free field: every comma-separated entry after the first; a trailing entry starting
        // with '+' is a continuation marker.
        let mut fields: Vec<String> = line
            .split(',')
            .skip(1)
            .map(|f| f.trim().to_string())
            .collect();
        if fields.last().is_some_and(|f| f.starts_with('+')) {
            fields.pop();
        }
        let images = fields.len().div_ceil(per_image).max(1);
        fields.resize(images * per_image, String::new());
        return fields;
    }
    // Fixed field: columns 9-72 in 8 or 16, column 73 on is the continuation marker.
    let chars: Vec<char> = line.chars().collect();
    let width = if large { 16 } else { 8 };
    let mut fields = Vec::new();
    let mut start = 8;
    while start < 72.min(chars.len()) {
        let end = (start + width).min(chars.len()).min(72);
        fields.push(
            chars[start..end]
                .iter()
                .collect::<String>()
                .trim()
                .to_string(),
        );
        start += width;
    }
    fields.resize(per_image, String::new());
    fields
}

fn include_path(line: &str, location: &Location) -> Result<String, DeckError> {
    let rest = line.trim_start()[7..].trim();
    let quoted = rest
        .strip_prefix('\'')
        .and_then(|r| r.strip_suffix('\''))
        .or_else(|| rest.strip_prefix('"').and_then(|r| r.strip_suffix('"')));
    let path = quoted.unwrap_or(rest).trim();
    if path.is_empty() {
        return Err(DeckError {
            location: location.clone(),
            card: "INCLUDE".into(),
            message: "names no file (INCLUDE 'path')".into(),
        });
    }
    Ok(path.to_string())
}

/// A real as Nastran writes it: `1.3+4` (= 1.3e4), `1.145-7`, `.45`, `-.5`, `1.E-3`, `7.`,
/// `1.0D0`; an integer is accepted as a real. `None` when it is not a number.
pub fn parse_real(field: &str) -> Option<f64> {
    let s = field.trim().replace(['D', 'd'], "E");
    if s.is_empty() {
        return None;
    }
    if let Ok(v) = s.parse::<f64>() {
        return v.is_finite().then_some(v);
    }
    // An exponent without its E: the last sign after the first character and after a digit
    // or a point.
    let bytes = s.as_bytes();
    let split = (1..bytes.len()).rev().find(|&i| {
        matches!(bytes[i], b'+' | b'-') && (bytes[i - 1].is_ascii_digit() || bytes[i - 1] == b'.')
    })?;
    let (mantissa, exponent) = s.split_at(split);
    if !mantissa.contains('.')
        && !mantissa
            .chars()
            .all(|c| c.is_ascii_digit() || c == '-' || c == '+')
    {
        return None;
    }
    let v: f64 = format!("{mantissa}E{exponent}").parse().ok()?;
    v.is_finite().then_some(v)
}

impl Card {
    /// An error about data field `i` (0 = the field after the name; named by its Nastran
    /// field number, the name being field 1).
    pub fn field_error(&self, i: usize, message: String) -> DeckError {
        self.error(format!("field {} ({message})", i + 2))
    }

    /// An error about the card as a whole.
    pub fn error(&self, message: String) -> DeckError {
        DeckError {
            location: self.location.clone(),
            card: self.name.clone(),
            message,
        }
    }

    /// The card and where it is, for messages: "CAERO1 1001 (wing.bdf:12)".
    pub fn describe(&self) -> String {
        format!("{} {} ({})", self.name, self.text(0), self.location)
    }

    /// Data field `i` as an integer, or `default` when blank.
    pub fn int_or(&self, i: usize, what: &str, default: i64) -> Result<i64, DeckError> {
        if self.text(i).is_empty() {
            return Ok(default);
        }
        self.int(i, what)
    }

    /// The integers from field `from` on, blanks skipped, `A THRU B` expanded (SET1, AELIST).
    pub fn int_list(&self, from: usize, what: &str) -> Result<Vec<i64>, DeckError> {
        let mut out = Vec::new();
        let mut i = from;
        while i < self.fields.len() {
            let t = self.text(i);
            if t.is_empty() {
                i += 1;
                continue;
            }
            if t.eq_ignore_ascii_case("THRU") {
                let Some(&start) = out.last() else {
                    return Err(self.field_error(i, format!("{what}: THRU with no first id")));
                };
                let end = self.int(i + 1, what)?;
                if end < start || end - start > 10_000_000 {
                    return Err(self.field_error(
                        i + 1,
                        format!("{what}: {start} THRU {end} must run upwards"),
                    ));
                }
                out.extend(start + 1..=end);
                i += 2;
                continue;
            }
            out.push(self.int(i, what)?);
            i += 1;
        }
        Ok(out)
    }

    /// Data field `i` (0 = the field after the name), "" when absent.
    pub fn text(&self, i: usize) -> &str {
        self.fields.get(i).map_or("", String::as_str)
    }

    /// Data field `i` as an integer.
    pub fn int(&self, i: usize, what: &str) -> Result<i64, DeckError> {
        let t = self.text(i);
        t.parse()
            .map_err(|_| self.field_error(i, format!("{what}: expected an integer, got `{t}`")))
    }

    /// Data field `i` as a real, or `default` when blank.
    pub fn real_or(&self, i: usize, what: &str, default: f64) -> Result<f64, DeckError> {
        if self.text(i).is_empty() {
            return Ok(default);
        }
        self.real(i, what)
    }

    /// Data field `i` as a real.
    pub fn real(&self, i: usize, what: &str) -> Result<f64, DeckError> {
        let t = self.text(i);
        parse_real(t).ok_or_else(|| {
            self.field_error(i, format!("{what}: expected a real number, got `{t}`"))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn deck(text: &str) -> Deck {
        Deck::parse(text, Path::new("t.bdf")).unwrap()
    }

    #[test]
    fn nastran_reals() {
        for (text, value) in [
            ("1.3+4", 1.3e4),
            ("1.145-7", 1.145e-7),
            (".45", 0.45),
            ("-.5", -0.5),
            ("1.E-3", 1e-3),
            ("7.", 7.0),
            ("1.0D0", 1.0),
            ("-2.5-2", -0.025),
            ("12", 12.0),
            ("+3.+1", 30.0),
        ] {
            assert_eq!(parse_real(text), Some(value), "{text}");
        }
        for bad in ["", "abc", "1.2.3", "1-2-3", "E5", "inf", "nan"] {
            assert_eq!(parse_real(bad), None, "{bad}");
        }
    }

    /// The same CAERO1 in small, large and free field, with continuations, reads the same.
    #[test]
    fn three_field_formats_read_alike() {
        // Built column by column: 8-column name, then 8 (small) or 16 (large) columns a field.
        let row = |name: &str, fields: &[&str], width: usize, marker: &str| {
            let mut l = format!("{name:<8}");
            for f in fields {
                l.push_str(&format!("{f:<width$}"));
            }
            format!("{l:<72}{marker}\n")
        };
        let small = row(
            "CAERO1",
            &["1001", "1", "0", "8", "4", "", "", "1"],
            8,
            "+CA1",
        ) + &row(
            "+CA1",
            &["0.0", "0.0", "0.0", "2.5", "2.8", "4.0", "0.0", "1.0"],
            8,
            "",
        );
        let large = row("CAERO1*", &["1001", "1", "0", "8"], 16, "*CA1")
            + &row("*CA1", &["4", "", "", "1"], 16, "*CA2")
            + &row("*CA2", &["0.0", "0.0", "0.0", "2.5"], 16, "*CA3")
            + &row("*CA3", &["2.8", "4.0", "0.0", "1.0"], 16, "");
        let free = "CAERO1,1001,1,0,8,4,,,1\n,0.0,0.0,0.0,2.5,2.8,4.0,0.0,1.0\n";
        let expect = [
            "1001", "1", "0", "8", "4", "", "", "1", "0.0", "0.0", "0.0", "2.5", "2.8", "4.0",
            "0.0", "1.0",
        ];
        for (what, text) in [
            ("small", small.as_str()),
            ("large", large.as_str()),
            ("free", free),
        ] {
            let d = deck(text);
            assert_eq!(d.cards.len(), 1, "{what}");
            assert_eq!(d.cards[0].name, "CAERO1", "{what}");
            assert_eq!(d.cards[0].fields, expect, "{what}");
        }
    }

    #[test]
    fn sections_comments_and_enddata() {
        let d = deck(
            "SOL 145\nCEND\nTITLE = wing $ case control\nBEGIN BULK\n$ a comment\n\
             AEFACT  10      0.0     0.5     1.0     $ trailing\nENDDATA\nGRID    1\n",
        );
        assert_eq!(d.solution.as_deref(), Some("145"));
        let (title, at) = d.case_control("title").unwrap();
        assert_eq!((title, at.line), ("wing", 3));
        assert_eq!(d.cards.len(), 1);
        assert_eq!(d.cards[0].fields, ["10", "0.0", "0.5", "1.0"]);
        assert_eq!(d.cards[0].location.line, 6);
        // Bulk data alone.
        let d = deck("AERO    0       1.0     2.0     1.225\n");
        assert_eq!(d.cards[0].real(2, "REFC").unwrap(), 2.0);
    }

    #[test]
    fn include_reads_the_file_in_place() {
        let dir = std::env::temp_dir().join(format!("doublet_bulk_{}", std::process::id()));
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        std::fs::write(dir.join("sub/aefact.bdf"), "AEFACT,10,0.,.5,1.\n").unwrap();
        std::fs::write(
            dir.join("main.bdf"),
            "BEGIN BULK\nAERO,0,1.,2.,1.225\nINCLUDE 'sub/aefact.bdf'\nPAERO1,1\nENDDATA\n",
        )
        .unwrap();
        let d = Deck::read(&dir.join("main.bdf")).unwrap();
        let names: Vec<&str> = d.cards.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["AERO", "AEFACT", "PAERO1"]);
        assert_eq!(
            d.cards[1].location.file,
            dir.join("main.bdf")
                .parent()
                .unwrap()
                .join("sub/aefact.bdf")
        );
        std::fs::write(dir.join("loop.bdf"), "INCLUDE 'loop.bdf'\n").unwrap();
        let e = Deck::read(&dir.join("loop.bdf")).unwrap_err();
        assert!(e.to_string().contains("includes itself"), "{e}");
        let e = Deck::parse("INCLUDE 'missing.bdf'\n", &dir.join("m.bdf")).unwrap_err();
        assert!(
            e.to_string().contains("m.bdf:1: INCLUDE: cannot read"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn errors_name_file_line_card_and_field() {
        let d = deck("\n\nAERO    0       1.0     2.x     1.225\n");
        let e = d.cards[0].real(2, "REFC").unwrap_err().to_string();
        assert_eq!(
            e,
            "t.bdf:3: AERO: field 4 (REFC: expected a real number, got `2.x`)"
        );
        let e = d.cards[0].int(1, "VELOCITY").unwrap_err().to_string();
        assert!(
            e.contains("field 3 (VELOCITY: expected an integer, got `1.0`)"),
            "{e}"
        );
        let e = Deck::parse("+CONT   1.0\n", Path::new("t.bdf"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("t.bdf:1: +CONT: a continuation line with no card before it"),
            "{e}"
        );
        let e = Deck::parse("1GRID   1\n", Path::new("t.bdf"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("not a card name"), "{e}");
    }
}
