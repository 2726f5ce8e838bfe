//! Normal modes from a Nastran punch file (`DISP(PUNCH)` / `VECTOR(PUNCH)` of SOL 103/145;
//! MSC Nastran Reference Guide, "Punch output"): 80-column lines, a sequence number in columns
//! 73-80. A block starts with `$TITLE`, `$SUBTITLE`, `$LABEL`, then its kind (`$EIGENVECTOR`),
//! `$REAL OUTPUT`, `$SUBCASE ID = n`, and for each mode `$EIGENVALUE = λ MODE = n`, then per
//! point `ID G T1 T2 T3` and `-CONT- R1 R2 R3` (a scalar point: `ID S value`). λ = ω² in
//! (rad/s)²; the vectors are in each grid's displacement system CD. Only `$EIGENVECTOR` blocks
//! of real output are read; the first subcase's modes are kept.

use std::path::Path;

use super::Warning;
use super::bulk::{DeckError, Location};

/// One eigenvector.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// Nastran's mode number.
    pub number: i64,
    /// λ = ω², (rad/s)².
    pub eigenvalue: f64,
    /// Per grid: T1 T2 T3 R1 R2 R3, in its CD system.
    pub grids: Vec<(i64, [f64; 6])>,
    pub location: Location,
}

/// The modes of a punch file, in file order.
pub fn read_punch(path: &Path, warnings: &mut Vec<Warning>) -> Result<Vec<Mode>, DeckError> {
    let text = std::fs::read_to_string(path).map_err(|e| DeckError {
        location: Location {
            file: path.to_path_buf(),
            line: 0,
        },
        card: "punch".into(),
        message: format!("cannot read the punch file: {e}"),
    })?;
    parse_punch(&text, path, warnings)
}

/// What block a line belongs to.
#[derive(PartialEq)]
enum Block {
    Other,
    Eigenvector,
}

/// Parses punch text (`path` names it in messages).
pub fn parse_punch(
    text: &str,
    path: &Path,
    warnings: &mut Vec<Warning>,
) -> Result<Vec<Mode>, DeckError> {
    let mut modes: Vec<Mode> = Vec::new();
    let mut block = Block::Other;
    let mut first_subcase: Option<String> = None;
    let mut skipped_subcases: Vec<String> = Vec::new();
    let mut keep = true;
    for (index, raw) in text.lines().enumerate() {
        let location = Location {
            file: path.to_path_buf(),
            line: index + 1,
        };
        let err = |card: &str, message: String| DeckError {
            location: location.clone(),
            card: card.into(),
            message,
        };
        // Columns 73-80 are the sequence number.
        let line: String = raw.trim_end_matches('\r').chars().take(72).collect();
        let trimmed = line.trim();
        if trimmed.is_empty() {
            continue;
        }
        if let Some(head) = trimmed.strip_prefix('$') {
            let upper = head.trim().to_ascii_uppercase();
            if upper.starts_with("TITLE") {
                block = Block::Other;
            } else if upper.starts_with("EIGENVECTOR") {
                block = Block::Eigenvector;
            } else if upper.starts_with("DISPLACEMENT")
                || upper.starts_with("VELOCITY")
                || upper.starts_with("ACCELERATION")
                || upper.starts_with("SPCF")
                || upper.starts_with("ELEMENT")
                || upper.starts_with("OLOAD")
            {
                block = Block::Other;
            } else if block == Block::Eigenvector
                && (upper.starts_with("REAL-IMAG")
                    || upper.starts_with("MAGNITUDE")
                    || upper.starts_with("COMPLEX"))
            {
                return Err(err(
                    "$EIGENVECTOR",
                    "complex eigenvectors: doublet reads the real modes of SOL 103/145".into(),
                ));
            } else if upper.starts_with("SUBCASE") && block == Block::Eigenvector {
                let id = upper.split('=').nth(1).unwrap_or("").trim().to_string();
                if first_subcase.is_none() {
                    first_subcase = Some(id.clone());
                }
                keep = first_subcase.as_deref() == Some(id.as_str());
                if !keep && !skipped_subcases.contains(&id) {
                    skipped_subcases.push(id.clone());
                }
            } else if upper.starts_with("EIGENVALUE") && block == Block::Eigenvector {
                // "$EIGENVALUE =  1.2345E+03  MODE =     1"
                let (value_part, mode_part) = match upper.find("MODE") {
                    Some(i) => (&upper[..i], &upper[i..]),
                    None => {
                        return Err(err(
                            "$EIGENVALUE",
                            "expected `$EIGENVALUE = value MODE = n`".into(),
                        ));
                    }
                };
                let value_text = value_part.split('=').nth(1).unwrap_or("").trim();
                let eigenvalue = super::bulk::parse_real(value_text).ok_or_else(|| {
                    err(
                        "$EIGENVALUE",
                        format!("the eigenvalue `{value_text}` is not a number"),
                    )
                })?;
                let mode_text = mode_part.split('=').nth(1).unwrap_or("").trim();
                let number: i64 = mode_text
                    .split_whitespace()
                    .next()
                    .unwrap_or("")
                    .parse()
                    .map_err(|_| {
                        err(
                            "$EIGENVALUE",
                            format!("the mode number `{mode_text}` is not an integer"),
                        )
                    })?;
                if keep {
                    if modes.iter().any(|m| m.number == number) {
                        return Err(err("$EIGENVALUE", format!("mode {number} appears twice")));
                    }
                    modes.push(Mode {
                        number,
                        eigenvalue,
                        grids: Vec::new(),
                        location: location.clone(),
                    });
                }
            }
            continue;
        }
        if block != Block::Eigenvector || !keep {
            continue;
        }
        let words: Vec<&str> = trimmed.split_whitespace().collect();
        let number = |w: &str| {
            super::bulk::parse_real(w)
                .ok_or_else(|| err("$EIGENVECTOR", format!("`{w}` is not a number")))
        };
        let Some(mode) = modes.last_mut() else {
            return Err(err(
                "$EIGENVECTOR",
                "a vector line before any `$EIGENVALUE =` line".into(),
            ));
        };
        if words[0].eq_ignore_ascii_case("-CONT-") {
            let Some((_, v)) = mode.grids.last_mut() else {
                return Err(err(
                    "-CONT-",
                    "a continuation with no grid line before it".into(),
                ));
            };
            if words.len() != 4 {
                return Err(err(
                    "-CONT-",
                    format!("expected `-CONT- R1 R2 R3`, got {} fields", words.len()),
                ));
            }
            for j in 0..3 {
                v[3 + j] = number(words[1 + j])?;
            }
            continue;
        }
        let id: i64 = words[0].parse().map_err(|_| {
            err(
                "$EIGENVECTOR",
                format!("point id `{}` is not an integer", words[0]),
            )
        })?;
        match words.get(1).map(|w| w.to_ascii_uppercase()).as_deref() {
            Some("G") if words.len() == 5 => {
                let mut v = [0.0; 6];
                for j in 0..3 {
                    v[j] = number(words[2 + j])?;
                }
                mode.grids.push((id, v));
            }
            Some("S") => {} // scalar points carry no planform position
            _ => {
                return Err(err(
                    "$EIGENVECTOR",
                    format!("expected `ID G T1 T2 T3` (or `ID S value`), got `{trimmed}`"),
                ));
            }
        }
    }
    if !skipped_subcases.is_empty() {
        warnings.push(Warning {
            location: Some(Location {
                file: path.to_path_buf(),
                line: 0,
            }),
            card: "$SUBCASE".into(),
            message: format!(
                "eigenvectors of subcases {skipped_subcases:?} skipped: the first ({}) is used",
                first_subcase.unwrap_or_default()
            ),
        });
    }
    if modes.is_empty() {
        return Err(DeckError {
            location: Location {
                file: path.to_path_buf(),
                line: 0,
            },
            card: "$EIGENVECTOR".into(),
            message: "no `$EIGENVECTOR` block with `$EIGENVALUE =` lines: not a punch file of \
                      normal modes"
                .into(),
        });
    }
    for m in &modes {
        let first: Vec<i64> = modes[0].grids.iter().map(|g| g.0).collect();
        let this: Vec<i64> = m.grids.iter().map(|g| g.0).collect();
        if this != first {
            return Err(DeckError {
                location: m.location.clone(),
                card: "$EIGENVECTOR".into(),
                message: format!(
                    "mode {} lists other grids than mode {} ({} against {})",
                    m.number,
                    modes[0].number,
                    this.len(),
                    first.len()
                ),
            });
        }
    }
    Ok(modes)
}

#[cfg(test)]
mod tests {
    use super::*;

    const PUNCH: &str = "\
$TITLE   = WING                                                                1
$EIGENVECTOR                                                                   2
$REAL OUTPUT                                                                   3
$SUBCASE ID =           1                                                      4
$EIGENVALUE =  3.9478418E+03  MODE =     1                                     5
         1       G      0.000000E+00      0.000000E+00      1.500000E-01       6
-CONT-                  1.000000E-02     -2.000000E-02      0.000000E+00       7
         2       S      1.000000E+00                                           8
";

    #[test]
    fn eigenvectors_and_eigenvalues() {
        let modes = parse_punch(PUNCH, Path::new("w.pch"), &mut Vec::new()).unwrap();
        assert_eq!(modes.len(), 1);
        assert_eq!(modes[0].number, 1);
        assert_eq!(modes[0].eigenvalue, 3947.8418);
        assert_eq!(modes[0].grids, [(1, [0.0, 0.0, 0.15, 0.01, -0.02, 0.0])]);
        let bad = PUNCH.replace("1.500000E-01", "1.5x0000E-01");
        let e = parse_punch(&bad, Path::new("w.pch"), &mut Vec::new())
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("w.pch:6: $EIGENVECTOR: `1.5x0000E-01` is not a number"),
            "{e}"
        );
        // Zero-padded ids, as some Nastran versions write them.
        let padded = PUNCH.replace("         1       G", "  00000001       G");
        let modes = parse_punch(&padded, Path::new("w.pch"), &mut Vec::new()).unwrap();
        assert_eq!(modes[0].grids[0].0, 1);
        let e = parse_punch("$TITLE = X\n", Path::new("w.pch"), &mut Vec::new()).unwrap_err();
        assert!(e.message.contains("not a punch file"), "{e}");
    }
}
