"""Writes the decks of the Nastran import test (tests/suite/nastran_import.rs) with pyNastran,
the independent writer, and what pyNastran computes from them.

    python nastran_import_decks.py OUT_DIR

The model: two CAERO1 panels (one with NSPAN/NCHORD in the basic system, one with
LSPAN/LCHORD AEFACTs in a CORD2R turned 10 deg about z and moved), PAERO1, an AESURF over
boxes of the first (its hinge system on the boxes' leading edge) with its AELIST, SPLINE1 +
SET1 + GRIDs, AERO and AEROS (half model, SYMXZ = 1), MKAERO1, FLFACT and FLUTTER. Written
as OUT_DIR/small.bdf (pyNastran's 8-column writer), large.bdf (16-column) and free.bdf
(comma separated, from pyNastran's print fields), each with executive and case control
before BEGIN BULK. OUT_DIR/expected.json holds pyNastran's box corners of every CAERO1
(CAERO1.panel_points_elements after cross_reference: element i is box EID + i), by box id.
"""

import json
import sys
from pathlib import Path

from pyNastran.bdf.bdf import BDF
from pyNastran.bdf.field_writer_16 import print_card_16


def model():
    m = BDF(debug=None)
    m.add_aero(velocity=1.0, cref=0.8, rho_ref=1.225, acsid=0, sym_xz=1)
    m.add_aeros(0.8, 6.0, 4.5, acsid=0, rcsid=9, sym_xz=1)
    m.add_cord2r(9, [0.35, 0.0, 0.0], [0.35, 0.0, 1.0], [1.35, 0.0, 0.0])
    # CP of the second panel: origin (3.1, 0.25, 0), x turned atan(0.176) = 9.98 deg about z
    # (points that fit the 8-column fields unrounded).
    m.add_cord2r(5, [3.1, 0.25, 0.0], [3.1, 0.25, 1.0], [4.1, 0.426, 0.0])
    m.add_paero1(1)
    m.add_aefact(10, [0.0, 0.2, 0.45, 0.7, 1.0])
    m.add_aefact(11, [0.0, 0.3, 0.65, 1.0])
    # Wing: root chord 1.0 at the origin, tip chord 0.5 at (0.6, 3.0), 6 x 4 boxes.
    m.add_caero1(1001, 1, 1, [0.0, 0.0, 0.0], 1.0, [0.6, 3.0, 0.0], 0.5, nspan=6, nchord=4)
    # Tail in CP 5: from (0, 0) to (0.2, 1.2) in CP, chords 0.6 and 0.35.
    m.add_caero1(2001, 1, 1, [0.0, 0.0, 0.0], 0.6, [0.2, 1.2, 0.0], 0.35, cp=5,
                 lspan=10, lchord=11)
    # Flap: chordwise boxes 3 (of 0..3) on strips 2..4 of the wing: hinge at 75 % chord.
    boxes = [1001 + 4 * s + 3 for s in (2, 3, 4)]
    m.add_aelist(600, boxes)
    # The hinge line at 75 % chord runs from (0.825, 1.0) (span 2/6) along (0.1125, 1.5) per
    # 3/6 of span. Hinge system: origin on it, z up, x across it aft, so y (= z x x) along it.
    m.add_cord2r(20, [0.825, 1.0, 0.0], [0.825, 1.0, 1.0], [0.825 + 1.5, 1.0 - 0.1125, 0.0])
    m.add_aesurf(1, "FLAP", 20, 600)
    nids = []
    for i, (x, y) in enumerate([(0.1, 0.0), (0.9, 0.0), (0.3, 1.5), (1.0, 1.5), (0.7, 3.0),
                                (1.05, 3.0)]):
        m.add_grid(101 + i, [x, y, 0.0])
        nids.append(101 + i)
    m.add_set1(100, nids)
    m.add_spline1(501, 1001, 1001, 1024, 100)
    m.add_mkaero1([0.5, 0.7], [0.05, 0.1, 0.2, 0.4, 0.8])
    m.add_flfact(1, [1.0])
    m.add_flfact(2, [0.5])
    m.add_flfact(3, [50.0, 100.0, 150.0])
    m.add_flutter(30, "PK", 1, 2, 3)
    return m


def cards(bdf):
    out = [bdf.aero, bdf.aeros]
    for d in (bdf.coords, bdf.nodes, bdf.paeros, bdf.aefacts, bdf.caeros, bdf.aelists,
              bdf.aesurf, bdf.sets, bdf.splines, bdf.flfacts, bdf.flutters):
        out.extend(d[k] for k in sorted(d) if not (d is bdf.coords and k == 0))
    out.extend(bdf.mkaeros)
    return out


CONTROL = "SOL 145\nCEND\nTITLE = import test\nMETHOD = 1\nFMETHOD = 30\nBEGIN BULK\n"


def main():
    out = Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    m = model()
    written = cards(m)
    (out / "small.bdf").write_text(CONTROL + "".join(c.write_card(size=8) for c in written)
                                   + "ENDDATA\n")
    (out / "large.bdf").write_text(CONTROL + "".join(print_card_16(c.repr_fields())
                                                     for c in written) + "ENDDATA\n")
    lines = [",".join("" if v is None else str(v) for v in c.repr_fields()) for c in written]
    (out / "free.bdf").write_text(CONTROL + "\n".join(lines) + "\nENDDATA\n")
    m.cross_reference()
    boxes = {}
    for eid, caero in sorted(m.caeros.items()):
        points, elements = caero.panel_points_elements()
        for i, element in enumerate(elements):
            boxes[str(eid + i)] = [[float(v) for v in points[j]] for j in element]
    (out / "expected.json").write_text(json.dumps({"refc": 0.8, "boxes": boxes}, indent=1))
    print(f"nastran_import_decks: wrote {len(written)} cards and {len(boxes)} boxes to {out}")


if __name__ == "__main__":
    main()
