"""Writes Nastran decks with pyNastran, the independent writer and reader of the bulk data
tests (tests/suite/nastran_reader.rs), and what pyNastran reads back from each.

    python nastran_decks.py OUT_DIR

Writes OUT_DIR/small.bdf (pyNastran's 8-column writer), OUT_DIR/large.bdf (its 16-column
writer), OUT_DIR/free.bdf (comma-separated, from pyNastran's own print fields) and
OUT_DIR/expected.json: per card in deck order, the card name and the print fields pyNastran
wrote (None for a blank field), the same for the three decks. (pyNastran 1.4.1 does not read
back its own large-field MKAERO1: it drops the blank continuation line of the Mach numbers;
so the fields it wrote are the reference, not its reading.) Needs pyNastran, whose 1.4 line
wants numpy < 2: .ci/run gives it a venv of its own.
"""

import json
import sys
from pathlib import Path

from pyNastran.bdf.bdf import BDF
from pyNastran.bdf.field_writer_16 import print_card_16


def model():
    m = BDF(debug=None)
    m.add_aero(1.0, 2.0, 1.225, acsid=0)
    m.add_aeros(2.0, 8.0, 16.0, sym_xz=1)
    m.add_paero1(1)
    m.add_aefact(10, [0.0, 0.125, 0.5, 0.875, 1.0])
    m.add_aefact(11, [0.0, 0.3, 0.7, 1.0])
    m.add_caero1(1001, 1, 0, [0.0, 0.0, 0.0], 2.5, [2.8, 4.0, 0.0], 1.0, nspan=8, nchord=4)
    m.add_caero1(2001, 1, 0, [1.5, 0.0, 0.0], 1.0e-3, [1.625, 1.0e5, 0.0], 1.145e-7,
                 lspan=10, lchord=11)
    m.add_set1(100, [1, 2, 3, 4])
    m.add_spline1(501, 1001, 1001, 1032, 100)
    m.add_aesurf(1, "FLAP", 20, 600)
    m.add_aelist(600, [1001, 1002, 1003])
    m.add_mkaero1([0.0, 0.5], [0.001, 0.1, 0.5, 1.0, 2.0])
    m.add_flfact(1, [0.9, 1.0])
    m.add_flfact(2, [0.5])
    m.add_flfact(3, [100.0, 150.0, 200.0])
    m.add_flutter(30, "PK", 1, 2, 3)
    return m


def cards(bdf):
    """The cards in the order pyNastran writes them, as (name, print fields)."""
    out = []
    for group in (bdf.aero, bdf.aeros):
        if group is not None:
            out.append(group)
    for d in (bdf.paeros, bdf.aefacts, bdf.caeros, bdf.sets, bdf.splines, bdf.aesurf,
              bdf.aelists, bdf.flfacts, bdf.flutters):
        out.extend(d[k] for k in sorted(d))
    out.extend(bdf.mkaeros)
    return out


def fields(card):
    return [card.type, [f for f in card.repr_fields()[1:]]]


def main():
    out = Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    m = model()
    written = cards(m)
    (out / "small.bdf").write_text("".join(c.write_card(size=8) for c in written))
    (out / "large.bdf").write_text("".join(print_card_16(c.repr_fields()) for c in written))
    lines = []
    for c in written:
        f = ["" if v is None else str(v) for v in c.repr_fields()]
        lines.append(",".join(f))
    (out / "free.bdf").write_text("\n".join(lines) + "\n")
    (out / "expected.json").write_text(json.dumps([fields(c) for c in written], indent=1))
    print(f"nastran_decks: wrote {len(written)} cards in 3 formats to {out}")


if __name__ == "__main__":
    main()
