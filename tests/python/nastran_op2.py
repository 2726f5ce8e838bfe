"""Writes an OP2 file of normal modes with pyNastran's OP2 writer, for the test of
tools/op2_modes.py (tests/suite/nastran_import.rs): no Nastran runs on the test machine.

    python nastran_op2.py MODES.json OUT.op2

MODES.json: {"grids": [id, ..], "eigenvalues": [λ, ..], "vectors": [[[T1, T2, T3, R1, R2,
R3] per grid] per mode]}. The eigenvectors go to table OUGV1 with Nastran's table code 7
(eigenvector; pyNastran's add_modal_case leaves the displacement code 1, and the file would
read back as displacements), in single precision as Nastran writes them. (pyNastran 1.4.1's
writer skips the LAMA eigenvalue table, so the generalized masses op2_modes.py prints from
it are not tested.)
"""

import json
import math
import sys

import numpy as np
from pyNastran.op2.op2 import OP2
from pyNastran.op2.tables.oug.oug_eigenvectors import RealEigenvectorArray


def main():
    spec = json.loads(open(sys.argv[1]).read())
    grids = np.array([[g, 1] for g in spec["grids"]])  # 1: GRID
    data = np.array(spec["vectors"], dtype="float32")
    eig = np.array(spec["eigenvalues"])
    modes = np.arange(1, len(eig) + 1)
    cycles = np.sqrt(np.abs(eig)) / (2 * math.pi)
    ev = RealEigenvectorArray.add_modal_case("OUGV1", grids, data, 1, modes, eig, cycles)
    ev.table_code = 7
    ev.data_code["table_code"] = 7
    op2 = OP2(debug=None, mode="msc")
    op2.eigenvectors[1] = ev
    op2.write_op2(sys.argv[2], nastran_format="msc")
    print(f"nastran_op2: wrote {len(eig)} modes at {len(grids)} grids to {sys.argv[2]}")


if __name__ == "__main__":
    main()
