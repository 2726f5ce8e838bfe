//! Speed of one (M, k) solution: AIC assembly (Eq. 12), LU factorisation and solve (Eq. 15).
//!
//! `cargo bench --bench dpm`. Two 1600-element wings solved without symmetry (two explicit
//! halves, so the LU is 1600 x 1600): the contract's swept tapered wing (kρ <= 10, the
//! kernel's series regime) and an aspect ratio 10 wing at k = 1 (kρ up to 20, so the
//! large-argument evaluation of B is exercised too). The baseline in the same run is faer's
//! high-level LU with its own rayon parallelism (see src/aero/dense.rs for why doublet
//! factors sequentially). The total is benched last, after the parallel baseline.
//!
//! Beside them, PanelAero's two timing meshes at its (M, k) = (0.5, 0.3)
//! (tests/data/panelaero_nonplanar.json, "timing"; benches/scenarios/*.toml, which
//! `doublet aero --no-files` runs as they are): the 1600-element planar wing and the
//! 1600-element T-tail (fin + stabilizer, both halves explicit, no symmetry), the non-planar
//! kernel's cost against the planar one's on the same element count.

use std::hint::black_box;
use std::path::Path;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use doublet::aero::aic::assemble;
use doublet::aero::dense::solve_in_place;
use doublet::aero::solve_mixed;
use doublet::input::parse;
use doublet::pipeline::Case;
use faer::prelude::*;

fn wing(
    root_chord: f64,
    tip_chord: f64,
    tip_le: [f64; 2],
    nchord: usize,
    nspan: usize,
    k: f64,
) -> Case {
    let half = |side: f64, name: &str| {
        format!(
            "[[surface]]\nname = \"{name}\"\nroot_le = [0.0, 0.0]\nroot_chord = {root_chord}\ntip_le = [{}, {}]\ntip_chord = {tip_chord}\nnchord = {nchord}\nnspan = {nspan}\n",
            tip_le[0],
            side * tip_le[1]
        )
    };
    let text = format!(
        "[reference]\nsemichord = 1.0\n[flow]\nmach = 0.5\n{}{}[aero]\nk = [{k}]\n[[aero.mode]]\nname = \"heave\"\nkind = \"heave\"\n[[aero.mode]]\nname = \"pitch\"\nkind = \"pitch\"\naxis_x = 1.0\n",
        half(1.0, "right"),
        half(-1.0, "left")
    );
    parse(&text, Path::new("bench.toml")).expect("bench scenario")
}

/// A scenario of benches/scenarios/.
fn scenario(name: &str) -> Case {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("benches/scenarios")
        .join(format!("{name}.toml"));
    let text = std::fs::read_to_string(&path).expect("bench scenario file");
    parse(&text, &path).expect("bench scenario")
}

fn cases() -> [(&'static str, Case); 4] {
    [
        ("planar_wing_1600_k0.3", scenario("planar_wing_1600")),
        ("t_tail_1600_k0.3", scenario("t_tail_1600")),
        (
            "contract_wing_1600_k0.5",
            wing(2.5, 1.5, [2.8, 4.0], 20, 40, 0.5),
        ),
        (
            "ar10_wing_1600_k1",
            wing(2.0, 2.0, [0.0, 10.0], 16, 50, 1.0),
        ),
    ]
}

fn bench(c: &mut Criterion) {
    let cases = cases();
    let mut group = c.benchmark_group("dpm");
    group.sample_size(10);
    for (name, s) in &cases {
        assert_eq!(s.model.mesh.elements.len(), 1600);
        let k = s.reduced_frequencies[0];
        let m = &s.model;
        group.bench_function(format!("{name}/assemble"), |b| {
            b.iter(|| black_box(assemble(&m.mesh, m.mach, k, m.reduction)))
        });
        group.bench_function(format!("{name}/lu_and_solve"), |b| {
            b.iter_batched(
                || assemble(&m.mesh, m.mach, k, m.reduction),
                |d| {
                    let mut rhs = vec![vec![c64::new(1.0, 0.5); d.n]; 2];
                    solve_in_place(d, &mut rhs);
                    black_box(rhs)
                },
                BatchSize::LargeInput,
            )
        });
        // The single-precision LU refined by GMRES that `AeroModel::solve` uses from
        // MIXED_PRECISION_MIN_UNKNOWNS on (the f64 LU above is its baseline).
        group.bench_function(format!("{name}/mixed_lu_and_solve"), |b| {
            b.iter_batched(
                || assemble(&m.mesh, m.mach, k, m.reduction),
                |d| {
                    let mut rhs = vec![vec![c64::new(1.0, 0.5); d.n]; 2];
                    let refined = solve_mixed(d, &mut rhs, None);
                    black_box((rhs, refined.map(|(_, steps)| steps)))
                },
                BatchSize::LargeInput,
            )
        });
        group.bench_function(format!("{name}/total"), |b| {
            b.iter(|| black_box(m.solve(k)))
        });
    }
    group.finish();
}

/// Runs after `bench`: a rayon-parallel faer LU slows the rayon work that follows it on this
/// machine (src/aero/dense.rs), so nothing of doublet's is timed after it.
fn baseline(c: &mut Criterion) {
    let mut group = c.benchmark_group("dpm");
    group.sample_size(10);
    for (name, s) in &cases() {
        let k = s.reduced_frequencies[0];
        let m = &s.model;
        // Baseline in the same run: faer's high-level LU with its default rayon parallelism.
        group.bench_function(
            format!("{name}/faer_parallel_lu_and_solve (baseline)"),
            |b| {
                let d = assemble(&m.mesh, m.mach, k, m.reduction);
                let mat = Mat::<c64>::from_fn(d.n, d.n, |i, j| d.get(i, j));
                b.iter(|| {
                    let rhs = Mat::<c64>::from_fn(d.n, 2, |_, _| c64::new(1.0, 0.5));
                    black_box(mat.partial_piv_lu().solve(&rhs))
                })
            },
        );
    }
    group.finish();
}

criterion_group!(benches, bench, baseline);
criterion_main!(benches);
