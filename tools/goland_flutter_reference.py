#!/usr/bin/env python3
"""Independent flutter reference for the Goland wing (half model with a symmetric image).

Computes the flutter speed and frequency of the Goland wing at Mach 0 with a chain that
shares nothing with the `doublet` crate:

* structure: a beam finite-element model written here (Euler-Bernoulli bending with
  Hermite cubics + St Venant torsion with linear elements, consistent mass with the
  bending-torsion coupling), clamped at the root, 4 lowest modes, mass-normalised;
* aerodynamics: DLR's PanelAero Doublet Lattice Method (``pip install panelaero``) on the
  wing WITH its image half (reflection plane y = 0, symmetric motion), and, as a second
  model, Theodorsen strip theory;
* flutter: a p-k method (Rodden & Johnson, MSC Nastran Aeroelastic Analysis User's Guide,
  sec. 2.6, eq. 2-115 "PK") and a k-method (V-g) as a cross-check.

It writes ``tests/data/goland_flutter_reference.json`` (path relative to the repository root).

Run from anywhere (about 8 min on 2 busy cores, 6 of them the 18x60 mesh)::

    python3 tools/goland_flutter_reference.py                    # all meshes, both densities
    python3 tools/goland_flutter_reference.py --meshes 6x20,9x30  # a subset (quick check)
    python3 tools/goland_flutter_reference.py --cache /tmp/goland_gaf.npz  # reuse / store the GAFs

Needs numpy, scipy and panelaero; imports the PanelAero aerogrid builder and the
Theodorsen function of tools/panelaero_reference.py (whose docstring documents PanelAero's
conventions, notes 1-7, used here unchanged).

Case (SI units)
---------------
Rectangular cantilever, semispan L = 6.096 m, chord c = 1.8288 m (semichord b = 0.9144 m),
leading edge x = 0, root y = 0, tip y = L; image half y in [-L, 0].  Elastic axis (EA) at
33 % chord, x_ea = 0.603504 m, unswept; centre of gravity at 43 % chord, e = 0.18288 m aft of
the EA.  m = 35.71 kg/m, I_ea = 8.64 kg m (about the EA), EI = 9.77e6 N m^2,
GJ = 0.988e6 N m^2.  20 elements.  rho = 1.02 kg/m^3 (primary) and 1.225 kg/m^3.

Conventions
-----------
* Beam dofs per node (w, dw/dy, theta): w = EA deflection, up; theta = twist, nose up.
  A section point at chord position x moves h(x, y) = w(y) - (x - x_ea) theta(y).
  Kinetic energy 1/2 int(m w'^2 - 2 m e w' theta' + I_ea theta'^2) dy (dots = d/dt) gives
  the coupling term -m e of the consistent mass matrix.
* Time dependence exp(+i omega t); reduced frequency k = omega b / U (b = 0.9144 m).
  PanelAero takes k_PA = omega / U in inverse grid units (metres here): k_PA = k / b
  (panelaero_reference.py, note 1).
* Mode shapes at the aerodynamic points are the exact FE interpolation (no spline),
  evaluated at |y| on the image half (symmetric motion).  PanelAero onset normalwash at
  the 3/4-chord points (offset_j): wj = -(dh/dx + i k_PA h) = theta - i k_PA h
  (panelaero_reference.py, note 3); dcp = (p_lower - p_upper)/q_dyn, lift positive (note 4).
* Half-model generalized aerodynamic forces (GAF): the structure is ONE half, so
  Q_ij(k) = sum over the panels with y > 0 of dcp_j A_p h_i(1/4-chord load point offset_l),
  [m^2 per unit modal amplitude], dcp_j solved on the full wing (both halves); the
  generalized force on mode i is q_dyn * Q_ij * eta_j, q_dyn = rho U^2 / 2.
  The full-wing problem is folded by symmetry: A_sym = A_RR + A_RL P (P maps each
  starboard panel to its mirror image), dcp_R = -A_sym^-1 wj_R, which equals the full
  2N solve with PanelAero's DLM.calc_Qjj (checked on the 6x20 mesh, printed and stored).
  PanelAero's own xz_symmetry option is not used (panelaero_reference.py, note 6).
* Equations of motion (mass-normalised modes): eta'' + diag(omega_n^2) eta = q_dyn Q(k) eta.
* p-k (Nastran PK): [I p^2 - (rho b U / 2) (Im Q / k) p + (K - q_dyn Re Q)] eta = 0 with
  k = Im(p) b / U, iterated per mode to convergence; damping g = 2 Re(p) / Im(p)
  (g > 0 unstable).  Flutter: lowest U where a branch's g crosses zero upwards,
  root-found with brentq (xtol 1e-4 m/s).
* k-method (V-g): K (1 + i g) eta = omega^2 [I + rho b^2 Q(k) / (2 k^2)] eta, U = omega b / k;
  g is the structural damping needed for neutral oscillation (g > 0 unstable).  Flutter
  where g of a branch crosses zero, root-found in k.  At g = 0 both methods solve the same
  equation, so they must agree to the root-finding / branch-tracking tolerance.
* DLM GAFs are computed at the sampled k list (JSON "k") and interpolated with a cubic
  spline (scipy CubicSpline, not-a-knot) per matrix entry, real and imaginary parts;
  outside the list the end value is held (affects only the damping of modes 3-4 at low
  speed, not the flutter root, whose k lies in the densely sampled range).  As a check of
  the interpolation, PanelAero is re-run exactly at the p-k flutter k of rho = 1.02 for
  each mesh; the V-g damping g at that k and the implied speed error are stored
  ("exact_k_check").
* Strip theory: Theodorsen 2-D lift and moment about the EA per strip (a = -0.34,
  Theodorsen NACA 496 / Bisplinghoff, Ashley & Halfman 1955 eq. 5-308/5-309, written with
  h up), integrated over the span with Gauss quadrature on the same FE modes, evaluated
  directly at each k (no interpolation): Q_ij = int (L_j w_i + M_j theta_i) / q_dyn dy.

JSON layout
-----------
{"source": {generator, command, date, python/numpy/scipy/panelaero versions},
 "case": {every input above, units in the key names},
 "k": [sampled reduced frequencies k = omega b / U],
 "structure": {"frequencies_rad_s": [4], "node_y_m": [21],
               "modes_w": [4][21] (m), "modes_theta": [4][21] (rad), mass-normalised},
 "dlm": [{"mesh": [nchord, nspan per half], "density": rho, "flutter_speed": U_F (m/s TAS),
          "flutter_frequency": omega_F (rad/s), "flutter_k": .., "k_method_speed": ..,
          "k_method_frequency": .., "gaf_seconds": wall time of the mesh's GAFs}, ...],
 "exact_k_check": [{"mesh", "density", "k", "g", "frequency", "speed_error_estimate_m_s"}]
   (V-g damping with an exact PanelAero GAF at the p-k flutter k, and the resulting
   first-order error of the interpolated flutter speed, -g (dU/dg) along the V-g branch),
 "strip_theory": [{"density", "flutter_speed", "flutter_frequency", "flutter_k",
                   "k_method_speed", "k_method_frequency"}],
 "gaf": [{"mesh", "Q_re": [nk][4][4], "Q_im": [nk][4][4]}]   (m^2, half model, at "k"),
 "checks": {...}}
"""

import argparse
import copy
import datetime
import json
import math
import os
import sys
import time

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.linalg import eig, eigh
from scipy.optimize import brentq

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from panelaero_reference import build_aerogrid, theodorsen_C  # noqa: E402  (same conventions)
from panelaero import DLM, VLM  # noqa: E402

try:
    from importlib.metadata import version as _pkg_version
except ImportError:  # pragma: no cover
    _pkg_version = None

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_OUT = os.path.join(ROOT, "tests", "data", "goland_flutter_reference.json")

# --- Goland wing (SI) ---------------------------------------------------------------------
SEMISPAN = 6.096
CHORD = 1.8288
B = 0.5 * CHORD                 # semichord, reference length of k
X_EA = 0.33 * CHORD             # 0.603504 m
E_CG = 0.10 * CHORD             # cg 43 % chord: 0.18288 m aft of the EA
MASS = 35.71                    # kg/m
I_EA = 8.64                     # kg m, about the EA
EI = 9.77e6                     # N m^2
GJ = 0.988e6                    # N m^2
N_ELEM = 20
N_MODES = 4
MACH = 0.0
DENSITIES = [1.02, 1.225]
A_THEO = (X_EA - B) / B         # Theodorsen's a = -0.34
MESHES = [(6, 20), (9, 30), (12, 40), (18, 60)]
# sampled k = omega b / U: dense around the flutter k (~0.37), sparse tail to 3 for modes 3-4
K_LIST = [0.0, 0.05, 0.1, 0.2, 0.3, 0.35, 0.4, 0.45, 0.5, 0.6, 0.8, 1.0, 1.5, 2.0, 3.0]
EXPECTED_OMEGA = [48.15, 95.77, 244.2, 348.1]
V_SWEEP = np.arange(60.0, 260.0 + 1e-9, 2.0)   # p-k airspeed sweep, m/s


# --------------------------------------------------------------------------------------
# beam finite elements
# --------------------------------------------------------------------------------------
GAUSS_XI, GAUSS_W = np.polynomial.legendre.leggauss(4)   # exact for the degree-6 products
GAUSS_XI = 0.5 * (GAUSS_XI + 1.0)                         # on [0, 1]
GAUSS_W = 0.5 * GAUSS_W


def shape(xi, le):
    """Element shape functions at xi in [0, 1] for the dofs (w1, w1', th1, w2, w2', th2):
    Hermite cubics for w (and their y-derivatives), linear for theta."""
    nw = np.array([1 - 3 * xi**2 + 2 * xi**3, le * (xi - 2 * xi**2 + xi**3), 0.0,
                   3 * xi**2 - 2 * xi**3, le * (-xi**2 + xi**3), 0.0])
    nw2 = np.array([(-6 + 12 * xi) / le**2, (-4 + 6 * xi) / le, 0.0,
                    (6 - 12 * xi) / le**2, (-2 + 6 * xi) / le, 0.0])   # d2/dy2
    nt = np.array([0.0, 0.0, 1 - xi, 0.0, 0.0, xi])
    nt1 = np.array([0.0, 0.0, -1.0, 0.0, 0.0, 1.0]) / le                # d/dy
    return nw, nw2, nt, nt1


def beam_matrices():
    le = SEMISPAN / N_ELEM
    ndof = 3 * (N_ELEM + 1)
    K = np.zeros((ndof, ndof))
    M = np.zeros((ndof, ndof))
    ke = np.zeros((6, 6))
    me = np.zeros((6, 6))
    for xi, wg in zip(GAUSS_XI, GAUSS_W):
        nw, nw2, nt, nt1 = shape(xi, le)
        ke += wg * le * (EI * np.outer(nw2, nw2) + GJ * np.outer(nt1, nt1))
        me += wg * le * (MASS * np.outer(nw, nw) + I_EA * np.outer(nt, nt)
                         - MASS * E_CG * (np.outer(nw, nt) + np.outer(nt, nw)))
    for e in range(N_ELEM):
        d = slice(3 * e, 3 * e + 6)
        K[d, d] += ke
        M[d, d] += me
    return K, M


def beam_modes():
    """Lowest N_MODES modes of the root-clamped beam, mass-normalised (phi^T M phi = I).
    Returns omega [rad/s] and phi [ndof, N_MODES] including the clamped root dofs (zeros)."""
    K, M = beam_matrices()
    free = slice(3, None)                      # clamp: w, w', theta of node 0
    w2, v = eigh(K[free, free], M[free, free])
    phi = np.zeros((K.shape[0], N_MODES))
    phi[3:] = v[:, :N_MODES]
    for i in range(N_MODES):                   # sign: the larger of tip w, tip theta*b positive
        tip = phi[-3:, i]
        ref = tip[0] if abs(tip[0]) >= abs(tip[2] * B) else tip[2]
        phi[:, i] *= np.sign(ref)
    return np.sqrt(w2[:N_MODES]), phi


def beam_eval(phi, y):
    """Exact FE interpolation of w(y) and theta(y) for each mode; y is clipped to [0, L].
    Returns arrays [len(y), N_MODES]."""
    le = SEMISPAN / N_ELEM
    y = np.clip(np.atleast_1d(np.asarray(y, float)), 0.0, SEMISPAN)
    w = np.zeros((len(y), phi.shape[1]))
    th = np.zeros_like(w)
    for n, yy in enumerate(y):
        e = min(int(yy / le), N_ELEM - 1)
        nw, _, nt, _ = shape(yy / le - e, le)
        q = phi[3 * e:3 * e + 6]
        w[n] = nw @ q
        th[n] = nt @ q
    return w, th


# --------------------------------------------------------------------------------------
# DLM generalized aerodynamic forces (PanelAero, full wing folded by symmetry)
# --------------------------------------------------------------------------------------
def wing_grid(nchord, nspan):
    """Full wing (both halves), all panels left to right with N = +z, metres."""
    return build_aerogrid([0.0, 0.0], CHORD, [0.0, SEMISPAN], CHORD, nchord, nspan)


class DlmGaf:
    """Half-model GAFs of the Goland modes on one mesh.  The steady VLM AIC is computed once;
    each k adds PanelAero's oscillatory DLM increment (as DLM.calc_Qjj does)."""

    def __init__(self, phi, nchord, nspan):
        self.ag = wing_grid(nchord, nspan)
        ag = self.ag
        yj = ag["offset_j"][:, 1]
        self.R = np.where(yj > 0.0)[0]
        # mirror partner of each starboard panel (same chordwise box, strip mirrored)
        pos = ag["offset_j"]
        self.mirror = np.array([int(np.argmin(np.sum((pos - pos[r] * [1, -1, 1]) ** 2, 1)))
                                for r in self.R])
        # modes at the collocation (3/4) and load (1/4) points, |y| for the image half
        wj, tj = beam_eval(phi, np.abs(yj))
        self.h_j = wj - (ag["offset_j"][:, 0:1] - X_EA) * tj      # [n, modes]
        self.th_j = tj                                            # dh/dx = -theta
        wl, tl = beam_eval(phi, np.abs(ag["offset_l"][:, 1]))
        self.h_l = wl - (ag["offset_l"][:, 0:1] - X_EA) * tl
        self.A = ag["A"]
        self.A_vlm = VLM.calc_Ajj(copy.deepcopy(ag), Ma=MACH)[0]

    def wj(self, k):
        # panelaero_reference.py note 3: wj = -(dh/dx + i k_PA h) = theta - i k_PA h
        return self.th_j - 1j * (k / B) * self.h_j

    def ajj(self, k):
        if k == 0.0:
            return self.A_vlm.astype(complex)
        return self.A_vlm + DLM.calc_Ajj(copy.deepcopy(self.ag), Ma=MACH, k=k / B, method="parabolic")

    def gaf_from_dcp(self, dcp_R):
        # Q_ij = sum_{y>0} h_i(load point) A dcp_j
        R = self.R
        return (self.h_l[R] * self.A[R, None]).T @ dcp_R

    def gaf(self, k, Ajj=None):
        Ajj = self.ajj(k) if Ajj is None else Ajj
        R = self.R
        A_sym = Ajj[np.ix_(R, R)] + Ajj[np.ix_(R, self.mirror)]   # symmetric image folded in
        dcp_R = -np.linalg.solve(A_sym, self.wj(k)[R])            # Qjj = -Ajj^-1 (note 3)
        return self.gaf_from_dcp(dcp_R)

    def gaf_full(self, k):
        """Reference path: the full 2N problem through PanelAero's DLM.calc_Qjj."""
        Qjj = DLM.calc_Qjj(copy.deepcopy(self.ag), Ma=MACH, k=k / B, method="parabolic")
        return self.gaf_from_dcp((Qjj @ self.wj(k))[self.R])


def spline_gaf(ks, Qs):
    """Cubic spline in k of each entry (re, im); end values held outside the sample range."""
    ks = np.asarray(ks)
    sp = CubicSpline(ks, np.asarray(Qs))

    def Q(k):
        return sp(min(max(k, ks[0]), ks[-1]))
    return Q


# --------------------------------------------------------------------------------------
# strip theory (Theodorsen, exp(+i omega t), h up, theta nose up, about the EA)
# --------------------------------------------------------------------------------------
def strip_gaf_factory(phi):
    le = SEMISPAN / N_ELEM
    ys = np.concatenate([(e + GAUSS_XI) * le for e in range(N_ELEM)])
    wq = np.tile(GAUSS_W * le, N_ELEM)
    w, th = beam_eval(phi, ys)
    a = A_THEO

    def Q(k):
        C = theodorsen_C(k) if k > 1e-9 else 1.0
        # Theodorsen with h_T = -w (down), alpha = theta, d/dt = i omega, omega = k U / b,
        # divided by q_dyn = rho U^2 / 2 (per unit span):
        circ = 4 * math.pi * C * (-1j * k * w + B * th + (0.5 - a) * 1j * k * B * th)
        L = 2 * math.pi * (k**2 * w + 1j * k * B * th + a * k**2 * B * th) + circ
        Mo = (2 * math.pi * (a * B * k**2 * w - (0.5 - a) * 1j * k * B**2 * th
                             + (1.0 / 8 + a**2) * k**2 * B**2 * th)
              + B * (a + 0.5) * circ)
        # Q_ij = int (L_j w_i + M_j theta_i) dy
        return (w * wq[:, None]).T @ L + (th * wq[:, None]).T @ Mo
    return Q


# --------------------------------------------------------------------------------------
# flutter solutions
# --------------------------------------------------------------------------------------
def pk_root(V, rho, Qfun, K, omega0, tol=1e-11, maxit=200):
    """Nastran PK for one branch at airspeed V, starting at omega0.  Returns (g, omega)."""
    n = K.shape[0]
    q = 0.5 * rho * V**2
    w = omega0
    for _ in range(maxit):
        k = max(w * B / V, 1e-6)
        Qk = Qfun(k)
        A = np.block([[np.zeros((n, n)), np.eye(n)],
                      [-(K - q * Qk.real), (rho * B * V / (2 * k)) * Qk.imag]])
        p = np.linalg.eigvals(A)
        p = p[p.imag > 1e-9]
        p = p[np.argmin(np.abs(p.imag - w))]
        if abs(p.imag - w) < tol * max(w, 1.0):
            w = p.imag
            break
        w = 0.5 * (w + p.imag) if _ > 50 else p.imag       # damp late oscillations
    return 2 * p.real / p.imag, p.imag


def pk_flutter(rho, Qfun, omega_n):
    K = np.diag(omega_n**2)
    omegas = list(omega_n)
    prev = None
    for V in V_SWEEP:
        res = [pk_root(V, rho, Qfun, K, w0) for w0 in omegas]
        if prev is not None:
            for i, ((g0, w0), (g1, _)) in enumerate(zip(prev, res)):
                if g0 <= 0.0 < g1:
                    V0 = V - (V_SWEEP[1] - V_SWEEP[0])
                    f = lambda v: pk_root(v, rho, Qfun, K, w0)[0]
                    Vf = brentq(f, V0, V, xtol=1e-5)
                    g, wf = pk_root(Vf, rho, Qfun, K, w0)
                    return {"speed": Vf, "frequency": wf, "k": wf * B / Vf, "branch": i}
        prev = res
        omegas = [w for _, w in res]
    return None


def vg_eigs(k, rho, Qfun, K):
    """k-method eigenvalues: lam = (1 + i g)/omega^2 -> (g, omega, V) per root."""
    Amat = np.eye(K.shape[0]) + rho * B**2 / (2 * k**2) * Qfun(k)
    lam = np.linalg.eigvals(np.linalg.solve(K, Amat))
    return lam


def k_flutter(rho, Qfun, omega_n, kmax=1.5, kmin=0.08, nk=600):
    K = np.diag(omega_n**2)
    ks = np.geomspace(kmax, kmin, nk)
    lam_prev = None
    best = None
    for k0, k1 in zip(ks[:-1], ks[1:]):
        lam0 = vg_eigs(k0, rho, Qfun, K) if lam_prev is None else lam_prev
        lam1_all = vg_eigs(k1, rho, Qfun, K)
        # track by nearest eigenvalue (relative)
        lam1 = np.array([lam1_all[np.argmin(np.abs(lam1_all - l) / abs(l))] for l in lam0])
        for l0, l1 in zip(lam0, lam1):
            g0, g1 = l0.imag / l0.real, l1.imag / l1.real
            if l0.real > 0 and l1.real > 0 and g0 <= 0.0 < g1:   # k decreasing = U increasing
                def g_of(k, ref=l0):
                    la = vg_eigs(k, rho, Qfun, K)
                    la = la[np.argmin(np.abs(la - ref) / abs(ref))]
                    return la.imag / la.real, la
                kf = brentq(lambda k: g_of(k)[0], k1, k0, xtol=1e-12)
                la = g_of(kf)[1]
                wf = 1.0 / math.sqrt(la.real)
                cand = {"speed": wf * B / kf, "frequency": wf, "k": kf}
                if best is None or cand["speed"] < best["speed"]:
                    best = cand
        lam_prev = lam1
    return best


def vg_at(k, rho, Qk, omega_n, omega_ref):
    """V-g root nearest omega_ref at one k with a given GAF matrix: (g, omega, V)."""
    K = np.diag(omega_n**2)
    lam = vg_eigs(k, rho, lambda _: Qk, K)
    lam = lam[lam.real > 0]
    om = 1.0 / np.sqrt(lam.real)
    i = int(np.argmin(np.abs(om - omega_ref)))
    return lam[i].imag / lam[i].real, om[i], om[i] * B / k


# --------------------------------------------------------------------------------------
def load_cache(path):
    if path and os.path.exists(path):
        d = np.load(path, allow_pickle=False)
        return {key: d[key] for key in d.files}
    return {}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=DEFAULT_OUT)
    ap.add_argument("--meshes", default=",".join(f"{a}x{b}" for a, b in MESHES),
                    help="comma-separated nchord x nspan-per-half list")
    ap.add_argument("--cache", default=None, help="npz file to reuse/store the DLM GAFs (optional)")
    args = ap.parse_args()
    meshes = [tuple(int(v) for v in s.split("x")) for s in args.meshes.split(",")]

    vers = {p: (_pkg_version(p) if _pkg_version else "unknown") for p in ("panelaero", "numpy", "scipy")}
    print("PanelAero {panelaero}, numpy {numpy}, scipy {scipy}".format(**vers))
    checks = {}

    # ---- structure
    omega_n, phi = beam_modes()
    print("natural frequencies [rad/s]:", " ".join(f"{w:.2f}" for w in omega_n),
          " expected ~", EXPECTED_OMEGA)
    freq_ok = all(abs(w / e - 1) < 2e-3 for w, e in zip(omega_n, EXPECTED_OMEGA))
    print(f"  [{'ok' if freq_ok else 'FAIL'}] within 0.2% of the expected values")
    checks["frequencies_within_0.2pct"] = bool(freq_ok)
    Mfull = beam_matrices()[1]
    orth = np.max(np.abs(phi.T @ Mfull @ phi - np.eye(N_MODES)))
    checks["mass_normalisation_error"] = float(orth)

    # ---- strip theory
    strip = []
    Qs_fun = strip_gaf_factory(phi)
    for rho in DENSITIES:
        pk = pk_flutter(rho, Qs_fun, omega_n)
        kk = k_flutter(rho, Qs_fun, omega_n)
        print(f"strip theory rho={rho}: p-k U_F = {pk['speed']:.3f} m/s, omega_F = {pk['frequency']:.3f} rad/s,"
              f" k_F = {pk['k']:.4f} (branch {pk['branch'] + 1}); k-method {kk['speed']:.3f} m/s,"
              f" {kk['frequency']:.3f} rad/s")
        strip.append({"density": rho, "flutter_speed": round(pk["speed"], 4),
                      "flutter_frequency": round(pk["frequency"], 4), "flutter_k": round(pk["k"], 6),
                      "k_method_speed": round(kk["speed"], 4), "k_method_frequency": round(kk["frequency"], 4)})

    # ---- DLM
    cache = load_cache(args.cache)
    dlm, gafs, exact = [], [], []
    for nc, ns in meshes:
        key = f"{nc}x{ns}"
        t0 = time.perf_counter()
        gen = DlmGaf(phi, nc, ns)
        if key in cache and np.allclose(cache[key + "_k"], K_LIST):
            Qk = cache[key]
            dt = float(cache[key + "_s"])
            print(f"mesh {key}: GAFs from cache {args.cache}")
        else:
            Qk = []
            for k in K_LIST:
                tk = time.perf_counter()
                Qk.append(gen.gaf(k))
                print(f"  mesh {key} ({gen.ag['n']} panels) k={k:5.2f}: {time.perf_counter() - tk:6.1f} s",
                      flush=True)
            Qk = np.array(Qk)
            dt = time.perf_counter() - t0
            cache.update({key: Qk, key + "_k": np.array(K_LIST), key + "_s": np.array(dt)})
            if args.cache:
                np.savez(args.cache, **cache)
        print(f"mesh {key}: {gen.ag['n']} panels, GAFs at {len(K_LIST)} k in {dt:.1f} s")
        if key == "6x20":
            kc = 0.4
            d = np.max(np.abs(gen.gaf(kc) - gen.gaf_full(kc))) / np.max(np.abs(Qk))
            print(f"  folded symmetric solve vs full 2N DLM.calc_Qjj at k={kc}: max |diff|/max|Q| = {d:.2e}")
            checks["fold_vs_full_6x20_k0.4"] = float(d)
            Qst = Qs_fun(kc)
            Qd = Qk[K_LIST.index(kc)]
            ratio = [complex(Qd[i, i] / Qst[i, i]) for i in range(N_MODES)]
            print("  DLM/strip diagonal GAF ratio at k=0.4:", " ".join(f"{r.real:.3f}{r.imag:+.3f}i" for r in ratio))
            checks["dlm_over_strip_diag_6x20_k0.4"] = [[r.real, r.imag] for r in ratio]
        gafs.append({"mesh": [nc, ns], "Q_re": Qk.real.tolist(), "Q_im": Qk.imag.tolist()})
        Qfun = spline_gaf(K_LIST, Qk)
        for rho in DENSITIES:
            pk = pk_flutter(rho, Qfun, omega_n)
            kk = k_flutter(rho, Qfun, omega_n)
            print(f"  DLM {key} rho={rho}: p-k U_F = {pk['speed']:.3f} m/s, omega_F = {pk['frequency']:.3f} rad/s,"
                  f" k_F = {pk['k']:.4f} (branch {pk['branch'] + 1}); k-method {kk['speed']:.3f} m/s,"
                  f" {kk['frequency']:.3f} rad/s", flush=True)
            dlm.append({"mesh": [nc, ns], "density": rho, "flutter_speed": round(pk["speed"], 4),
                        "flutter_frequency": round(pk["frequency"], 4), "flutter_k": round(pk["k"], 6),
                        "k_method_speed": round(kk["speed"], 4), "k_method_frequency": round(kk["frequency"], 4),
                        "gaf_seconds": round(dt, 1)})
            if rho == DENSITIES[0]:
                ekey = key + "_exact"
                if ekey in cache and abs(float(cache[ekey + "_k"]) - pk["k"]) < 1e-9:
                    Qe = cache[ekey]
                else:
                    Qe = gen.gaf(pk["k"])
                    cache.update({ekey: Qe, ekey + "_k": np.array(pk["k"])})
                    if args.cache:
                        np.savez(args.cache, **cache)
                g, w, V = vg_at(pk["k"], rho, Qe, omega_n, pk["frequency"])
                # first-order speed error of the interpolation: shift k by -g / (dg/dk) using the
                # slopes of the interpolated V-g branch, dU = (dU/dk) dk
                h = 1e-4
                gp, _, Vp = vg_at(pk["k"] + h, rho, Qfun(pk["k"] + h), omega_n, pk["frequency"])
                gm, _, Vm = vg_at(pk["k"] - h, rho, Qfun(pk["k"] - h), omega_n, pk["frequency"])
                dV = (Vp - Vm) / (gp - gm) * (-g)
                print(f"  exact PanelAero GAF at k_F={pk['k']:.5f}: V-g g = {g:+.2e}, omega = {w:.3f} rad/s"
                      f" -> flutter speed error of the k interpolation ~ {dV:+.4f} m/s")
                exact.append({"mesh": [nc, ns], "density": rho, "k": round(pk["k"], 6), "g": float(g),
                              "frequency": round(w, 4), "speed_error_estimate_m_s": float(dV)})

    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    doc = {
        "source": {"generator": "tools/goland_flutter_reference.py",
                   "command": "python3 " + " ".join([os.path.relpath(os.path.abspath(sys.argv[0]), ROOT)]
                                                    + sys.argv[1:]),
                   "date": now, "python": sys.version.split()[0], **vers,
                   "aerodynamics": "PanelAero DLM (parabolic kernel, Laschka), full wing folded by symmetry;"
                                   " Theodorsen strip theory",
                   "flutter": "p-k (Nastran PK, Rodden & Johnson) and k-method (V-g)"},
        "case": {"semispan_m": SEMISPAN, "chord_m": CHORD, "semichord_m": B, "leading_edge_x_m": 0.0,
                 "x_ea_m": X_EA, "cg_aft_of_ea_m": E_CG, "mass_per_length_kg_m": MASS,
                 "i_ea_kg_m": I_EA, "ei_n_m2": EI, "gj_n_m2": GJ, "n_elements": N_ELEM,
                 "n_modes": N_MODES, "mach": MACH, "densities_kg_m3": DENSITIES,
                 "theodorsen_a": A_THEO, "symmetry": "image half y<0, symmetric modes",
                 "gaf": "half model: Q_ij = sum_{y>0} dcp_j A h_i(load point), m^2; force = q_dyn Q",
                 "upwash_points": "offset_j (3/4 chord)", "load_points": "offset_l (1/4 chord)",
                 "k_definition": "omega b / U", "k_interpolation": "cubic spline per entry, end values held",
                 "pk_sweep_m_s": [float(V_SWEEP[0]), float(V_SWEEP[-1]), float(V_SWEEP[1] - V_SWEEP[0])]},
        "k": K_LIST,
        "structure": {"frequencies_rad_s": [round(float(w), 5) for w in omega_n],
                      "node_y_m": [round(i * SEMISPAN / N_ELEM, 6) for i in range(N_ELEM + 1)],
                      "modes_w": phi[0::3].T.tolist(), "modes_theta": phi[2::3].T.tolist()},
        "dlm": dlm,
        "exact_k_check": exact,
        "strip_theory": strip,
        "gaf": gafs,
        "checks": checks,
    }
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    print(f"wrote {args.out}")
    return 0 if freq_ok else 1


if __name__ == "__main__":
    sys.exit(main())
