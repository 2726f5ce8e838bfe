//! A GAF's frequency sweep on an aircraft-size mesh (issue 24, item 2): every k factored in
//! double precision (`AeroModel::solve_double_precision`, the baseline), every k factored in
//! single precision and refined (`AeroModel::solve`, mixed precision alone) and
//! `AeroModel::solve_sweep` (GMRES preconditioned by an earlier k's f32 LU factors, factoring
//! only where that would cost more), side by side in one run, with the largest difference of
//! their pressures from the baseline's.
//!
//! `cargo bench --bench sweep` (plain timing, no criterion: one sweep takes minutes).
//! A rectangular AR 10 wing at M 0.5, both halves explicit (no symmetry, as a whole aircraft
//! solved in full), 16 reduced frequencies from 0 to 1.5, four right-hand sides (heave, pitch,
//! a vertical gust, an aileron). Size: DOUBLET_SWEEP_NCHORD x DOUBLET_SWEEP_NSPAN per half
//! (default 25 x 100: 5000 elements); DOUBLET_SWEEP_SPLIT_ONLY times one k's assembly and LU
//! alone.

use std::path::Path;
use std::time::Instant;

use doublet::aero::SweepStep;
use doublet::input::parse;
use doublet::pipeline::Case;

const KS: [f64; 16] = [
    0.0, 0.01, 0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 1.0, 1.2, 1.5,
];

fn env(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn case(nchord: usize, nspan: usize) -> Case {
    let half = |side: f64, name: &str| {
        format!(
            "[[surface]]\nname = \"{name}\"\nroot_le = [0.0, 0.0, 0.0]\nroot_chord = 2.0\n\
             tip_le = [0.0, {}, 0.0]\ntip_chord = 2.0\nnchord = {nchord}\nnspan = {nspan}\n",
            side * 10.0
        )
    };
    let text = format!(
        "[reference]\nsemichord = 1.0\n[flow]\nmach = 0.5\n{}{}\
         [[control_surface]]\nname = \"aileron\"\nsurface = \"right\"\nspan = [0.6, 0.9]\n\
         hinge_chord_fraction = 0.8\n\
         [aero]\nk = [0.3]\nmoment_axis_x = 0.5\n\
         [[aero.mode]]\nname = \"heave\"\nkind = \"heave\"\n\
         [[aero.mode]]\nname = \"pitch\"\nkind = \"pitch\"\naxis_x = 0.5\n\
         [[aero.mode]]\nname = \"gust\"\nkind = \"gust\"\nx_gust = 0.0\n\
         [[aero.mode]]\nname = \"aileron\"\nkind = \"control\"\nsurface = \"aileron\"\n",
        half(1.0, "right"),
        half(-1.0, "left")
    );
    parse(&text, Path::new("sweep_bench.toml")).expect("bench scenario")
}

fn main() {
    let (nchord, nspan) = (
        env("DOUBLET_SWEEP_NCHORD", 25),
        env("DOUBLET_SWEEP_NSPAN", 100),
    );
    let model = case(nchord, nspan).model;
    println!(
        "{} elements, {} k, {} right-hand sides",
        model.mesh.elements.len(),
        KS.len(),
        model.modes.len()
    );
    // One k's parts, for the split between assembly and factorisation.
    let start = Instant::now();
    let d = doublet::aero::aic::assemble(&model.mesh, model.mach, 0.5, model.reduction);
    let assembly = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let single = doublet::aero::dense::SingleLuFactors::factor(&d);
    let factor_single = start.elapsed().as_secs_f64();
    drop(single);
    let start = Instant::now();
    let lu = doublet::aero::dense::LuFactors::factor(d);
    let factor = start.elapsed().as_secs_f64();
    drop(lu);
    println!("k 0.5: assembly {assembly:.2} s, LU f64 {factor:.2} s, LU f32 {factor_single:.2} s");
    if std::env::var("DOUBLET_SWEEP_SPLIT_ONLY").is_ok() {
        return;
    }
    let start = Instant::now();
    let mut swept = Vec::new();
    let steps = model.solve_sweep(&KS, |r| swept.push(r));
    let sweep_time = start.elapsed().as_secs_f64();
    // DOUBLET_SWEEP_ONLY: the sweep alone (no baseline, no comparison), while tuning it.
    if std::env::var("DOUBLET_SWEEP_ONLY").is_ok() {
        for step in &steps {
            println!("{step:?}");
        }
        println!("sweep {sweep_time:.2} s");
        return;
    }
    let start = Instant::now();
    let direct: Vec<_> = KS
        .iter()
        .map(|&k| model.solve_double_precision(k))
        .collect();
    let direct_time = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let mixed: Vec<_> = KS.iter().map(|&k| model.solve(k)).collect();
    let mixed_time = start.elapsed().as_secs_f64();
    let worst = |result: &doublet::aero::FrequencyResult, d: &doublet::aero::FrequencyResult| {
        let mut worst: f64 = 0.0;
        for (ps, pd) in result.pressure.iter().zip(&d.pressure) {
            let scale = pd.iter().map(|p| p.norm()).fold(0.0, f64::max).max(1e-300);
            let e = ps
                .iter()
                .zip(pd)
                .map(|(a, b)| (a - b).norm())
                .fold(0.0, f64::max);
            worst = worst.max(e / scale);
        }
        worst
    };
    for (((step, s), m), d) in steps.iter().zip(&swept).zip(&mixed).zip(&direct) {
        let how = match step {
            SweepStep::Factored {
                refinement_steps: Some(r),
                ..
            } => format!("LU32+{r}"),
            SweepStep::Factored { .. } => "LU".to_string(),
            SweepStep::Iterative { iterations, .. } => format!("GMRES {iterations}"),
        };
        println!(
            "k {:5.2}: {how:9} max |Δp - Δp_LU| / max |Δp_LU|: sweep {:.1e}, mixed {:.1e}",
            d.reduced_frequency,
            worst(s, d),
            worst(m, d)
        );
    }
    println!(
        "every k factored in f64 {direct_time:.2} s; every k factored in f32 and refined \
         {mixed_time:.2} s (ratio {:.2}); sweep {sweep_time:.2} s (ratio {:.2})",
        direct_time / mixed_time,
        direct_time / sweep_time
    );
}
