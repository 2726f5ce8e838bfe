//! The wing of the logs ([`doublet::log::wing`]): the recovered element pressures integrate to
//! the state space's loads, a held flap deflection settles on the steady DPM pressures, and
//! the drawn deflection is the modal sum at the structural points.

use std::path::Path;
use std::sync::atomic::AtomicBool;

use doublet::input;
use doublet::log::wing::{frame_steps, frames, pressure_colour};
use doublet::pipeline::Case;
use doublet::progress::Silent;

use crate::common::Scenario;

fn bundled() -> Case {
    input::load(Path::new("scenarios/bact_section_gust.toml")).unwrap()
}

/// Σ_e Δp_e Δ_e b² against the `lift` output at every frame. Each element's fit is the same
/// linear map of its data as the lift row's (rfa::pressure), so the two agree to the solver's
/// tolerance: Clarabel's 1e-10 relative gaps on data of unit scale (rfa::solve).
#[test]
fn element_pressures_integrate_to_the_lift_output() {
    let s = bundled();
    let result = s.simulate(None, &Silent, &AtomicBool::new(false)).unwrap();
    let wing = frames(&s, &result)
        .unwrap()
        .expect("the bundled scenario logs the wing");
    let b = s.semichord;
    let areas: Vec<f64> = s
        .model
        .mesh
        .elements
        .iter()
        // The loads are the modelled half's (src/aero/gaf.rs): the images carry none.
        .map(|e| {
            if e.image_of.is_none() {
                e.area * b * b
            } else {
                0.0
            }
        })
        .collect();
    let lift = result.model.output_index("lift").unwrap();
    let rbm = result.model.output_index("root_bending_moment").unwrap();
    let peak = result
        .outputs
        .iter()
        .map(|y| y[lift].abs())
        .fold(0.0, f64::max);
    let peak_rbm = result
        .outputs
        .iter()
        .map(|y| y[rbm].abs())
        .fold(0.0, f64::max);
    let mut worst: (f64, f64) = (0.0, 0.0);
    for f in &wing.frames {
        // One pressure per element, repeated on its four vertices.
        let dp: Vec<f64> = (0..areas.len()).map(|e| f.pressure[4 * e]).collect();
        let integrated: f64 = dp.iter().zip(&areas).map(|(p, a)| p * a).sum();
        let moment: f64 = s
            .model
            .mesh
            .elements
            .iter()
            .zip(&dp)
            .zip(&areas)
            .map(|((e, p), a)| {
                let eta = e.doublet_point[1] * b;
                if eta > 0.0 { p * a * eta } else { 0.0 }
            })
            .sum();
        worst.0 = worst
            .0
            .max((integrated - result.outputs[f.step][lift]).abs() / peak);
        worst.1 = worst
            .1
            .max((moment - result.outputs[f.step][rbm]).abs() / peak_rbm);
    }
    println!(
        "lift from pressures: worst {:.2e} of peak; root bending moment {:.2e}",
        worst.0, worst.1
    );
    assert!(wing.frames.len() > 40);
    assert!(
        worst.0 < 1e-6,
        "lift from the element pressures off by {:.3e} of peak",
        worst.0
    );
    assert!(
        worst.1 < 1e-6,
        "root bending moment off by {:.3e} of peak",
        worst.1
    );
    assert!(wing.pressure_scale > 0.0);
}

/// A flap held at a small deflection with the wing clamped (very stiff springs) settles on
/// the steady DPM pressures of the flap mode times q∞ δ: the fit is exact at k = 0.
#[test]
fn held_flap_settles_on_the_steady_dpm_pressures() {
    let text = Scenario::bundled("bact_section_gust")
        .set("structure.plunge_frequency", 400.0)
        .set("structure.pitch_frequency", 600.0)
        .set("structure.plunge_damping_ratio", 0.7)
        .set("structure.pitch_damping_ratio", 0.7)
        .remove("gust")
        .push(
            "command",
            "surface = \"flap\"\nkind = \"step\"\namplitude = 0.01\nstart = 0.0",
        )
        .text();
    assert!(text.contains("[[command]]"), "the scenario edit applied");
    let s = input::parse(&text, Path::new("scenarios/flap_hold.toml")).unwrap();
    let result = s.simulate(None, &Silent, &AtomicBool::new(false)).unwrap();
    let wing = frames(&s, &result).unwrap().unwrap();
    let last = wing.frames.last().unwrap();
    let setup = s.run.as_ref().unwrap();
    let q = setup.flight.dynamic_pressure();
    let flap_mode = s.model.modes.iter().position(|m| m.name == "flap").unwrap();
    let steady = s.model.solve(0.0);
    let index = |name: &str| {
        result
            .model
            .states
            .iter()
            .position(|x| x.name == name)
            .unwrap()
    };
    let delta = result.states[last.step][index("flap.deflection")];
    assert!((delta - 0.01).abs() < 1e-9, "flap settled at {delta}");
    // The stiff springs still give way a little (pitch ~1e-9 rad): its steady pressure is
    // added, ξ_s = scale_s q_s, so what remains is the fit's exactness at k = 0.
    let xi: Vec<f64> = ["plunge", "pitch"]
        .iter()
        .zip(&s.plant.as_ref().unwrap().scales)
        .map(|(name, scale)| scale * result.states[last.step][index(name)])
        .collect();
    let expected: Vec<f64> = (0..s.model.mesh.elements.len())
        .map(|e| {
            q * (delta * steady.pressure[flap_mode][e].re
                + xi[0] * steady.pressure[0][e].re
                + xi[1] * steady.pressure[1][e].re)
        })
        .collect();
    let scale = expected.iter().map(|p| p.abs()).fold(0.0, f64::max);
    let worst = expected
        .iter()
        .enumerate()
        .map(|(e, p)| (last.pressure[4 * e] - p).abs() / scale)
        .fold(0.0, f64::max);
    println!(
        "held flap: worst element pressure error {worst:.2e} of max (pitch {:.2e} rad)",
        xi[1]
    );
    // exact_at_zero is an equality row of every element's problem, met to Clarabel's
    // tolerance (1e-10 on unit-scale data, rfa::solve); measured 5e-15.
    assert!(worst < 1e-10, "worst {worst:.3e}");
}

/// The drawn wing moves as the structure: every corner's height is b Σ h_s(corner) scale_s q_s
/// over the section's plunge and pitch coordinates (h_s the aero mode shapes over b), checked
/// against the logged states at every frame.
#[test]
fn drawn_deflection_follows_the_structural_states() {
    let s = bundled();
    let result = s.simulate(None, &Silent, &AtomicBool::new(false)).unwrap();
    let wing = frames(&s, &result).unwrap().unwrap();
    let states = &result.model.states;
    let index = |name: &str| states.iter().position(|x| x.name == name).unwrap();
    let (ip, ia) = (index("plunge"), index("pitch"));
    let plant = s.plant.as_ref().unwrap();
    let b = s.semichord;
    let mut max_z = 0.0f64;
    let mut worst = 0.0f64;
    for f in &wing.frames {
        let x = &result.states[f.step];
        for (v, p) in f.positions.iter().enumerate() {
            // ξ_s = scale q_s, h over b of each mode at the corner (heave 1, pitch -(x - a)).
            let rest = wing.rest[v];
            let e = v / 4;
            let element = &s.model.mesh.elements[e];
            let corner = element.corners[v % 4];
            let mut z = 0.0;
            for (c, scale) in plant.scales.iter().enumerate() {
                let h = s.model.modes[c]
                    .displacement_at(&s.model.mesh, &s.model.control_surfaces, e, corner)
                    .unwrap();
                z += b * h * scale * x[if c == 0 { ip } else { ia }];
            }
            worst = worst.max((p[2] as f64 - z).abs());
            max_z = max_z.max(z.abs());
            assert_eq!((p[0], p[1]), (rest[0], rest[1]));
        }
    }
    println!("largest drawn deflection {max_z:.4e} m, worst mismatch {worst:.2e} m");
    assert!(max_z > 1e-3, "the gust moves the wing visibly");
    // f32 positions: 6e-8 relative of the largest deflection, plus rounding.
    assert!(worst < 1e-7 * max_z.max(1.0), "worst {worst:.3e} m");
}

#[test]
fn frames_are_decimated_at_the_set_rate() {
    assert_eq!(frame_steps(3001, 0.0005, 30.0)[..3], [0, 67, 134]);
    assert_eq!(frame_steps(5, 0.1, 100.0), vec![0, 1, 2, 3, 4]);
    let text = Scenario::bundled("bact_section_gust")
        .add_table("log", "wing_frame_rate = 10.0")
        .text();
    let s = doublet::input::parse(&text, Path::new("scenarios/rate.toml")).unwrap();
    let result = s.simulate(None, &Silent, &AtomicBool::new(false)).unwrap();
    let wing = frames(&s, &result).unwrap().unwrap();
    // 1.5 s at 10 frames/s: every 200 steps from 0 -> 16 frames.
    assert_eq!(wing.frames.len(), 16);
    assert!(wing.frames.windows(2).all(|w| w[1].step - w[0].step == 200));
    let off = Scenario::bundled("bact_section_gust")
        .add_table("log", "wing = false")
        .text();
    let s = doublet::input::parse(&off, Path::new("scenarios/off.toml")).unwrap();
    let result = s.simulate(None, &Silent, &AtomicBool::new(false)).unwrap();
    assert!(frames(&s, &result).unwrap().is_none());
    assert!(
        result.fit.pressure.is_none(),
        "no pressure fit when no wing is logged"
    );
}

#[test]
fn bad_log_settings_are_named() {
    for (log, needle) in [
        ("wing_frame_rate = 0.0", "log.wing_frame_rate"),
        (
            "wing_frame_rate = 5000.0",
            "at most one frame per time step",
        ),
        ("wing_rate = 5.0", "wing_rate"),
    ] {
        let text = Scenario::bundled("bact_section_gust")
            .add_table("log", log)
            .text();
        let err = doublet::input::parse(&text, Path::new("scenarios/bad.toml")).unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("bad.toml") && msg.contains(needle), "{msg}");
    }
}

#[test]
fn pressure_colours_run_blue_white_red() {
    assert_eq!(pressure_colour(0.0), [255, 255, 255, 255]);
    assert_eq!(pressure_colour(1.0), [255, 40, 40, 255]);
    assert_eq!(pressure_colour(-1.0), [40, 90, 255, 255]);
    assert_eq!(pressure_colour(f64::NAN), [255, 255, 255, 255]);
    assert_eq!(pressure_colour(7.0), pressure_colour(1.0));
}
