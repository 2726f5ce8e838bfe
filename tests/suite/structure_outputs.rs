//! Displacement outputs of the structure in the state space: point deflections (Σ w_j q_j)
//! and the beam's tip twist, checked against the mode shapes they come from.

use std::path::Path;

use doublet::input::parse;
use doublet::progress::Silent;
use doublet::statespace::StateSpace;

use crate::common::{Edit, Scenario};

/// The C and D rows of an output, as one vector over [states, inputs].
fn row(ss: &StateSpace, name: &str) -> Vec<f64> {
    let i = ss
        .outputs
        .iter()
        .position(|s| s.name == name)
        .unwrap_or_else(|| panic!("no output {name}"));
    ss.c.row(i)
        .iter()
        .chain(ss.d.row(i).iter())
        .copied()
        .collect()
}

fn unit(ss: &StateSpace, name: &str) -> String {
    ss.outputs
        .iter()
        .find(|s| s.name == name)
        .map(|s| s.unit.clone())
        .unwrap()
}

/// The Goland wing on a coarse mesh: the tip twist is (h_le - h_te)/chord of the tip points
/// (h = w - (x - x_ea) θ), and every deflection output is a pure combination of the modal
/// coordinates (no rate, lag or input terms).
#[test]
fn beam_tip_twist_and_deflections_follow_the_mode_shapes() {
    let text = std::fs::read_to_string("scenarios/goland_flutter.toml")
        .unwrap()
        .edit("nchord = 12", "nchord = 3")
        .edit("nspan = 40", "nspan = 10")
        .edit("n_lags = 6", "n_lags = 2");
    let s = parse(&text, Path::new("scenarios/goland_flutter.toml")).unwrap();
    let (ss, _) = s.build_model(&Silent).unwrap();
    let chord = 1.8288;
    let (le, te, twist) = (
        row(&ss, "tip_le.deflection"),
        row(&ss, "tip_te.deflection"),
        row(&ss, "tip_twist"),
    );
    assert_eq!(unit(&ss, "tip_twist"), "rad");
    assert_eq!(unit(&ss, "tip_ea.deflection"), "m");
    let n_modes = ss
        .states
        .iter()
        .filter(|s| s.name.starts_with("mode") && !s.name.contains('_') && !s.name.contains('.'))
        .count();
    assert!(n_modes >= 2);
    for j in 0..twist.len() {
        assert!(
            (twist[j] - (le[j] - te[j]) / chord).abs() < 1e-12 * (1.0 + twist[j].abs()),
            "entry {j}"
        );
        if j >= n_modes {
            assert_eq!(
                le[j], 0.0,
                "deflection depends only on the modal coordinates"
            );
        }
    }
    // The first mode is bending: the tip moves, mostly without twist.
    assert!(le[0].abs() > 0.0 && twist[0].abs() * chord < le[0].abs());
}

/// The section model's cg deflection: h - (x_cg - x_ea) α, with the cg moved 0.02 m aft.
#[test]
fn section_cg_deflection_is_plunge_minus_pitch_arm() {
    let text = Scenario::bundled("bact_section_gust")
        .set("structure.cg_x", 0.2232)
        .text();
    let s = parse(&text, Path::new("scenarios/bact_section_gust.toml")).unwrap();
    let (ss, _) = s.build_model(&Silent).unwrap();
    let (cg, plunge, pitch) = (
        row(&ss, "cg.deflection"),
        row(&ss, "plunge"),
        row(&ss, "pitch"),
    );
    assert_eq!(unit(&ss, "cg.deflection"), "m");
    for j in 0..cg.len() {
        assert!(
            (cg[j] - (plunge[j] - 0.02 * pitch[j])).abs() < 1e-12,
            "entry {j}"
        );
    }
}
