"""The normal modes of a Nastran OP2 file as a punch file that `doublet import nastran --modes`
reads, for users who have the OP2 only (pyNastran reads it: pip install -r
tests/python/requirements-nastran.txt).

    python tools/op2_modes.py MODEL.op2 --out MODEL_modes.pch [--subcase N]

Writes the eigenvectors of the subcase (default: the first) in the punch format of the
Nastran Reference Guide ($EIGENVECTOR, $EIGENVALUE = lambda MODE = n, per grid `ID G T1 T2
T3` and `-CONT- R1 R2 R3`, in each grid's displacement system CD, as the OP2 holds them) and
prints the generalized masses of the eigenvalue table (LAMA), the `--generalized-masses` of
`doublet import nastran DECK --modes MODEL_modes.pch --out SCENARIO.toml`. The grid positions
and CD systems come from the deck, as for a punch file from Nastran itself.

Checked (tests/suite/nastran_import.rs; no Nastran on the test machine): an OP2 of known
modes written by pyNastran's OP2 writer (tests/python/nastran_op2.py) goes through this
script and `doublet import nastran --modes` to the modal CSV it was made from; write_punch()
alone too. pyNastran's writer skips the LAMA table, so the generalized masses printed from
it are untested.
"""

import argparse
import sys


def e13(v):
    """A real as E13.6 with a two-digit exponent: -1.234567E-03."""
    return f"{v:.6E}"


def write_punch(path, title, modes, eigenvalues, grids, vectors):
    """modes[m]: mode numbers; eigenvalues[m]: lambda = omega^2; grids[g]: grid ids;
    vectors[m][g]: (T1, T2, T3, R1, R2, R3)."""
    lines = []

    def line(text):
        lines.append(f"{text:<72}{len(lines) + 1:>8}")

    line(f"$TITLE   = {title}"[:72])
    line("$SUBTITLE=")
    line("$LABEL   =")
    for m, lam, vec in zip(modes, eigenvalues, vectors):
        line("$EIGENVECTOR")
        line("$REAL OUTPUT")
        line("$SUBCASE ID =           1")
        line(f"$EIGENVALUE = {e13(lam):>14}  MODE = {int(m):>5}")
        for gid, v in zip(grids, vec):
            line(f"{int(gid):>10}       G{e13(v[0]):>18}{e13(v[1]):>18}{e13(v[2]):>18}")
            line(f"-CONT-            {e13(v[3]):>18}{e13(v[4]):>18}{e13(v[5]):>18}")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def main(argv=None):
    p = argparse.ArgumentParser(prog="op2_modes.py", description=__doc__.split("\n\n")[0])
    p.add_argument("op2", help="the OP2 file of a SOL 103 or 145 run")
    p.add_argument("--out", required=True, help="the punch file to write")
    p.add_argument("--subcase", type=int, help="the subcase (default: the first)")
    a = p.parse_args(argv)
    from pyNastran.op2.op2 import read_op2  # here, so that --help needs no pyNastran

    op2 = read_op2(a.op2, debug=None)
    if not op2.eigenvectors:
        sys.exit(f"{a.op2}: no eigenvectors (request DISP = ALL or VECTOR = ALL in the run)")
    subcase = a.subcase if a.subcase is not None else sorted(op2.eigenvectors)[0]
    if subcase not in op2.eigenvectors:
        sys.exit(f"{a.op2}: no subcase {subcase}; it has {sorted(op2.eigenvectors)}")
    ev = op2.eigenvectors[subcase]
    if not ev.is_real:
        sys.exit(f"{a.op2}: complex eigenvectors; doublet reads real normal modes")
    grid = ev.node_gridtype[:, 1] == 1  # 1: a GRID (not a scalar point)
    grids = ev.node_gridtype[grid, 0]
    vectors = [ev.data[m][grid] for m in range(len(ev.modes))]
    write_punch(a.out, a.op2, ev.modes, ev.eigns, grids, vectors)
    masses = None
    for table in op2.eigenvalues.values():
        if len(table.mode) == len(ev.modes):
            masses = list(table.generalized_mass)
            break
    print(f"op2_modes: wrote {len(ev.modes)} modes at {len(grids)} grids to {a.out}")
    if masses is not None:
        print("generalized masses: --generalized-masses " + ",".join(repr(float(m)) for m in masses))


if __name__ == "__main__":
    main()
