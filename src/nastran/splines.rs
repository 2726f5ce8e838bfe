//! Which structural points move which boxes (MSC Nastran Quick Reference Guide):
//!
//! - GRID: ID CP X1 X2 X3 CD PS SEG: the point in system CP, its displacements in system CD
//!   (blank CP, CD: those of GRDSET, else 0).
//! - SET1: SID G1 G2 ... (`G1 THRU G2` ranges).
//! - SPLINE1: EID CAERO BOX1 BOX2 SETG DZ METH USAGE: the infinite plate spline (Harder &
//!   Desmarais), doublet's own (`src/structure/spline.rs`), from the grids of SET1 SETG to the
//!   boxes BOX1..BOX2 of CAERO. SPLINE2 (EID CAERO ID1 ID2 SETG DZ DTOR CID ...) is a beam
//!   spline: doublet uses the plate spline instead, with a warning.
//!
//! doublet fits one spline through every point of a modal file and applies it to the
//! surfaces it names (`[structure] surfaces`): the points are the union of the splines' SET1s
//! and the surfaces the panels they reach.

use std::collections::HashMap;

use super::Warning;
use super::aero_cards::{Panel, Reference};
use super::bulk::{Card, Deck, DeckError};
use super::coords::{Frame, Frames, Kind};

/// A GRID in the aerodynamic system, with its displacement system.
#[derive(Debug, Clone)]
pub struct Grid {
    pub id: i64,
    pub position: [f64; 3],
    /// Where its displacements are given (CD).
    pub displacement_frame: Frame,
    pub card: String,
}

/// The structural side of the splines.
#[derive(Debug, Clone, Default)]
pub struct Splines {
    /// The grids that feed the boxes (sorted ids), empty when the deck has no spline.
    pub grids: Vec<i64>,
    /// The panels (indices) the splines reach.
    pub panels: Vec<usize>,
    /// The cards they came from (described).
    pub sources: Vec<String>,
}

/// Every GRID of the deck by id.
pub fn grids(deck: &Deck, frames: &Frames) -> Result<HashMap<i64, Grid>, DeckError> {
    let mut out: HashMap<i64, Grid> = HashMap::new();
    // GRDSET: CP (field 3) and CD (field 7) for GRIDs that leave them blank (QRG GRDSET).
    let (mut cp0, mut cd0) = (0, 0);
    if let Some(g) = deck.cards("GRDSET").next() {
        cp0 = g.int_or(1, "CP", 0)?;
        cd0 = g.int_or(5, "CD", 0)?;
    }
    for card in deck.cards("GRID") {
        let id = card.int(0, "ID")?;
        let cp = card.int_or(1, "CP", cp0)?;
        let cd = card.int_or(5, "CD", cd0)?;
        let p = [
            card.real_or(2, "X1", 0.0)?,
            card.real_or(3, "X2", 0.0)?,
            card.real_or(4, "X3", 0.0)?,
        ];
        let position = frames.get(cp, card, 1)?.point_to_basic(p);
        let displacement_frame = frames.get(cd, card, 5)?.clone();
        if let Some(g) = out.get(&id) {
            return Err(card.field_error(0, format!("GRID {id} is also {}", g.card)));
        }
        out.insert(
            id,
            Grid {
                id,
                position,
                displacement_frame,
                card: card.describe(),
            },
        );
    }
    Ok(out)
}

impl Grid {
    /// Its position in the aerodynamic system.
    pub fn aero_position(&self, reference: &Reference) -> [f64; 3] {
        reference.frame.point_from_basic(self.position)
    }

    /// A translation or rotation vector given in CD, in the aerodynamic system's components;
    /// `None` for a cylindrical or spherical CD (its axes turn with the point).
    pub fn to_aero(&self, v: [f64; 3], reference: &Reference) -> Option<[f64; 3]> {
        (self.displacement_frame.kind == Kind::Rectangular).then(|| {
            reference
                .frame
                .vector_from_basic(self.displacement_frame.vector_to_basic(v))
        })
    }
}

fn set1(deck: &Deck, sid: i64, card: &Card, field: usize) -> Result<Vec<i64>, DeckError> {
    if let Some(s) = deck
        .cards("SET1")
        .find(|s| s.int(0, "SID").ok() == Some(sid))
    {
        return s.int_list(1, "G");
    }
    if deck
        .cards("SET2")
        .any(|s| s.int(0, "SID").ok() == Some(sid))
    {
        return Err(card.field_error(
            field,
            format!("SETG: SET2 {sid}: doublet reads SET1 lists of grids"),
        ));
    }
    Err(card.field_error(field, format!("SETG: SET1 {sid} is not in the deck")))
}

/// The SPLINE1/SPLINE2 of the deck against its panels.
pub fn splines(
    deck: &Deck,
    panels: &[Panel],
    warnings: &mut Vec<Warning>,
) -> Result<Splines, DeckError> {
    for name in [
        "SPLINE3", "SPLINE4", "SPLINE5", "SPLINE6", "SPLINE7", "SPLRELX",
    ] {
        if let Some(c) = deck.cards(name).next() {
            return Err(c.error(format!("{name}: doublet reads SPLINE1 (and SPLINE2) only")));
        }
    }
    let mut out = Splines::default();
    let mut sets: Vec<(Vec<i64>, String)> = Vec::new();
    for card in deck.cards("SPLINE1").chain(deck.cards("SPLINE2")) {
        let caero = card.int(1, "CAERO")?;
        let Some(p) = panels.iter().position(|p| p.eid == caero) else {
            return Err(card.field_error(1, format!("CAERO: {caero} is not a CAERO1 of the deck")));
        };
        let panel = &panels[p];
        let (lo, hi) = panel.box_range();
        let (b1, b2) = (card.int_or(2, "BOX1", lo)?, card.int_or(3, "BOX2", hi)?);
        for (i, b) in [(2, b1), (3, b2)] {
            if !(lo..=hi).contains(&b) {
                return Err(card.field_error(
                    i,
                    format!("box {b} is not on {} (boxes {lo}..{hi})", panel.card),
                ));
            }
        }
        if (b1, b2) != (lo, hi) {
            warnings.push(Warning::on(
                card,
                format!(
                    "boxes {b1}..{b2} of {} ({lo}..{hi}): doublet splines whole surfaces, every \
                     box of it follows the structure",
                    panel.card
                ),
            ));
        }
        if card.name == "SPLINE2" {
            warnings.push(Warning::on(
                card,
                "a beam spline: doublet interpolates with the infinite plate spline instead",
            ));
        }
        let dz = card.real_or(5, "DZ", 0.0)?;
        if dz != 0.0 {
            warnings.push(Warning::on(
                card,
                format!(
                    "DZ = {dz} (smoothing) skipped: doublet's plate spline interpolates exactly"
                ),
            ));
        }
        let grids = set1(deck, card.int(4, "SETG")?, card, 4)?;
        if !out.panels.contains(&p) {
            out.panels.push(p);
        }
        out.grids.extend(&grids);
        out.sources.push(card.describe());
        sets.push((grids, card.describe()));
    }
    if let Some((first, name)) = sets.first()
        && let Some((_, other)) = sets.iter().find(|(s, _)| {
            let (mut a, mut b) = (s.clone(), first.clone());
            a.sort();
            b.sort();
            a != b
        })
    {
        warnings.push(Warning {
            location: None,
            card: "SET1".into(),
            message: format!(
                "{name} and {other} spline from different grids: doublet fits one spline through \
                 all of them"
            ),
        });
    }
    out.grids.sort();
    out.grids.dedup();
    out.panels.sort();
    Ok(out)
}
