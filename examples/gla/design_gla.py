#!/usr/bin/env python3
"""Gust-load alleviation (GLA) for the BACT-like section: design, closed-loop run, plot.

    python3 examples/gla/design_gla.py --out DIR [--update-repo]

On the Python package (`pip install ./python`, `import doublet`):

1. Copies gla_open_loop.toml and gla_closed_loop.toml (next to this script) into DIR, so the
   repository is not written (the closed loop reads DIR/gla_gain.json).
2. Loads the open-loop state space: `doublet.load(DIR/gla_open_loop.toml).state_space()`
   (A, B, C, D, states, inputs, outputs, time_step: the run's model.json).
3. Runs the open loop (`case.run(out=DIR/open_loop)`, which also writes the run's files) and
   takes its CS-25 1-cos gust inputs (gust.w, gust.w_dot, gust.w_ddot) as the design load
   case.
4. Designs a static output feedback  command.flap = K [plunge_rate, pitch_rate]  (a velocity
   signal from an integrated accelerometer at the elastic axis and a rate gyro; the
   accelerations themselves have a direct command feedthrough here, through the flap's
   apparent-mass term of a second-order actuator, so `doublet` refuses them: algebraic loop).
   The loop is the one `doublet run` closes: sampled at the simulation step, u_k = K y(t_k)
   held over the step, i.e. x_{k+1} = (Phi + Gamma_c K C_s) x_k + Gamma_g g_k with Phi, Gamma
   the zero-order hold of (A, B) from python-control's c2d. The gain is the largest one the
   flap budget allows (peak flap deflection = --flap-limit-deg) in the direction of the gain
   plane that minimises the peak |root_bending_moment| of the design gust, with no continuous
   closed-loop eigenvalue to the right of the open loop's rightmost one (the slowest mode may
   not decay slower); a scan over 48 directions then a golden-section search, a root find on
   the gain magnitude along each direction. The sampled loop's spectral radius and the gain
   margin (the factor on K to instability, at least 2 required) are checked after.
5. Writes DIR/gla_gain.json (the [feedback] gain file) and DIR/gla_design.json (gain,
   closed-loop eigenvalues, margins, predicted peaks), runs the closed loop
   (`out=DIR/closed_loop`), and writes DIR/gla_root_bending_moment.svg (open vs closed-loop
   root bending moment, flap deflection) and DIR/gla_result.json (measured peaks, reduction).

--update-repo copies the gain to examples/gla/gla_gain.json and the plot to
docs/gla_root_bending_moment.svg. Needs numpy, control (python-control) and matplotlib.
"""

import argparse
import json
import math
import shutil
import sys
from pathlib import Path

import numpy as np
import control as ct

import doublet

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
SENSORS = ["plunge_rate", "pitch_rate"]
COMMAND = "command.flap"
GUST = ["gust.w", "gust.w_dot", "gust.w_ddot"]
RBM = "root_bending_moment"
FLAP = "flap.deflection"


def load_model(scenario):
    """The open-loop state space of the scenario (model.json's A, B, C, D and names)."""
    ss = doublet.load(scenario).state_space()
    return ss.A, ss.B, ss.C, ss.D, ss.states, ss.inputs, ss.outputs, float(ss.time_step)


def run(scenario, out):
    """The scenario's run as {signal: array} with "time" (timeseries.csv's columns); its files
    in `out`."""
    result = doublet.load(scenario).run(out=out)
    return {"time": result["time"], **result["inputs"], **result["outputs"]}


class Design:
    """The sampled closed loop of command.flap = K y_s on the open-loop model."""

    def __init__(self, A, B, C, D, inputs, outputs, dt, gust):
        self.A, self.B, self.C, self.D = A, B, C, D
        self.dt = dt
        self.sys = ct.ss(A, B, C, D)
        disc = ct.c2d(self.sys, dt, method="zoh")
        self.Phi, self.Gam = np.asarray(disc.A), np.asarray(disc.B)
        ic = inputs.index(COMMAND)
        ig = [inputs.index(g) for g in GUST]
        self.ic, self.ig = ic, ig
        self.Cs = C[[outputs.index(s) for s in SENSORS]]
        Ds = D[[outputs.index(s) for s in SENSORS]]
        if np.any(Ds[:, ic] != 0.0):
            sys.exit("design_gla: a fed-back output depends directly on the command (D != 0)")
        self.Dsg = Ds[:, ig]
        # Rows logged: root bending moment, flap deflection, flap command.
        ir, iflap = outputs.index(RBM), outputs.index(FLAP)
        self.Cr, self.Drg, self.Drc = C[ir], D[ir, ig], D[ir, ic]
        self.Cf, self.Dfg, self.Dfc = C[iflap], D[iflap, ig], D[iflap, ic]
        self.g = gust
        nz = np.nonzero(np.any(gust != 0.0, axis=1))[0]
        self.k0, self.k1 = int(nz[0]), int(nz[-1]) + 1  # x = 0 before k0, g = 0 from k1
        self.n = len(gust)
        self.evals = 0

    def loop(self, K):
        """Closed-loop discrete (P, Gg, Cy, Dy): y = [rbm, flap, command]."""
        K = np.asarray(K, dtype=float)
        Kx, Kg = K @ self.Cs, K @ self.Dsg
        gc = self.Gam[:, self.ic]
        P = self.Phi + np.outer(gc, Kx)
        Gg = self.Gam[:, self.ig] + np.outer(gc, Kg)
        Cy = np.vstack([self.Cr + self.Drc * Kx, self.Cf + self.Dfc * Kx, Kx])
        Dy = np.vstack([self.Drg + self.Drc * Kg, self.Dfg + self.Dfc * Kg, Kg])
        return P, Gg, Cy, Dy

    def simulate(self, K, block=64):
        """[rbm, flap, command] over the log's time steps: steps through the gust, then the
        free decay in blocks of `block` steps (exact: powers of the closed-loop matrix)."""
        self.evals += 1
        P, Gg, Cy, Dy = self.loop(K)
        y = np.zeros((3, self.n))
        x = np.zeros(P.shape[0])
        for k in range(self.k0, self.k1):
            y[:, k] = Cy @ x + Dy @ self.g[k]
            x = P @ x + Gg @ self.g[k]
        rows = [Cy]
        for _ in range(block - 1):
            rows.append(rows[-1] @ P)
        M = np.vstack(rows)  # (3 block) x n: Cy P^j
        Pb = np.linalg.matrix_power(P, block)
        for k in range(self.k1, self.n, block):
            m = min(block, self.n - k)
            y[:, k:k + m] = (M @ x).reshape(block, 3).T[:, :m]
            x = Pb @ x
        return y

    def simulate_plain(self, K):
        """The same loop step by step with python-control's forced_response (a check)."""
        P, Gg, Cy, Dy = self.loop(K)
        sysd = ct.ss(P, Gg, Cy, Dy, self.dt)
        r = ct.forced_response(sysd, U=self.g.T)
        return np.asarray(r.outputs)

    def continuous_max_re(self, K):
        Acl = self.A + np.outer(self.B[:, self.ic], np.asarray(K) @ self.Cs)
        return float(np.max(np.linalg.eigvals(Acl).real))

    def discrete_radius(self, K):
        return float(np.max(np.abs(np.linalg.eigvals(self.loop(K)[0]))))

    def gain_margin(self, K, upper=1000.0):
        """Largest s with K -> s K still stable (continuous and sampled), s >= 1."""
        stable = lambda s: (self.continuous_max_re(s * np.asarray(K)) < 0.0
                            and self.discrete_radius(s * np.asarray(K)) < 1.0)
        if stable(upper):
            return math.inf
        lo, hi = 1.0, upper
        for _ in range(60):
            mid = math.sqrt(lo * hi)
            lo, hi = (mid, hi) if stable(mid) else (lo, mid)
        return lo


def illinois(f, lo, hi, flo, fhi, rtol):
    """A root of f in [lo, hi] with f(lo) < 0 < f(hi) (regula falsi, Illinois variant)."""
    side = 0
    for _ in range(200):
        x = (lo * fhi - hi * flo) / (fhi - flo)
        if not lo < x < hi:
            x = 0.5 * (lo + hi)
        fx = f(x)
        if fx <= 0.0:
            lo, flo = x, fx
            if side == -1:
                fhi *= 0.5
            side = -1
        else:
            hi, fhi = x, fx
            if side == 1:
                flo *= 0.5
            side = 1
        if hi - lo <= rtol * hi:
            break
    return lo  # the feasible end


def design(d, flap_limit, re_bound, scale):
    """Direction phi in the (scaled) gain plane, magnitude at the first constraint."""

    def gain(r, phi):
        return r * np.array([math.cos(phi), math.sin(phi)]) / scale

    def constraint(K):
        y = d.simulate(K)
        flap = np.max(np.abs(y[1]))
        if not np.isfinite(flap):
            return math.inf, y
        re = d.continuous_max_re(K)
        return max(flap / flap_limit - 1.0, (re - re_bound) / abs(re_bound)), y

    def edge(phi, rtol):
        """The largest feasible magnitude (f(0) = 0 when the decay-rate bound is the open
        loop's: then any step that slows the slowest mode gives r = 0)."""
        f = lambda r: constraint(gain(r, phi))[0]
        lo, flo, hi = 0.0, f(0.0), 0.25
        fhi = f(hi)
        while fhi <= 0.0 and hi < 64.0:
            lo, flo, hi = hi, fhi, 2.0 * hi
            fhi = f(hi)
        if fhi <= 0.0:
            return hi
        return illinois(f, lo, hi, flo, min(fhi, 1e6), rtol)

    def peak(phi, rtol):
        r = edge(phi, rtol)
        y = d.simulate(gain(r, phi))
        return float(np.max(np.abs(y[0]))), r

    n_dir = 48
    phis = [-math.pi + 2 * math.pi * i / n_dir for i in range(n_dir)]
    scan = [peak(p, 1e-4)[0] for p in phis]
    i = int(np.argmin(scan))
    # Golden section on [phi_i - step, phi_i + step] with the magnitude found to 1e-12.
    step = 2 * math.pi / n_dir
    a, b = phis[i] - step, phis[i] + step
    gr = (math.sqrt(5.0) - 1.0) / 2.0
    c, e = b - gr * (b - a), a + gr * (b - a)
    fc, fe = peak(c, 1e-12)[0], peak(e, 1e-12)[0]
    while b - a > 1e-9:
        if fc < fe:
            b, e, fe = e, c, fc
            c = b - gr * (b - a)
            fc = peak(c, 1e-12)[0]
        else:
            a, c, fc = c, e, fe
            e = a + gr * (b - a)
            fe = peak(e, 1e-12)[0]
    phi = 0.5 * (a + b)
    pk, r = peak(phi, 1e-12)
    return gain(r, phi), {"direction_deg": math.degrees(phi), "magnitude": r,
                          "scan_directions": n_dir,
                          "scan_best_peak": scan[i], "scan_worst_peak": max(scan)}


def modes(a):
    """Frequency (Hz) and damping ratio of the oscillatory modes below 20 Hz."""
    out = []
    for lam in np.linalg.eigvals(a):
        wn = abs(lam)
        if lam.imag > 1e-9 and wn / (2 * math.pi) < 20.0:
            out.append({"frequency_hz": wn / (2 * math.pi), "damping_ratio": -lam.real / wn,
                        "real_part": lam.real})
    return sorted(out, key=lambda m: m["frequency_hz"])


def plot(path, ol, cl, res, flap_limit_deg):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams["svg.hashsalt"] = "doublet-gla"  # reproducible SVG ids
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7.5, 6.0), sharex=True,
                                   gridspec_kw={"height_ratios": [3, 2]})
    t = ol["time"]
    ax1.plot(t, ol[RBM], color="tab:blue",
             label=f"open loop, peak {res['open_loop_peak_rbm']:.1f} N m")
    ax1.plot(cl["time"], cl[RBM], color="tab:orange",
             label=f"closed loop (GLA), peak {res['closed_loop_peak_rbm']:.1f} N m "
                   f"(-{res['reduction_percent']:.1f} %)")
    ax1.axhline(0.0, color="0.6", lw=0.6)
    ax1.set_ylabel("root bending moment (N m)")
    ax1.set_title("BACT-like section, CS-25 1-cos gust H = 9 m, M = 0.3 at 3000 m")
    ax1.legend(loc="upper right", fontsize=8)
    ax1.grid(alpha=0.3)
    ax2.plot(cl["time"], np.degrees(cl[FLAP]), color="tab:orange",
             label=f"flap deflection (closed loop), peak {res['closed_loop_peak_flap_deg']:.2f} deg")
    ax2.plot(cl["time"], np.degrees(cl[COMMAND]), color="tab:green", ls="--", lw=0.9,
             label="flap command K [plunge_rate, pitch_rate]")
    for s in (-1, 1):
        ax2.axhline(s * flap_limit_deg, color="0.5", ls=":", lw=0.8)
    ax2.set_xlabel("time (s)")
    ax2.set_ylabel("flap (deg, TE down +)")
    ax2.legend(loc="lower right", fontsize=8)
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, format="svg", metadata={"Date": None})
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True, help="output folder (created)")
    ap.add_argument("--flap-limit-deg", type=float, default=10.0,
                    help="peak flap deflection allowed in the design gust (deg), default 10")
    ap.add_argument("--update-repo", action="store_true",
                    help="copy the gain to examples/gla/ and the plot to docs/")
    args = ap.parse_args()
    out = Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    for f in ("gla_open_loop.toml", "gla_closed_loop.toml"):
        shutil.copyfile(HERE / f, out / f)
    flap_limit = math.radians(args.flap_limit_deg)

    A, B, C, D, states, inputs, outputs, dt = load_model(out / "gla_open_loop.toml")
    # Open loop: the baseline and the design gust.
    ol = run(out / "gla_open_loop.toml", out / "open_loop")
    if abs(float(ol["time"][1] - ol["time"][0]) - dt) > 1e-12:
        sys.exit("design_gla: the model's time_step differs from the run's step")
    gust = np.column_stack([ol[g] for g in GUST])
    d = Design(A, B, C, D, inputs, outputs, dt, gust)

    # The model reproduces the logged open loop (same model, same discretisation).
    y0 = d.simulate(np.zeros(len(SENSORS)))
    peak_ol_log = float(np.max(np.abs(ol[RBM])))
    replay = float(np.max(np.abs(y0[0] - ol[RBM])) / peak_ol_log)
    if replay > 1e-8:
        sys.exit(f"design_gla: the model does not reproduce the open-loop log ({replay:.3e})")

    re_open = d.continuous_max_re(np.zeros(len(SENSORS)))
    # No mode may decay slower than the open loop's slowest (the lightly damped pitch mode):
    # the GLA law must not erode the flutter margin it flies with.
    re_bound = re_open
    scale = np.array([np.max(np.abs(ol[s])) for s in SENSORS]) / flap_limit
    K, search = design(d, flap_limit, re_bound, scale)

    y = d.simulate(K)
    y_plain = d.simulate_plain(K)
    fast_err = float(np.max(np.abs(y - y_plain)) / np.max(np.abs(y_plain[0])))
    Acl = A + np.outer(B[:, d.ic], K @ d.Cs)
    re_cl = d.continuous_max_re(K)
    rho = d.discrete_radius(K)
    gm = d.gain_margin(K)
    if not (re_cl < 0.0 and rho < 1.0 and gm >= 2.0):
        sys.exit(f"design_gla: closed loop not robustly stable: max Re {re_cl}, |z| {rho}, "
                 f"gain margin {gm}")
    peak_ol, peak_cl = float(np.max(np.abs(y0[0]))), float(np.max(np.abs(y[0])))
    rms = lambda v: float(np.sqrt(np.mean(v ** 2)))
    gain = {"inputs": [COMMAND], "outputs": SENSORS, "K": [[float(k) for k in K]]}
    (out / "gla_gain.json").write_text(json.dumps(gain, indent=2) + "\n")
    report = {
        "law": "command.flap = K [plunge_rate, pitch_rate] (rad per m/s, rad per rad/s), "
               "sampled at the simulation step",
        "gain": gain,
        "model_source": "doublet.load(gla_open_loop.toml).state_space() (model.json)",
        "states": len(states),
        "time_step": dt,
        "design_case": "the open-loop run's CS-25 1-cos gust (gust.w, gust.w_dot, gust.w_ddot)",
        "flap_limit_deg": args.flap_limit_deg,
        "decay_rate_bound": re_bound,
        "search": search,
        "simulations": d.evals,
        "open_loop_replay_error": replay,
        "fast_vs_forced_response_error": fast_err,
        "open_loop_max_real_eigenvalue": re_open,
        "closed_loop_max_real_eigenvalue": re_cl,
        "closed_loop_discrete_spectral_radius": rho,
        "gain_margin_factor": gm,
        "gain_margin_db": 20 * math.log10(gm) if math.isfinite(gm) else None,
        "open_loop_modes": modes(A),
        "closed_loop_modes": modes(Acl),
        "predicted": {
            "open_loop_peak_rbm": peak_ol,
            "closed_loop_peak_rbm": peak_cl,
            "peak_reduction_percent": 100 * (1 - peak_cl / peak_ol),
            "open_loop_rms_rbm": rms(y0[0]),
            "closed_loop_rms_rbm": rms(y[0]),
            "rms_reduction_percent": 100 * (1 - rms(y[0]) / rms(y0[0])),
            "peak_flap_deg": math.degrees(float(np.max(np.abs(y[1])))),
            "peak_command_deg": math.degrees(float(np.max(np.abs(y[2])))),
        },
    }
    (out / "gla_design.json").write_text(json.dumps(report, indent=2) + "\n")

    # Closed loop with the gain just written next to the scenario.
    cl = run(out / "gla_closed_loop.toml", out / "closed_loop")
    summary = json.loads((out / "closed_loop" / "summary.json").read_text())
    i_ol, i_cl = int(np.argmax(np.abs(ol[RBM]))), int(np.argmax(np.abs(cl[RBM])))
    m_ol, m_cl = float(abs(ol[RBM][i_ol])), float(abs(cl[RBM][i_cl]))
    res = {
        "open_loop_peak_rbm": m_ol,
        "open_loop_peak_rbm_time": float(ol["time"][i_ol]),
        "closed_loop_peak_rbm": m_cl,
        "closed_loop_peak_rbm_time": float(cl["time"][i_cl]),
        "reduction_percent": 100 * (1 - m_cl / m_ol),
        "closed_loop_peak_flap_deg": math.degrees(float(np.max(np.abs(cl[FLAP])))),
        "closed_loop_peak_command_deg": math.degrees(float(np.max(np.abs(cl[COMMAND])))),
        "closed_loop_max_real_eigenvalue": summary["model"]["closed_loop_max_real_eigenvalue"],
        "closed_loop_discrete_spectral_radius": rho,
        "gain_margin_factor": gm,
        "predicted_vs_measured_rbm": float(np.max(np.abs(y[0] - cl[RBM])) / m_cl),
        "flap_limit_deg": args.flap_limit_deg,
        "gain": gain["K"][0],
        "sensors": SENSORS,
    }
    plot(out / "gla_root_bending_moment.svg", ol, cl, res, args.flap_limit_deg)
    (out / "gla_result.json").write_text(json.dumps(res, indent=2) + "\n")
    print(f"GLA: K = {gain['K'][0]} on {SENSORS}; peak |root bending moment| "
          f"{m_ol:.2f} -> {m_cl:.2f} N m ({res['reduction_percent']:.2f} % lower), "
          f"peak flap {res['closed_loop_peak_flap_deg']:.2f} deg, closed-loop max Re "
          f"{res['closed_loop_max_real_eigenvalue']:.4f} 1/s, gain margin {gm:.2f}x")
    print(f"wrote {out}")
    if args.update_repo:
        shutil.copyfile(out / "gla_gain.json", HERE / "gla_gain.json")
        (REPO / "docs").mkdir(exist_ok=True)
        shutil.copyfile(out / "gla_root_bending_moment.svg", REPO / "docs" / "gla_root_bending_moment.svg")
        print("updated examples/gla/gla_gain.json and docs/gla_root_bending_moment.svg")


if __name__ == "__main__":
    main()
