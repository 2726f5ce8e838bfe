"""pyNastran as the independent reader of a deck written by the Nastran import test
(tests/suite/nastran_import.rs): the box corners of every CAERO1 as pyNastran reads them.

    python nastran_box_corners.py DECK.bdf OUT.json

OUT.json: {"refc": AERO REFC, "boxes": {box id: [[x, y, z] x 4]}} (CAERO1.panel_points_elements
after cross_reference: element i is box EID + i).
"""

import json
import sys

from pyNastran.bdf.bdf import read_bdf


def main():
    model = read_bdf(sys.argv[1], debug=None, xref=True)
    boxes = {}
    for eid, caero in sorted(model.caeros.items()):
        points, elements = caero.panel_points_elements()
        for i, element in enumerate(elements):
            boxes[str(eid + i)] = [[float(v) for v in points[j]] for j in element]
    with open(sys.argv[2], "w") as f:
        json.dump({"refc": model.aero.cref, "boxes": boxes}, f)
    print(f"nastran_box_corners: {len(boxes)} boxes of {sys.argv[1]}")


if __name__ == "__main__":
    main()
