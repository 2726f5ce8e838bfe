//! The reflection-plane convention (`src/aero/gaf.rs`, "The modelled half"): a mirrored model
//! is the same aircraft as the two halves built explicitly as surfaces without `mirror`, with
//! structure on both halves. Flutter speeds and frequencies, in-vacuo frequencies and the
//! half wing's gust loads agree to 1e-8.
//!
//! The explicit models are built from the same scenario text: a `left` surface is added (the
//! image, tip at y = -s to the root) and the mass and stiffness are doubled, because the
//! structure then describes both halves. For the beam the left half's shapes are the right
//! half's, copied element by element in code (a beam carries one surface).

use std::path::Path;
use std::sync::atomic::AtomicBool;

use doublet::input;
use doublet::pipeline::Case;
use doublet::progress::Silent;
use doublet::structure::{ModeShape, aero_mode};

use crate::common;
use crate::common::{Edit, Scenario};

/// 1e-8: the flutter points are found by bisection on each model, which follow the same path
/// while the GAFs agree (to the DPM's round-off, 1e-12) and stop at the same tolerance.
const IDENTITY: f64 = 1e-8;

fn parse(text: &str, name: &str) -> Case {
    input::parse(text, Path::new(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Flutter speed and frequency of both methods, and the in-vacuo frequencies.
fn flutter_points(s: &Case) -> (Vec<(f64, f64)>, Vec<f64>) {
    let r = common::flutter(&s, None).unwrap();
    let points = [&r.eigen, &r.pk]
        .into_iter()
        .map(|m| {
            let c = m
                .as_ref()
                .unwrap()
                .flutter()
                .expect("flutter in the airspeed range");
            (c.airspeed, c.frequency)
        })
        .collect();
    (points, r.in_vacuo)
}

fn assert_same_flutter(mirrored: &Case, explicit: &Case) {
    let (fm, wm) = flutter_points(mirrored);
    let (fe, we) = flutter_points(explicit);
    for (a, b) in wm.iter().zip(&we) {
        assert!(
            common::relative(*b, *a) < IDENTITY,
            "in vacuo {a} vs {b} rad/s"
        );
    }
    for ((um, om), (ue, oe)) in fm.iter().zip(&fe) {
        assert!(
            common::relative(*ue, *um) < IDENTITY && common::relative(*oe, *om) < IDENTITY,
            "flutter: mirrored {um} m/s {om} rad/s, two surfaces {ue} m/s {oe} rad/s"
        );
    }
}

/// Peak of every named output over a gust run.
fn peaks(s: &Case, names: &[&str]) -> Vec<f64> {
    let r = s.simulate(None, &Silent, &AtomicBool::new(false)).unwrap();
    names
        .iter()
        .map(|n| {
            let i = r.model.outputs.iter().position(|o| o.name == *n).unwrap();
            r.largest(i).0
        })
        .collect()
}

fn assert_same_half_wing_loads(mirrored: &Case, explicit: &Case) {
    let names = ["root_bending_moment", "root_shear"];
    let (pm, pe) = (peaks(mirrored, &names), peaks(explicit, &names));
    for ((n, a), b) in names.iter().zip(&pm).zip(&pe) {
        assert!(a.abs() > 0.0, "{n}: no load");
        assert!(
            common::relative(*b, *a) < IDENTITY,
            "{n}: mirrored {a}, two surfaces {b}"
        );
    }
}

/// The Goland wing of scenarios/goland_flutter.toml on a coarse mesh (4 x 8 per half).
fn goland_text() -> String {
    let text = std::fs::read_to_string("scenarios/goland_flutter.toml").unwrap();
    let text = text.edit_first("nchord = 12", "nchord = 4");
    let text = text.edit_first("nspan = 40", "nspan = 8");
    // A short run with a gust for the loads.
    let text = text.edit_first("duration = 2.0", "duration = 0.2");
    format!("{text}\n[gust]\nkind = \"one_minus_cosine\"\ngradient = 20.0\namplitude = 5.0\n")
}

#[test]
fn goland_beam_mirrored_equals_two_surfaces() {
    let text = goland_text();
    let mirrored = parse(&text, "goland_mirrored.toml");
    let two = text.edit_first("\nmirror = true", "\nmirror = false");
    let two = two.edit_first(
        "[aero]",
        "[[surface]]\nname = \"left\"\nroot_le = [0.0, -6.096]\nroot_chord = 1.8288\n\
         tip_le = [0.0, 0.0]\ntip_chord = 1.8288\nnchord = 4\nnspan = 8\n\n[aero]",
    );
    let mut explicit = parse(&two, "goland_two_surfaces.toml");

    // The beam moves the right surface only: give the left elements the shape of their
    // mirror images on the right, then let the structure describe both halves.
    let mesh = explicit.model.mesh.clone();
    assert_eq!(mesh.n_primary, 2 * mirrored.model.mesh.n_primary);
    assert_eq!(mesh.elements.len(), mesh.n_primary, "no images");
    let left = mesh.surfaces.iter().position(|s| s.name == "left").unwrap();
    let mirror_of: Vec<usize> = (0..mesh.n_primary)
        .map(|e| {
            let p = mesh.elements[e].doublet_point;
            if mesh.elements[e].surface != left {
                return e;
            }
            (0..mesh.n_primary)
                .find(|&r| {
                    let q = mesh.elements[r].doublet_point;
                    mesh.elements[r].surface != left
                        && (q[0] - p[0]).abs() < 1e-12
                        && (q[1] + p[1]).abs() < 1e-12
                })
                .expect("a mirror element")
        })
        .collect();
    let b = explicit.semichord;
    let plant = explicit.plant.as_mut().unwrap();
    for shape in &mut plant.structure.shapes {
        let ModeShape::Tabulated {
            h_upwash,
            slope_upwash,
            h_doublet,
        } = shape
        else {
            panic!("beam shapes are tabulated");
        };
        for v in [h_upwash, slope_upwash, h_doublet] {
            let copy = v.clone();
            for (e, &r) in mirror_of.iter().enumerate() {
                v[e] = copy[r];
            }
        }
    }
    for (j, shape) in plant.structure.shapes.iter().enumerate() {
        explicit.model.modes[j].kind = aero_mode(shape, b).0;
    }
    plant.structure.mass *= 2.0;
    plant.structure.stiffness *= 2.0;
    plant.structure.damping *= 2.0;

    assert_same_flutter(&mirrored, &explicit);
    assert_same_half_wing_loads(&mirrored, &explicit);
}

/// A section on a mirrored wing (scenarios/bact_section_gust.toml, cg moved aft so that it
/// flutters, coarse mesh) against the same section with twice the mass and stiffness under
/// the wing's two halves computed explicitly.
#[test]
fn section_on_a_mirrored_wing_equals_two_surfaces() {
    let case = Scenario::bundled("bact_section_gust")
        .set("surface[0].nchord", 4)
        .set("structure.cg_x", 0.26)
        .set("simulation.duration", 0.3)
        .add_table(
            "flutter",
            "airspeed_range = [20.0, 300.0]\nn_airspeeds = 29",
        );
    let mirrored = parse(&case.text(), "section_mirrored.toml");
    let two = case.set("surface[0].mirror", false).push(
        "surface",
        "name = \"left\"\nroot_le = [0.0, -0.8128]\nroot_chord = 0.4064\n\
         tip_le = [0.0, 0.0]\ntip_chord = 0.4064\nnchord = 4\nnspan = 20",
    );
    let mut explicit = parse(&two.text(), "section_two_surfaces.toml");
    let plant = explicit.plant.as_mut().unwrap();
    plant.structure.mass *= 2.0;
    plant.structure.stiffness *= 2.0;
    plant.structure.damping *= 2.0;

    assert_same_flutter(&mirrored, &explicit);
    assert_same_half_wing_loads(&mirrored, &explicit);
}
