//! The DPM against an independent method: DLR PanelAero's Doublet Lattice Method on the same
//! wings and meshes (tests/data/panelaero_reference.json, made by tools/panelaero_reference.py,
//! which documents the conversion to doublet's conventions).
//!
//! The two methods are different discretisations of the same integral equation (1): DLM
//! spreads each panel's doublets along its quarter-chord line, the DPM concentrates them at one
//! point with Mangler's finite part (Eq. 27). Both converge to the lifting-surface solution as
//! O(1/Ny) in the strip count (tests/suite/paper_numbers.rs), so on the same coarse mesh they differ
//! by a few percent; the bound below is per case, from the spread of the two methods' coarse
//! mesh errors against their common converged value: 2.9 % in steady AR 2 lift at Ny = 10,
//! falling to 1.8 % at Ny = 20. The moment, a first moment of the chordwise pressure, is the
//! more mesh-sensitive quantity (its coarse-mesh spread is larger on the 45 deg swept wing).

use std::path::Path;

use doublet::input::parse;
use num_complex::Complex64;
use serde_json::Value;

fn c(v: &Value) -> Complex64 {
    Complex64::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap())
}

#[test]
fn dpm_agrees_with_panelaero_dlm() {
    let data: Value =
        serde_json::from_str(include_str!("../data/panelaero_reference.json")).unwrap();
    let (mut worst_cl, mut worst_cm): (f64, f64) = (0.0, 0.0);
    let mut steady_gap = Vec::new();
    for case in data["cases"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let ks: Vec<f64> = case["results"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["k"].as_f64().unwrap())
            .collect();
        let text = format!(
            r#"
[reference]
semichord = 1.0
[flow]
mach = {mach}
[[surface]]
name = "wing"
root_le = {root_le}
root_chord = {root_chord}
tip_le = {tip_le}
tip_chord = {tip_chord}
nchord = {nchord}
nspan = {nspan}
mirror = true
[aero]
k = {ks:?}
moment_axis_x = {axis}
[[aero.mode]]
name = "heave"
kind = "heave"
[[aero.mode]]
name = "pitch"
kind = "pitch"
axis_x = {axis}
"#,
            mach = case["mach"],
            root_le = case["root_le"],
            root_chord = case["root_chord"],
            tip_le = case["tip_le"],
            tip_chord = case["tip_chord"],
            nchord = case["nchord"],
            nspan = case["nspan"],
            axis = case["moment_axis_x"],
        );
        let s = parse(&text, Path::new(name)).unwrap();
        // The scale of each case: its steady lift slope.
        let slope = s.model.solve(0.0).loads[1].cl.norm();
        for r in case["results"].as_array().unwrap() {
            let k = r["k"].as_f64().unwrap();
            let ours = s.model.solve(k);
            for (m, mode) in ["heave", "pitch"].iter().enumerate() {
                for (q, ours_q) in [("CL", ours.loads[m].cl), ("CM", ours.loads[m].cm)] {
                    let dlm = c(&r["modes"][*mode][q]);
                    // Relative to the larger of the value and the case's steady lift slope,
                    // so that near-zero entries (heave at k -> 0) are judged on the load scale.
                    let err = (ours_q - dlm).norm() / dlm.norm().max(slope);
                    println!(
                        "{name:<20} k={k:<6} {mode:<5} {q}: DPM {ours_q:.4} DLM {dlm:.4} rel {err:.4}"
                    );
                    if q == "CL" {
                        worst_cl = worst_cl.max(err);
                        if *mode == "pitch" && k <= 0.001 && name.starts_with("A_rect") {
                            steady_gap.push(err);
                        }
                    } else {
                        worst_cm = worst_cm.max(err);
                    }
                }
            }
        }
    }
    println!("worst relative difference: CL {worst_cl:.4}, CM {worst_cm:.4}");
    assert!(worst_cl < 0.04, "CL {worst_cl}");
    assert!(worst_cm < 0.06, "CM {worst_cm}");
    // Refining the mesh (5x10 -> 10x20) brings the two methods closer in steady lift.
    println!("steady AR 2 lift gap, coarse then fine mesh: {steady_gap:?}");
    assert!(
        steady_gap.len() == 3 && steady_gap[2] < 0.7 * steady_gap[0],
        "{steady_gap:?}"
    );
}
