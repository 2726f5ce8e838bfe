//! Flight points of the standard atmosphere (`[flight] mach` or `equivalent_airspeed` with
//! `altitude`, issue 11 § 3): the airspeed, density and Mach they give against the ICAO table
//! (Doc 7488 and US Standard Atmosphere 1976 by geopotential altitude: 3000 m: T 268.65 K,
//! ρ 0.90912 kg/m³, a 328.58 m/s),
//! a run on a flight point equal to the run with those values written out, the sweeps that move
//! them, `gust.sign`, and the contradictions as named errors.

use std::path::Path;
use std::sync::atomic::AtomicBool;

use doublet::input::{parse, sweep};
use doublet::progress::Silent;

use crate::common::Scenario;

/// The bundled section, 0.3 s, with its [flight] airspeed/density and [flow] replaced by `form`.
fn section(form: &[(&str, f64)]) -> Scenario {
    let mut s = Scenario::bundled("bact_section_gust")
        .set("simulation.duration", 0.3)
        .remove("flight.airspeed")
        .remove("flight.density")
        .remove("flight.altitude")
        .remove("flow");
    for (key, value) in form {
        s = match key.strip_prefix("flow.") {
            Some(k) => s.add_table("flow", &format!("{k} = {value:?}")),
            None => s.insert(key, *value),
        };
    }
    s
}

fn error_of(s: &Scenario) -> String {
    match parse(&s.text(), Path::new("fp.toml")) {
        Ok(_) => panic!("accepted:\n{}", s.text()),
        Err(e) => e.to_string(),
    }
}

/// ICAO values at 3000 m (printed digits): ρ to 1e-4, a to 0.01 m/s.
const RHO_3000: f64 = 0.90912;
const A_3000: f64 = 328.58;

#[test]
fn mach_and_altitude_give_the_isa_airspeed_density_and_flow_mach() {
    let case = parse(
        &section(&[("flight.mach", 0.3), ("flight.altitude", 3000.0)]).text(),
        Path::new("fp.toml"),
    )
    .unwrap();
    let flight = case.run.as_ref().unwrap().flight;
    assert!(
        (flight.density / RHO_3000 - 1.0).abs() < 1e-4,
        "{}",
        flight.density
    );
    assert!(
        (flight.airspeed - 0.3 * A_3000).abs() < 0.3 * 0.01,
        "{}",
        flight.airspeed
    );
    assert_eq!(case.model.mach, 0.3);
    assert_eq!(flight.altitude, 3000.0);

    // EAS 90 m/s at 3000 m: TAS = 90 sqrt(1.225/ρ), M = TAS/a.
    let case = parse(
        &section(&[
            ("flight.equivalent_airspeed", 90.0),
            ("flight.altitude", 3000.0),
        ])
        .text(),
        Path::new("fp.toml"),
    )
    .unwrap();
    let flight = case.run.as_ref().unwrap().flight;
    let tas = 90.0 * (1.225 / RHO_3000).sqrt();
    assert!(
        (flight.airspeed / tas - 1.0).abs() < 1e-4,
        "{}",
        flight.airspeed
    );
    assert!(
        (case.model.mach - tas / A_3000).abs() < 1e-4,
        "{}",
        case.model.mach
    );
    // Dynamic pressure is the EAS's at sea level: ½ ρ TAS² = ½ ρ0 EAS² (exactly, by definition).
    let q = 0.5 * flight.density * flight.airspeed.powi(2);
    assert!(
        (q / (0.5 * 1.225 * 90.0f64.powi(2)) - 1.0).abs() < 1e-12,
        "{q}"
    );
}

/// A run on a flight point is the run with its airspeed, density and Mach written out: the
/// same samples, bit for bit.
#[test]
fn a_flight_point_run_equals_the_written_out_run() {
    let point = parse(
        &section(&[("flight.mach", 0.3), ("flight.altitude", 3000.0)]).text(),
        Path::new("fp.toml"),
    )
    .unwrap();
    let flight = point.run.as_ref().unwrap().flight;
    let written = parse(
        &section(&[
            ("flight.airspeed", flight.airspeed),
            ("flight.density", flight.density),
            ("flight.altitude", 3000.0),
            ("flow.mach", 0.3),
        ])
        .text(),
        Path::new("fp.toml"),
    )
    .unwrap();
    let stop = AtomicBool::new(false);
    let a = point.simulate(None, &Silent, &stop).unwrap();
    let b = written.simulate(None, &Silent, &stop).unwrap();
    assert_eq!(a.outputs, b.outputs);
    assert_eq!(a.model.a, b.model.a);
}

#[test]
fn sweeps_over_altitude_mach_and_eas_move_the_flight_point() {
    let file = Path::new("fp.toml");
    let altitudes = section(&[("flight.mach", 0.3), ("flight.altitude", 0.0)])
        .add_table(
            "sweep",
            "parameter = \"flight.altitude\"\nvalues = [0.0, 3000.0, 11000.0]",
        )
        .text();
    let s = sweep::parse(&altitudes, file).unwrap().unwrap();
    let densities: Vec<f64> = s
        .cases
        .iter()
        .map(|c| c.case.run.as_ref().unwrap().flight.density)
        .collect();
    for (d, expected) in densities.iter().zip([1.2250, RHO_3000, 0.36392]) {
        assert!((d / expected - 1.0).abs() < 1e-4, "{densities:?}");
    }
    // Same Mach at every altitude: one aerodynamic model, the airspeed follows a(h).
    assert!(s.cases.iter().all(|c| c.case.model.mach == 0.3));
    let tas = s.cases[2].case.run.as_ref().unwrap().flight.airspeed;
    assert!((tas - 0.3 * 295.07).abs() < 0.01, "{tas}");

    let eas = section(&[
        ("flight.equivalent_airspeed", 90.0),
        ("flight.altitude", 3000.0),
    ])
    .add_table(
        "sweep",
        "parameter = \"flight.equivalent_airspeed\"\nvalues = [60.0, 90.0]",
    )
    .text();
    let s = sweep::parse(&eas, file).unwrap().unwrap();
    let machs: Vec<f64> = s.cases.iter().map(|c| c.case.model.mach).collect();
    assert!((machs[1] / machs[0] - 1.5).abs() < 1e-12, "{machs:?}");

    let mach = section(&[("flight.mach", 0.3), ("flight.altitude", 3000.0)])
        .add_table("sweep", "parameter = \"flight.mach\"\nvalues = [0.2, 0.4]")
        .text();
    let s = sweep::parse(&mach, file).unwrap().unwrap();
    assert_eq!(s.cases[1].case.model.mach, 0.4);
    let v = s.cases[1].case.run.as_ref().unwrap().flight.airspeed;
    assert!((v - 0.4 * A_3000).abs() < 0.004, "{v}");
}

/// `gust.sign = -1` is the same gust downward: the response from rest is exactly negated
/// (the model is linear), in a run and as a sweep parameter.
#[test]
fn gust_sign_negates_the_response() {
    let up = Scenario::bundled("bact_section_gust").set("simulation.duration", 0.3);
    let down = up.clone().insert("gust.sign", -1.0);
    let stop = AtomicBool::new(false);
    let run = |s: &Scenario| {
        parse(&s.text(), Path::new("g.toml"))
            .unwrap()
            .simulate(None, &Silent, &stop)
            .unwrap()
    };
    let (a, b) = (run(&up), run(&down));
    for (ya, yb) in a.outputs.iter().zip(&b.outputs) {
        assert_eq!(*ya, -yb);
    }
    let text = up
        .add_table("sweep", "parameter = \"gust.sign\"\nvalues = [1, -1]")
        .text();
    let s = sweep::parse(&text, Path::new("g.toml")).unwrap().unwrap();
    assert_eq!(s.cases.len(), 2);
    assert_eq!(s.cases[1].name, "gust.sign=-1");
}

#[test]
fn contradicting_flight_points_are_named_errors() {
    let base = || section(&[("flight.mach", 0.3), ("flight.altitude", 3000.0)]);
    let cases: Vec<(Scenario, &str, &str)> = vec![
        (
            base().insert("flight.airspeed", 100.0),
            "flight.airspeed",
            "contradicts flight.mach",
        ),
        (
            base().insert("flight.density", 1.0),
            "flight.density",
            "contradicts flight.mach",
        ),
        (
            base().insert("flight.equivalent_airspeed", 90.0),
            "flight.equivalent_airspeed",
            "give one",
        ),
        (
            base().remove("flight.altitude"),
            "flight.altitude",
            "missing",
        ),
        (
            base().set("flight.altitude", 30000.0),
            "flight.altitude",
            "outside the standard atmosphere",
        ),
        (base().set("flight.mach", 1.2), "flight.mach", "(0, 1)"),
        (
            section(&[
                ("flight.equivalent_airspeed", -5.0),
                ("flight.altitude", 0.0),
            ]),
            "flight.equivalent_airspeed",
            "must be > 0",
        ),
        (
            base().add_table("flow", "mach = 0.5"),
            "flow.mach",
            "contradicts the flight point",
        ),
        (
            section(&[("flight.airspeed", 100.0), ("flight.density", 1.0)]),
            "flow.mach",
            "missing",
        ),
        (
            section(&[("flight.airspeed", 100.0), ("flow.mach", 0.3)]),
            "flight.density",
            "missing",
        ),
        (
            Scenario::bundled("bact_section_gust").insert("gust.sign", 0.5),
            "gust.sign",
            "1 (upward gust) or -1",
        ),
    ];
    for (scenario, key, says) in cases {
        let e = error_of(&scenario);
        assert!(
            e.contains(&format!("`{key}`")) && e.contains(says),
            "{key}: {e}"
        );
    }
    // Sweep parameters that need a flight point.
    let plain = Scenario::bundled("bact_section_gust")
        .add_table(
            "sweep",
            "parameter = \"flight.altitude\"\nvalues = [0.0, 1000.0]",
        )
        .text();
    let e = sweep::parse(&plain, Path::new("s.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("needs [flight] mach or equivalent_airspeed with altitude"),
        "{e}"
    );
    let e = doublet::input::sweep::with_values(
        &Scenario::bundled("bact_section_gust").text(),
        Path::new("s.toml"),
        &[("gust.sign".into(), 2.0)],
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("`gust.sign`") && e.contains("out of range"),
        "{e}"
    );
    // One case by hand contradicts as a grid would (the flight point sets the Mach).
    let e = doublet::input::sweep::with_values(
        &base().text(),
        Path::new("s.toml"),
        &[("flight.mach".into(), 0.4), ("flow.mach".into(), 0.4)],
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("`flow.mach`: contradicts \"flight.mach\""),
        "{e}"
    );
}
