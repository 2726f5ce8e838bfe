//! The Nastran bulk data reader (`doublet::nastran::bulk`) against pyNastran as an independent
//! writer: `tests/python/nastran_decks.py` writes AERO, AEROS, PAERO1, AEFACT, CAERO1 (with
//! NSPAN/NCHORD and with LSPAN/LCHORD), SET1, SPLINE1, AESURF, AELIST, FLFACT, FLUTTER and
//! MKAERO1 in pyNastran's small-field and large-field writers and in free field, with the
//! fields it wrote; every card and field read back must be those (numbers equal to 1e-12
//! relative: the decks hold values that fit the 8-column fields unrounded, so any difference
//! is a reading error; blank fields blank). Runs when `DOUBLET_NASTRAN_PYTHON` names a python
//! with pyNastran (`.ci/run` makes its own venv for it); otherwise it says it was skipped.

use std::path::PathBuf;
use std::process::Command;

use doublet::nastran::bulk::{Deck, parse_real};
use serde_json::Value;

use crate::common::external::{run_checked, tool_or_skip};

#[test]
fn pynastran_decks_read_back_in_three_field_formats() {
    let Some(python) = tool_or_skip(
        "DOUBLET_NASTRAN_PYTHON",
        "nastran_reader",
        "a python with pyNastran: tests/python/requirements-nastran.txt",
    ) else {
        return;
    };
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("nastran_reader_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    run_checked(
        Command::new(&python)
            .arg(manifest.join("tests/python/nastran_decks.py"))
            .arg(&dir),
        "nastran_decks.py",
        "nastran_decks: wrote 16 cards",
    );
    let expected: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("expected.json")).unwrap()).unwrap();
    let expected = expected.as_array().unwrap();
    for format in ["small", "large", "free"] {
        let path = dir.join(format!("{format}.bdf"));
        let deck = Deck::read(&path).unwrap_or_else(|e| panic!("{format}: {e}"));
        assert_eq!(deck.cards.len(), expected.len(), "{format}: card count");
        for (card, want) in deck.cards.iter().zip(expected) {
            let name = want[0].as_str().unwrap();
            assert_eq!(card.name, name, "{format}: card order");
            let fields = want[1].as_array().unwrap();
            for (i, w) in fields.iter().enumerate() {
                let got = card.text(i);
                let at = format!("{format}: {name} field {} (`{got}`, expected {w})", i + 2);
                match w {
                    Value::Null => assert_eq!(got, "", "{at}"),
                    Value::String(s) => assert_eq!(got, s, "{at}"),
                    Value::Number(n) if n.is_i64() => {
                        assert_eq!(got.parse::<i64>().ok(), n.as_i64(), "{at}")
                    }
                    Value::Number(n) => {
                        let v = parse_real(got).unwrap_or_else(|| panic!("{at}: not a real"));
                        let e = n.as_f64().unwrap();
                        assert!((v - e).abs() <= 1e-12 * e.abs(), "{at}: {v}");
                    }
                    other => panic!("{at}: unexpected {other}"),
                }
            }
            // Nothing beyond what was written but blanks.
            assert!(
                card.fields[fields.len().min(card.fields.len())..]
                    .iter()
                    .all(String::is_empty),
                "{format}: {name}"
            );
        }
    }
}
