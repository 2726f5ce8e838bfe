//! The rows of Q (aero::gaf) on a half model: the hinge rows are the modelled half's hinge
//! moments, every row of a mirrored wing is half (work, whole-wing loads) or all (root loads)
//! of the same wing built as two explicit surfaces, and the root bending row is half the
//! absolute-arm sum of the whole wing.

use std::path::Path;

use doublet::aero::Reduction;
use doublet::aero::gaf::{GafLayout, ROOT_SHEAR};
use doublet::input::parse;
use num_complex::Complex64;

const WING: &str = r#"
[reference]
semichord = 1.0
[flow]
mach = 0.3
[[surface]]
name = "wing"
root_le = [0.0, 0.0]
root_chord = 2.0
tip_le = [0.5, 2.0]
tip_chord = 1.5
nchord = 4
nspan = 3
mirror = true
[[control_surface]]
name = "flap"
surface = "wing"
span = [0.0, 1.0]
hinge_chord_fraction = 0.75
[aero]
k = [0.0]
moment_axis_x = 0.7
[[aero.mode]]
name = "heave"
kind = "heave"
[[aero.mode]]
name = "flap"
kind = "control"
surface = "flap"
[[aero.mode]]
name = "gust"
kind = "gust"
"#;

/// The hinge row is the modelled half's hinge moment: half the whole wing's C_H S of
/// `doublet aero` under either reduction (both halves carry the same moment).
#[test]
fn hinge_rows_are_the_modelled_halfs_hinge_moments() {
    for symmetry in ["symmetric", "antisymmetric"] {
        let text = WING.replace(
            "moment_axis_x = 0.7\n",
            &format!("moment_axis_x = 0.7\nsymmetry = \"{symmetry}\"\n"),
        );
        assert_ne!(text, WING);
        let s = parse(&text, Path::new("w.toml")).unwrap();
        let layout = GafLayout::new(&s.model);
        assert_eq!(layout.n_mode_rows, 2);
        assert_eq!(
            layout.row_names(),
            [
                "heave",
                "flap",
                "lift",
                "pitching_moment",
                "root_bending_moment",
                "hinge_moment.flap",
                "root_shear"
            ]
        );
        assert!(layout.columns[2].gust && !layout.columns[1].gust);
        let r = s.model.solve(0.4);
        let q = layout.evaluate(&r);
        let area = s.model.mesh.total_area();
        for j in 0..3 {
            let half = 0.5 * r.hinge_moments[j][0] * area;
            assert!(half.norm() > 1e-3, "{symmetry} column {j}: no hinge moment");
            assert!((q[5][j] - half).norm() < 1e-12 * half.norm());
            // The flap mode row is the flap hinge moment.
            assert!((q[1][j] - q[5][j]).norm() < 1e-12 * q[5][j].norm());
        }
    }
}

/// The wing of [`WING`] built as two surfaces without `mirror` (the left one from its
/// tip at y = -2 to the root), heave, pitch and gust modes.
const TWO_HALVES: &str = r#"
[reference]
semichord = 1.0
[flow]
mach = 0.3
[[surface]]
name = "wing"
root_le = [0.0, 0.0]
root_chord = 2.0
tip_le = [0.5, 2.0]
tip_chord = 1.5
nchord = 4
nspan = 3
[[surface]]
name = "left"
root_le = [0.5, -2.0]
root_chord = 1.5
tip_le = [0.0, 0.0]
tip_chord = 2.0
nchord = 4
nspan = 3
[aero]
k = [0.0]
moment_axis_x = 0.7
[[aero.mode]]
name = "heave"
kind = "heave"
[[aero.mode]]
name = "pitch"
kind = "pitch"
axis_x = 0.6
[[aero.mode]]
name = "gust"
kind = "gust"
"#;

/// Half-model identity: on the mirrored wing every row is the modelled half's, so the
/// work and whole-wing loads of the two-surface wing are twice the mirrored rows, and
/// its root loads (one side already) equal them; on the mirrored wing `root_shear` is
/// `lift`. Every column, several k, both built and solved independently.
#[test]
fn mirrored_rows_are_the_modelled_half_of_the_two_surface_wing() {
    let mirrored_text = WING.replace(
        "name = \"flap\"\nkind = \"control\"\nsurface = \"flap\"",
        "name = \"pitch\"\nkind = \"pitch\"\naxis_x = 0.6",
    );
    assert_ne!(mirrored_text, WING);
    let mirrored = parse(&mirrored_text, Path::new("m.toml")).unwrap();
    let explicit = parse(TWO_HALVES, Path::new("e.toml")).unwrap();
    assert_eq!(mirrored.model.reduction, Reduction::Symmetric);
    assert_eq!(explicit.model.reduction, Reduction::Full);
    let (lm, le) = (
        GafLayout::new(&mirrored.model),
        GafLayout::new(&explicit.model),
    );
    assert_eq!(lm.n_mode_rows, 2);
    let row = |l: &GafLayout, name: &str| l.rows.iter().position(|r| r.name == name).unwrap();
    for k in [0.0, 0.3, 1.1] {
        let qm = lm.evaluate(&mirrored.model.solve(k));
        let qe = le.evaluate(&explicit.model.solve(k));
        for (name, factor) in [
            ("heave", 2.0),
            ("pitch", 2.0),
            ("lift", 2.0),
            ("pitching_moment", 2.0),
            ("root_bending_moment", 1.0),
            ("root_shear", 1.0),
        ] {
            for j in 0..3 {
                let (m, e) = (qm[row(&lm, name)][j], qe[row(&le, name)][j]);
                assert!(
                    (e - factor * m).norm() < 1e-9 * e.norm().max(1e-3),
                    "k {k} {name} column {j}: two surfaces {e}, mirrored {m} x {factor}"
                );
            }
        }
        for j in 0..3 {
            let (lift, shear) = (qm[row(&lm, "lift")][j], qm[row(&lm, ROOT_SHEAR)][j]);
            assert!(
                lift.norm() > 1e-3 || (k == 0.0 && j == 0),
                "k {k} column {j}: no lift"
            );
            assert!((lift - shear).norm() < 1e-12 * lift.norm().max(1.0));
        }
    }
}

#[test]
fn root_bending_is_half_the_absolute_arm_sum_on_a_symmetric_wing() {
    let s = parse(WING, Path::new("w.toml")).unwrap();
    let layout = GafLayout::new(&s.model);
    let r = s.model.solve(0.2);
    let q = layout.evaluate(&r);
    let mesh = &s.model.mesh;
    let full: Complex64 = (0..mesh.elements.len())
        .map(|e| r.pressure[0][e] * mesh.elements[e].area * mesh.elements[e].doublet_point[1].abs())
        .sum();
    assert!((q[4][0] - 0.5 * full).norm() < 1e-12 * full.norm());
}
