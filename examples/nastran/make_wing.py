"""Writes the example deck and punch file of examples/nastran/ (plain Python, no packages):

    python3 examples/nastran/make_wing.py [OUT_DIR]   # default: beside this script

wing.bdf: executive and case control of a SOL 145 run, then the bulk data: AERO (REFC, RHOREF,
SYMXZ = 1: a half model on a reflection plane), AEROS (RCSID at the elastic axis), CAERO1 +
PAERO1 (the Goland wing's planform: 6.096 m semispan, 1.8288 m chord, 6 x 20 boxes), SPLINE1
+ SET1, MKAERO1, FLFACT and FLUTTER (PK), EIGRL, and `INCLUDE 'wing_grids.bdf'` (the GRIDs).

wing.pch: a punch file of two modes at those grids, made here (no Nastran run): the first
bending mode of a uniform clamped-free beam and the first torsion mode about the elastic axis
(33 % chord), each of unit generalized mass with Goland's 35.71 kg/m and 8.64 kg m (about the
elastic axis) and Goland's uncoupled 48.15 and 95.77 rad/s, coupled by the centre of gravity
at 43 % chord (a two-term Galerkin model: K v = λ M v on these two shapes, v mass-normalised,
as Nastran's modes are). An illustration of the workflow, not the beam of
scenarios/goland_flutter.toml.
"""

import math
import sys
from pathlib import Path

HERE = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent
SEMISPAN, CHORD, X_EA = 6.096, 1.8288, 0.33 * 1.8288
MASS, INERTIA = 35.71, 8.64
X_THETA = (0.43 - 0.33) * CHORD  # cg aft of the elastic axis
OMEGA = (48.15, 95.77)
XS = (0.0, X_EA, CHORD)
YS = [SEMISPAN * i / 10 for i in range(11)]


def grids():
    """(id, x, y) in ascending id."""
    return [(101 + 3 * j + i, x, y) for j, y in enumerate(YS) for i, x in enumerate(XS)]


def bending(xi):
    """First clamped-free beam mode, normalised so that the integral of phi^2 over [0, 1] is 1."""
    b, s = 1.875104069, 0.734095514
    return (math.cosh(b * xi) - math.cos(b * xi) - s * (math.sinh(b * xi) - math.sin(b * xi)))


def bending_slope(xi):
    b, s = 1.875104069, 0.734095514
    return b * (math.sinh(b * xi) + math.sin(b * xi) - s * (math.cosh(b * xi) - math.cos(b * xi)))


def coupled():
    """Eigenvalues and mass-normalised eigenvectors of K v = λ M v on the two shapes:
    M = [[1, m12], [m12, 1]], m12 = -∫ m x_θ w θ dy (the kinetic energy of h = w - (x - x_ea) θ),
    K = diag(ω1², ω2²)."""
    n = 2000
    a = 1.0 / math.sqrt(MASS * SEMISPAN)
    c = math.sqrt(2.0 / (INERTIA * SEMISPAN))
    m12 = -sum(MASS * X_THETA * a * bending((i + 0.5) / n) * c * math.sin(math.pi * (i + 0.5) / n / 2)
               for i in range(n)) * SEMISPAN / n
    k1, k2 = OMEGA[0] ** 2, OMEGA[1] ** 2
    # det(K - λ M) = 0: (1 - m12²) λ² - (k1 + k2) λ + k1 k2 = 0.
    qa, qb, qc = 1 - m12 * m12, -(k1 + k2), k1 * k2
    out = []
    for lam in sorted(((-qb - s * math.sqrt(qb * qb - 4 * qa * qc)) / (2 * qa)) for s in (1, -1)):
        v = (lam * m12, k1 - lam)  # a null vector of the first row
        norm = math.sqrt(v[0] ** 2 + 2 * m12 * v[0] * v[1] + v[1] ** 2)
        out.append((lam, (v[0] / norm, v[1] / norm)))
    return out


def shapes(x, y):
    """(T1, T2, T3, R1, R2, R3) of the two uncoupled shapes at (x, y)."""
    xi = y / SEMISPAN
    a = 1.0 / math.sqrt(MASS * SEMISPAN)  # unit generalized mass
    c = math.sqrt(2.0 / (INERTIA * SEMISPAN))
    theta = c * math.sin(math.pi * xi / 2)  # nose up about +y
    dtheta = c * math.pi / (2 * SEMISPAN) * math.cos(math.pi * xi / 2)
    one = (0.0, 0.0, a * bending(xi), a * bending_slope(xi) / SEMISPAN, 0.0, 0.0)
    two = (0.0, 0.0, -(x - X_EA) * theta, -(x - X_EA) * dtheta, theta, 0.0)
    return one, two


def small(name, fields):
    """One small-field card: 8 columns a field, 8 data fields a line."""
    lines = []
    for k in range(0, max(len(fields), 1), 8):
        head = name if k == 0 else ""
        lines.append(f"{head:<8}" + "".join(f"{f:<8}" for f in fields[k:k + 8]))
    return "\n".join(l.rstrip() for l in lines) + "\n"


def e13(v):
    return f"{v:.6E}"


def main():
    deck = "\n".join([
        "$ The Goland wing planform with two illustrative modes (examples/nastran/make_wing.py)",
        "SOL 145",
        "CEND",
        "TITLE = GOLAND WING PLANFORM, TWO MODES",
        "METHOD = 1",
        "FMETHOD = 30",
        "SPC = 1",
        "DISP(PUNCH) = ALL",
        "BEGIN BULK",
        "$ AERO ACSID VELOCITY REFC RHOREF SYMXZ",
        "",
    ])
    deck += small("AERO", ["0", "", "1.8288", "1.02", "1"])
    deck += "$ AEROS ACSID RCSID REFC REFB REFS SYMXZ: RCSID 9 at the elastic axis\n"
    deck += small("AEROS", ["0", "9", "1.8288", "12.192", "11.149", "1"])
    deck += "CORD2R,9,0,0.603504,0.,0.,0.603504,0.,1.\n,1.603504,0.,0.\n"
    deck += small("PAERO1", ["1"])
    deck += "$ CAERO1 EID PID CP NSPAN NCHORD LSPAN LCHORD IGID / X1 Y1 Z1 X12 X4 Y4 Z4 X43\n"
    deck += small("CAERO1", ["1001", "1", "0", "20", "6", "", "", "1",
                             "0.0", "0.0", "0.0", "1.8288", "0.0", "6.096", "0.0", "1.8288"])
    ids = [g[0] for g in grids()]
    deck += small("SET1", ["100", str(ids[0]), "THRU", str(ids[-1])])
    deck += small("SPLINE1", ["501", "1001", "1001", "1120", "100"])
    deck += "$ MKAERO1: Mach numbers, then reduced frequencies k = omega (REFC/2) / V\n"
    deck += small("MKAERO1", ["0.0", "", "", "", "", "", "", "",
                              ".01", ".05", ".1", ".2", ".3", ".5", ".7", "1."])
    deck += small("FLFACT", ["1", "1.0"])
    deck += small("FLFACT", ["2", "0.0"])
    deck += small("FLFACT", ["3", "100.", "THRU", "200.", "21"])
    deck += small("FLUTTER", ["30", "PK", "1", "2", "3"])
    deck += small("EIGRL", ["1", "", "", "2"])
    deck += "INCLUDE 'wing_grids.bdf'\nENDDATA\n"
    HERE.mkdir(parents=True, exist_ok=True)
    (HERE / "wing.bdf").write_text(deck)
    g = "$ The structural grid points of wing.bdf: leading edge, elastic axis, trailing edge\n"
    g += "".join(f"GRID,{i},,{x:.6f},{y:.6f},0.0\n" for i, x, y in grids())
    (HERE / "wing_grids.bdf").write_text(g)
    lines = []

    def line(text):
        lines.append(f"{text:<72}{len(lines) + 1:>8}")

    for text in ("$TITLE   = GOLAND WING PLANFORM, TWO MODES", "$SUBTITLE=", "$LABEL   ="):
        line(text)
    for m, (lam, mix) in enumerate(coupled()):
        for text in ("$EIGENVECTOR", "$REAL OUTPUT", "$SUBCASE ID =           1"):
            line(text)
        line(f"$EIGENVALUE = {e13(lam):>14}  MODE = {m + 1:>5}")
        for i, x, y in grids():
            one, two = shapes(x, y)
            v = [mix[0] * p + mix[1] * q for p, q in zip(one, two)]
            line(f"{i:>10}       G{e13(v[0]):>18}{e13(v[1]):>18}{e13(v[2]):>18}")
            line(f"-CONT-            {e13(v[3]):>18}{e13(v[4]):>18}{e13(v[5]):>18}")
    (HERE / "wing.pch").write_text("\n".join(lines) + "\n")
    omegas = ", ".join(f"{math.sqrt(lam):.2f}" for lam, _ in coupled())
    print(f"make_wing: wrote wing.bdf, wing_grids.bdf, wing.pch ({len(ids)} grids, {omegas} rad/s)")


if __name__ == "__main__":
    main()
