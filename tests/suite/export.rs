//! `doublet export`: the npz and mat files read back (parsed here, independently of the
//! writers) equal model.json, which is byte for byte `doublet run`'s; the Lyapunov solver's
//! residual; balanced truncation within its 2 Σ HSV bound and better with order; modal
//! truncation's DC gain within its bound; full-order "reductions" reproduce G(iω); bad input
//! is an error naming the option. With `DOUBLET_PYTHON` (a python with numpy and scipy),
//! `numpy.load` and `scipy.io.loadmat` read the files too.

use std::path::Path;
use std::process::Command;
use std::sync::OnceLock;
use std::sync::atomic::AtomicBool;

use doublet::export::reduce::{
    self, balanced_truncation, frequency_response, gramians, lyapunov, lyapunov_residual,
    modal_truncation, sigma_max,
};
use doublet::export::{Export, Truncation};
use doublet::input;
use doublet::output::export::Format;
use doublet::pipeline::Case;
use doublet::progress::Silent;
use doublet::rfa::Fit;
use doublet::statespace::StateSpace;
use nalgebra::DMatrix;
use serde_json::Value;

use crate::common::external::{run_checked, tool_or_skip};

const SCENARIO: &str = "scenarios/bact_section_gust.toml";

struct Built {
    scenario: Case,
    model: StateSpace,
    fit: Fit,
}

/// The bundled BACT-like section's model, built once for all tests of this binary.
fn built() -> &'static Built {
    static B: OnceLock<Built> = OnceLock::new();
    B.get_or_init(|| {
        let scenario = input::load(Path::new(SCENARIO)).unwrap();
        let (model, fit) = scenario.build_model(&Silent).unwrap();
        Built {
            scenario,
            model,
            fit,
        }
    })
}

fn export(method: Option<Truncation>) -> Export {
    let b = built();
    Export::from_model(&b.scenario, b.model.clone(), b.fit.clone(), method).unwrap()
}

fn json_matrix(v: &Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect();
    let (nr, nc) = (rows.len(), rows.first().map_or(0, |r| r.len()));
    DMatrix::from_fn(nr, nc, |i, j| rows[i][j])
}

fn json_names(v: &Value) -> Vec<String> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap().to_string())
        .collect()
}

fn u16_at(b: &[u8], i: usize) -> u16 {
    u16::from_le_bytes([b[i], b[i + 1]])
}

fn u32_at(b: &[u8], i: usize) -> u32 {
    u32::from_le_bytes(b[i..i + 4].try_into().unwrap())
}

/// CRC-32 (ISO-HDLC, reflected polynomial 0xEDB88320), bit by bit: independent of crc32fast.
fn crc32(data: &[u8]) -> u32 {
    let mut c = !0u32;
    for &byte in data {
        c ^= byte as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 {
                (c >> 1) ^ 0xEDB8_8320
            } else {
                c >> 1
            };
        }
    }
    !c
}

/// One array of an .npy member: its dtype, shape and values.
#[derive(Debug)]
enum Npy {
    F64(Vec<usize>, Vec<f64>),
    I64(Vec<usize>, Vec<i64>),
    Str(Vec<usize>, Vec<String>),
}

/// Parses an NPY v1.0 file: magic, version, header dict, C-order little-endian data.
fn parse_npy(b: &[u8]) -> Npy {
    assert_eq!(&b[..6], b"\x93NUMPY");
    assert_eq!(b[6], 1, "NPY major version 1");
    let hlen = u16_at(b, 8) as usize;
    let header = std::str::from_utf8(&b[10..10 + hlen]).unwrap();
    assert!(header.ends_with('\n'));
    assert!(header.contains("'fortran_order': False"), "{header}");
    let descr = header
        .split("'descr': '")
        .nth(1)
        .unwrap()
        .split('\'')
        .next()
        .unwrap();
    let shape_txt = header
        .split("'shape': (")
        .nth(1)
        .unwrap()
        .split(')')
        .next()
        .unwrap();
    let shape: Vec<usize> = shape_txt
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().unwrap())
        .collect();
    let count: usize = shape.iter().product();
    let data = &b[10 + hlen..];
    match descr {
        "<f8" => {
            assert_eq!(data.len(), 8 * count);
            let v = data
                .chunks(8)
                .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
                .collect();
            Npy::F64(shape, v)
        }
        "<i8" => {
            let v = data
                .chunks(8)
                .map(|c| i64::from_le_bytes(c.try_into().unwrap()))
                .collect();
            Npy::I64(shape, v)
        }
        d if d.starts_with("<U") => {
            let width: usize = d[2..].parse().unwrap();
            assert_eq!(data.len(), 4 * width * count);
            let v = data
                .chunks(4 * width)
                .map(|c| {
                    c.chunks(4)
                        .map(|u| u32::from_le_bytes(u.try_into().unwrap()))
                        .take_while(|&u| u != 0)
                        .map(|u| char::from_u32(u).unwrap())
                        .collect()
                })
                .collect();
            Npy::Str(shape, v)
        }
        other => panic!("unexpected dtype {other} (pickled objects are not allowed)"),
    }
}

/// Parses a stored (uncompressed) zip: local headers checked against the central directory,
/// CRCs checked. Returns (member name, bytes).
fn parse_zip(b: &[u8]) -> Vec<(String, Vec<u8>)> {
    let eocd = b.len() - 22;
    assert_eq!(
        u32_at(b, eocd),
        0x0605_4b50,
        "end of central directory record"
    );
    let entries = u16_at(b, eocd + 10) as usize;
    let mut cd = u32_at(b, eocd + 16) as usize;
    let mut out = Vec::new();
    for _ in 0..entries {
        assert_eq!(u32_at(b, cd), 0x0201_4b50);
        let crc = u32_at(b, cd + 16);
        let size = u32_at(b, cd + 24) as usize;
        let name_len = u16_at(b, cd + 28) as usize;
        let extra = u16_at(b, cd + 30) as usize;
        let comment = u16_at(b, cd + 32) as usize;
        let local = u32_at(b, cd + 42) as usize;
        let name = String::from_utf8(b[cd + 46..cd + 46 + name_len].to_vec()).unwrap();
        assert_eq!(u32_at(b, local), 0x0403_4b50);
        assert_eq!(u16_at(b, local + 8), 0, "stored");
        let lname = u16_at(b, local + 26) as usize;
        let lextra = u16_at(b, local + 28) as usize;
        let start = local + 30 + lname + lextra;
        let data = b[start..start + size].to_vec();
        assert_eq!(crc32(&data), crc, "CRC of {name}");
        out.push((name, data));
        cd += 46 + name_len + extra + comment;
    }
    out
}

/// One MAT-file variable.
#[derive(Debug, Clone)]
enum Mat {
    /// rows, cols, column-major values.
    Double(usize, usize, Vec<f64>),
    Char(String),
    Cell(Vec<Mat>),
}

/// Parses one data element at `i`: (type, data, next offset).
fn mat_element(b: &[u8], i: usize) -> (u32, &[u8], usize) {
    let ty = u32_at(b, i);
    assert!(ty >> 16 == 0, "no small data elements are written");
    let n = u32_at(b, i + 4) as usize;
    let data = &b[i + 8..i + 8 + n];
    (ty, data, i + 8 + n.next_multiple_of(8))
}

/// Parses the inside of a miMATRIX element: (name, value).
fn mat_matrix(b: &[u8]) -> (String, Mat) {
    let (ty, flags, i) = mat_element(b, 0);
    assert_eq!(ty, 6, "array flags are miUINT32");
    let class = u32_at(flags, 0) & 0xff;
    let (ty, dims, i) = mat_element(b, i);
    assert_eq!(ty, 5, "dimensions are miINT32");
    let dims: Vec<usize> = dims
        .chunks(4)
        .map(|c| i32::from_le_bytes(c.try_into().unwrap()) as usize)
        .collect();
    let (ty, name, mut i) = mat_element(b, i);
    assert_eq!(ty, 1, "array name is miINT8");
    let name = String::from_utf8(name.to_vec()).unwrap();
    let value = match class {
        6 => {
            let (ty, data, _) = mat_element(b, i);
            assert_eq!(ty, 9, "miDOUBLE");
            let v: Vec<f64> = data
                .chunks(8)
                .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
                .collect();
            assert_eq!(v.len(), dims[0] * dims[1]);
            Mat::Double(dims[0], dims[1], v)
        }
        4 => {
            let (ty, data, _) = mat_element(b, i);
            let s = match ty {
                16 => String::from_utf8(data.to_vec()).unwrap(),
                17 => String::from_utf16(
                    &data
                        .chunks(2)
                        .map(|c| u16::from_le_bytes([c[0], c[1]]))
                        .collect::<Vec<_>>(),
                )
                .unwrap(),
                other => panic!("char data type {other}"),
            };
            Mat::Char(s)
        }
        1 => {
            let mut cells = Vec::new();
            for _ in 0..dims.iter().product::<usize>() {
                let (ty, inner, next) = mat_element(b, i);
                assert_eq!(ty, 14);
                cells.push(mat_matrix(inner).1);
                i = next;
            }
            Mat::Cell(cells)
        }
        other => panic!("class {other}"),
    };
    (name, value)
}

fn parse_mat(b: &[u8]) -> Vec<(String, Mat)> {
    assert!(b[..116].starts_with(b"MATLAB 5.0 MAT-file"));
    assert_eq!(u16_at(b, 124), 0x0100);
    assert_eq!(&b[126..128], b"IM");
    let mut i = 128;
    let mut out = Vec::new();
    while i < b.len() {
        let (ty, inner, next) = mat_element(b, i);
        assert_eq!(ty, 14, "miMATRIX");
        out.push(mat_matrix(inner));
        i = next;
    }
    out
}

fn units_of(json: &Value, names: &[String]) -> Vec<String> {
    names
        .iter()
        .map(|n| json["units"][n].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn json_is_the_model_json_of_doublet_run() {
    let b = built();
    let result = b
        .scenario
        .simulate(Some(&b.fit), &Silent, &AtomicBool::new(false))
        .unwrap();
    let run_json =
        serde_json::to_string_pretty(&doublet::output::run::model_json(&b.scenario, &result))
            .unwrap();
    let exported = export(None).bytes(&b.scenario, Format::Json).unwrap();
    assert_eq!(String::from_utf8(exported).unwrap(), run_json);
}

#[test]
fn npz_reads_back_equal_to_model_json() {
    let b = built();
    let e = export(None);
    let json = e.json(&b.scenario);
    let members = parse_zip(&e.bytes(&b.scenario, Format::Npz).unwrap());
    let get = |name: &str| {
        let (_, data) = members
            .iter()
            .find(|(n, _)| n == &format!("{name}.npy"))
            .unwrap_or_else(|| panic!("{name}.npy missing"));
        parse_npy(data)
    };
    for key in ["A", "B", "C", "D"] {
        let m = json_matrix(&json[key]);
        let Npy::F64(shape, v) = get(key) else {
            panic!("{key} is not float64")
        };
        assert_eq!(shape, vec![m.nrows(), m.ncols()], "{key}");
        for i in 0..m.nrows() {
            for j in 0..m.ncols() {
                // C order, bit-exact.
                assert_eq!(v[i * m.ncols() + j].to_bits(), m[(i, j)].to_bits(), "{key}");
            }
        }
    }
    for (names, units) in [
        ("states", "state_units"),
        ("inputs", "input_units"),
        ("outputs", "output_units"),
    ] {
        let expected = json_names(&json[names]);
        let Npy::Str(shape, got) = get(names) else {
            panic!("{names} is not a unicode array")
        };
        assert_eq!(shape, vec![expected.len()]);
        assert_eq!(got, expected);
        let Npy::Str(_, got_units) = get(units) else {
            panic!("{units}")
        };
        assert_eq!(got_units, units_of(&json, &expected));
    }
    let scalar = |name: &str| match get(name) {
        Npy::F64(s, v) if s.is_empty() => v[0],
        other => panic!("{name}: {other:?}"),
    };
    assert_eq!(
        scalar("airspeed"),
        json["flight"]["airspeed"].as_f64().unwrap()
    );
    assert_eq!(
        scalar("dynamic_pressure"),
        json["flight"]["dynamic_pressure"].as_f64().unwrap()
    );
    assert_eq!(scalar("mach"), json["mach"].as_f64().unwrap());
    assert_eq!(scalar("semichord"), json["semichord"].as_f64().unwrap());
    assert_eq!(scalar("time_step"), json["time_step"].as_f64().unwrap());
    let Npy::F64(_, lags) = get("lags") else {
        panic!()
    };
    let jl: Vec<f64> = json["lags"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(lags, jl);
    let Npy::F64(shape, _) = get("gust_lags") else {
        panic!()
    };
    assert_eq!(
        shape,
        vec![0],
        "no gust_lags in this scenario: an empty array"
    );
}

#[test]
fn mat_reads_back_equal_to_model_json() {
    let b = built();
    let e = export(None);
    let json = e.json(&b.scenario);
    let vars = parse_mat(&e.bytes(&b.scenario, Format::Mat).unwrap());
    let get = |name: &str| {
        vars.iter()
            .find(|(n, _)| n == name)
            .unwrap_or_else(|| panic!("{name} missing"))
            .1
            .clone()
    };
    for key in ["A", "B", "C", "D"] {
        let m = json_matrix(&json[key]);
        let Mat::Double(r, c, v) = get(key) else {
            panic!("{key}")
        };
        assert_eq!((r, c), (m.nrows(), m.ncols()));
        for i in 0..r {
            for j in 0..c {
                // Column-major, bit-exact.
                assert_eq!(v[i + j * r].to_bits(), m[(i, j)].to_bits(), "{key}");
            }
        }
    }
    let strings = |name: &str| match get(name) {
        Mat::Cell(c) => c
            .into_iter()
            .map(|m| match m {
                Mat::Char(s) => s,
                other => panic!("{other:?}"),
            })
            .collect::<Vec<_>>(),
        other => panic!("{name}: {other:?}"),
    };
    for (names, units) in [
        ("states", "state_units"),
        ("inputs", "input_units"),
        ("outputs", "output_units"),
    ] {
        let expected = json_names(&json[names]);
        assert_eq!(strings(names), expected);
        assert_eq!(strings(units), units_of(&json, &expected));
    }
    let Mat::Double(1, 1, v) = get("density") else {
        panic!()
    };
    assert_eq!(v[0], json["flight"]["density"].as_f64().unwrap());
    let Mat::Double(1, 0, _) = get("gust_lags") else {
        panic!("gust_lags: a 1 x 0 double")
    };
}

#[test]
fn reduced_files_carry_the_reduction() {
    let b = built();
    let e = export(Some(Truncation::Balanced { order: 8 }));
    let json = e.json(&b.scenario);
    assert_eq!(json["reduction"]["method"], "balanced");
    assert_eq!(json["reduction"]["order"], 8);
    assert_eq!(json["reduction"]["original_order"], 22);
    assert_eq!(json_names(&json["states"])[7], "balanced.8");
    assert_eq!(json["units"]["balanced.1"], "mixed");
    let members = parse_zip(&e.bytes(&b.scenario, Format::Npz).unwrap());
    let find = |n: &str| parse_npy(&members.iter().find(|(m, _)| m == n).unwrap().1);
    let Npy::Str(_, method) = find("reduction_method.npy") else {
        panic!()
    };
    assert_eq!(method, vec!["balanced".to_string()]);
    let Npy::I64(shape, order) = find("reduction_order.npy") else {
        panic!()
    };
    assert!(shape.is_empty(), "a 0-d int64");
    assert_eq!(order, vec![8]);
    let Npy::F64(shape, _) = find("A.npy") else {
        panic!()
    };
    assert_eq!(shape, vec![8, 8]);
    let vars = parse_mat(&e.bytes(&b.scenario, Format::Mat).unwrap());
    let bound = vars
        .iter()
        .find(|(n, _)| n == "reduction_error_bound")
        .unwrap();
    let Mat::Double(1, 1, v) = &bound.1 else {
        panic!()
    };
    assert_eq!(v[0], e.reduction.as_ref().unwrap().error_bound);
}

#[test]
fn lyapunov_residual_is_small() {
    let m = &built().model;
    let g = gramians(m).unwrap();
    println!(
        "Lyapunov relative residuals: P {:.2e}, Q {:.2e}",
        g.residual_p, g.residual_q
    );
    assert!(g.residual_p < 1e-13, "{}", g.residual_p);
    assert!(g.residual_q < 1e-13, "{}", g.residual_q);
    // Recomputed here: the residual relative to the forcing term.
    let bb = &m.b * m.b.transpose();
    let r = &m.a * &g.p + &g.p * m.a.transpose() + &bb;
    assert!(r.norm() < 1e-10 * bb.norm(), "{}", r.norm() / bb.norm());
    // A symmetric, positive semi-definite gramian.
    assert!((&g.p - g.p.transpose()).norm() == 0.0);
    let e = nalgebra::SymmetricEigen::new(g.p.clone());
    let max = e.eigenvalues.max();
    assert!(e.eigenvalues.min() > -1e-12 * max);
    // And on a matrix with a known solution: A = -I gives X = Q / 2.
    let a = -DMatrix::<f64>::identity(3, 3);
    let q = DMatrix::from_row_slice(3, 3, &[2.0, 1.0, 0.0, 1.0, 4.0, 1.0, 0.0, 1.0, 6.0]);
    let x = lyapunov(&a, &q).unwrap();
    assert!((&x - &q * 0.5).norm() < 1e-15);
    assert!(lyapunov_residual(&a, &q, &x) < 1e-16);
}

#[test]
fn balanced_truncation_error_within_bound_and_decreasing() {
    let m = &built().model;
    let mut last = f64::INFINITY;
    for order in [2, 4, 6, 8, 10, 12] {
        let r = balanced_truncation(m, order).unwrap();
        println!(
            "balanced order {order}: measured {:.4e}, bound {:.4e}, band 1 % up to {:.1} rad/s",
            r.measured.max_error, r.error_bound, r.measured.band_1_percent
        );
        assert_eq!(r.model.a.nrows(), order);
        assert!(r.measured.max_error <= r.error_bound * (1.0 + 1e-9));
        // And the lower bound σ_{r+1} <= ||G - G_r||∞ (Glover 1984), loosely: the grid
        // maximum underestimates the H∞ norm.
        let hsv = r.hankel_singular_values.as_ref().unwrap();
        assert!(
            r.measured.max_error >= 0.5 * hsv[order],
            "{} {}",
            r.measured.max_error,
            hsv[order]
        );
        assert!(
            r.measured.max_error < last,
            "the error decreases with the order"
        );
        last = r.measured.max_error;
        // The reduced model is stable.
        assert!(r.model.max_real_eigenvalue() < 0.0);
    }
}

#[test]
fn modal_truncation_dc_gain_within_bound() {
    let m = &built().model;
    for band in [40.0, 200.0, 400.0, 800.0] {
        let r = modal_truncation(m, band).unwrap();
        // DC gain error recomputed here: G(0) = D - C A⁻¹ B.
        let dc = |s: &StateSpace| &s.d - &s.c * s.a.clone().lu().solve(&s.b).unwrap();
        let e = dc(m) - dc(&r.model);
        let dc_error = e.svd(false, false).singular_values.max();
        println!(
            "modal band {band}: {} of {} states, DC error {dc_error:.4e}, measured {:.4e}, bound {:.4e}",
            r.order, r.original_order, r.measured.max_error, r.error_bound
        );
        assert!((dc_error - r.measured.dc_error).abs() <= 1e-9 * dc_error.max(1.0));
        assert!(dc_error <= r.error_bound * (1.0 + 1e-9));
        assert!(r.measured.max_error <= r.error_bound * (1.0 + 1e-9));
        // The kept eigenvalues are the full model's with |λ| <= band.
        for l in &r.kept_eigenvalues {
            assert!(l.norm() <= band);
        }
        assert_eq!(r.kept_eigenvalues.len(), r.order);
    }
}

#[test]
fn full_order_reductions_reproduce_the_frequency_response() {
    let m = &built().model;
    let n = m.a.nrows();
    for r in [
        balanced_truncation(m, n).unwrap(),
        modal_truncation(m, 1e9).unwrap(),
    ] {
        let rel = r.measured.max_error / r.measured.max_gain;
        println!(
            "{} full order: max relative error {rel:.3e}",
            r.method_name()
        );
        assert_eq!(r.order, n);
        assert!(r.error_bound <= 1e-9 * r.measured.max_gain);
        assert!(rel < 1e-9, "{rel}");
        // Spot checks independent of the grid.
        for w in [0.0, 3.0, 21.0, 27.5, 150.0, 1000.0] {
            let g = frequency_response(m, w).unwrap();
            let e = sigma_max(&(&g - frequency_response(&r.model, w).unwrap()));
            assert!(e < 1e-9 * sigma_max(&g), "ω = {w}: {e}");
        }
    }
}

#[test]
fn bad_input_is_an_error_naming_the_option() {
    let exe = env!("CARGO_BIN_EXE_doublet");
    let export = |args: &[&str]| {
        let out = Command::new(exe)
            .arg("export")
            .arg(SCENARIO)
            .args(args)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        (out.status.code(), stderr)
    };
    // Unknown values of --format and --reduce are usage errors (clap: exit 2) listing the
    // allowed values.
    let (code, err) = export(&["--format", "csv"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("--format") && err.contains("json, npz, mat"),
        "{err}"
    );
    let (code, err) = export(&["--format", "npz", "--reduce", "pod", "--order", "3"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("--reduce") && err.contains("balanced") && err.contains("modal"));
    // Options that do not go together: exit 1, naming them.
    for (args, needles) in [
        (
            vec!["--reduce", "balanced", "--order", "0"],
            vec!["--order", "at least 1"],
        ),
        (vec!["--reduce", "balanced"], vec!["--order"]),
        (
            vec!["--reduce", "modal", "--band", "-5"],
            vec!["--band", "positive"],
        ),
        (
            vec!["--reduce", "modal", "--order", "3"],
            vec!["--order", "--band"],
        ),
        (vec!["--band", "5"], vec!["--band", "--reduce"]),
    ] {
        let args: Vec<&str> = ["--format", "npz"].into_iter().chain(args).collect();
        let (code, err) = export(&args);
        assert_eq!(code, Some(1), "{args:?}: {err}");
        assert!(needles.iter().all(|n| err.contains(n)), "{args:?}: {err}");
    }
    let b = built();
    let err = Export::from_model(
        &b.scenario,
        b.model.clone(),
        b.fit.clone(),
        Some(Truncation::Balanced { order: 23 }),
    )
    .err()
    .unwrap()
    .to_string();
    assert!(
        err.contains("--order") && err.contains("between 1 and 22"),
        "{err}"
    );
    let err = modal_truncation(&b.model, 1.0).unwrap_err().to_string();
    assert!(
        err.contains("--band") && err.contains("keeps no eigenmode"),
        "{err}"
    );
    // An unstable A is refused by balanced truncation, naming its eigenvalues.
    let mut unstable = b.model.clone();
    unstable.a += DMatrix::identity(22, 22) * 2.0;
    let err = balanced_truncation(&unstable, 4).unwrap_err().to_string();
    let rightmost = doublet::statespace::max_real_part(&unstable.a);
    assert!(rightmost > 0.0);
    assert!(
        err.contains("Re >= 0") && err.contains(&format!("{rightmost:.6}")),
        "{err}"
    );
    // A scenario without [structure].
    let s = input::load(Path::new("scenarios/paper_fig05_rectangular_pitch.toml")).unwrap();
    let err = Export::build(&s, None, &Silent).err().unwrap().to_string();
    assert!(err.contains("structure"), "{err}");
    // The command line: an error message and exit status 1, never a panic.
    let exe = env!("CARGO_BIN_EXE_doublet");
    for (args, needle) in [
        (
            vec![
                SCENARIO, "--format", "npz", "--reduce", "balanced", "--order", "0",
            ],
            "--order",
        ),
        (
            vec![
                SCENARIO, "--format", "npz", "--reduce", "modal", "--band", "-3",
            ],
            "--band",
        ),
        (
            vec![
                "scenarios/paper_fig05_rectangular_pitch.toml",
                "--format",
                "json",
            ],
            "structure",
        ),
    ] {
        let out = Command::new(exe)
            .arg("export")
            .args(&args)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(
            stderr.contains(needle) && !stderr.contains("panicked"),
            "{args:?}: {stderr}"
        );
    }
}

#[test]
fn command_writes_the_file_atomically() {
    let dir = std::env::temp_dir().join(format!("doublet_export_cli_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let stdout = run_checked(
        Command::new(env!("CARGO_BIN_EXE_doublet"))
            .args(["export", SCENARIO, "--format", "npz", "--out"])
            .arg(&dir)
            .args(["--reduce", "balanced", "--order", "8"]),
        "doublet export",
        "reduction balanced: 8 of 22 states",
    );
    assert!(stdout.contains("error bound"), "{stdout}");
    let files: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        files,
        vec!["model.npz".to_string()],
        "no temporary file left"
    );
    let members = parse_zip(&std::fs::read(dir.join("model.npz")).unwrap());
    assert!(
        members
            .iter()
            .any(|(n, _)| n == "reduction_hankel_singular_values.npy")
    );
    let _ = std::fs::remove_dir_all(&dir);
}

const PYTHON_CHECK: &str = r#"
import json, sys
import numpy as np
import scipy.io
d = sys.argv[1]
m = json.load(open(d + "/model.json"))
z = np.load(d + "/model.npz")  # no allow_pickle: plain arrays only
t = scipy.io.loadmat(d + "/model.mat")
for k in "ABCD":
    ref = np.array(m[k], dtype=float)
    assert z[k].dtype == np.float64 and z[k].shape == ref.shape, k
    assert np.array_equal(z[k], ref), k
    assert np.array_equal(t[k], ref), k
for names, units in (("states", "state_units"), ("inputs", "input_units"), ("outputs", "output_units")):
    assert z[names].dtype.kind == "U", names
    assert list(z[names]) == m[names], names
    assert list(z[units]) == [m["units"][n] for n in m[names]], units
    assert [str(c[0]) for c in t[names].ravel()] == m[names], names
    assert [str(c[0]) for c in t[units].ravel()] == [m["units"][n] for n in m[names]], units
for k in ("airspeed", "density", "altitude", "dynamic_pressure"):
    assert float(z[k]) == m["flight"][k] and float(t[k][0, 0]) == m["flight"][k], k
for k in ("mach", "semichord", "time_step"):
    assert float(z[k]) == m[k] and float(t[k][0, 0]) == m[k], k
assert list(z["lags"]) == m["lags"] and list(t["lags"].ravel()) == m["lags"]
assert z["gust_lags"].size == 0 and m["gust_lags"] is None
zr = np.load(d + "/reduced.npz")
tr = scipy.io.loadmat(d + "/reduced.mat")
assert str(zr["reduction_method"]) == "balanced" and int(zr["reduction_order"]) == 8
assert str(tr["reduction_method"][0]) == "balanced" and tr["A"].shape == (8, 8)
assert np.array_equal(zr["A"], tr["A"])
# The reduced model's H-infinity error against the full one, by numpy, within the bound.
def G(A, B, C, D, w):
    return C @ np.linalg.solve(1j * w * np.eye(A.shape[0]) - A, B) + D
err = max(np.linalg.norm(G(z["A"], z["B"], z["C"], z["D"], w) - G(zr["A"], zr["B"], zr["C"], zr["D"], w), 2)
          for w in np.concatenate([[0.0], np.logspace(-1, 4, 400)]))
assert err <= float(zr["reduction_error_bound"]) * (1 + 1e-9), (err, float(zr["reduction_error_bound"]))
# Hankel singular values by scipy's Lyapunov solver agree with doublet's (the significant ones).
import scipy.linalg
A, B, C = z["A"], z["B"], z["C"]
P = scipy.linalg.solve_continuous_lyapunov(A, -B @ B.T)
Q = scipy.linalg.solve_continuous_lyapunov(A.T, -C.T @ C)
hsv = np.sort(np.sqrt(np.abs(np.linalg.eigvals(P @ Q))))[::-1]
ours = zr["reduction_hankel_singular_values"]
big = ours > 1e-6 * ours[0]
assert np.allclose(hsv[big], ours[big], rtol=1e-7, atol=0), (hsv[big], ours[big])
print("verify_export: OK", z["A"].shape, "balanced-8 error", err, "bound", float(zr["reduction_error_bound"]))
"#;

#[test]
fn python_reads_npz_and_mat() {
    let Some(python) = tool_or_skip(
        "DOUBLET_PYTHON",
        "export python",
        "a python with numpy and scipy: numpy.load / scipy.io.loadmat",
    ) else {
        return;
    };
    let b = built();
    let dir = std::env::temp_dir().join(format!("doublet_export_python_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let full = export(None);
    for f in [Format::Json, Format::Npz, Format::Mat] {
        full.write(&dir, &b.scenario, f).unwrap();
    }
    let reduced = export(Some(Truncation::Balanced { order: 8 }));
    let rd = dir.join("reduced");
    reduced.write(&rd, &b.scenario, Format::Npz).unwrap();
    reduced.write(&rd, &b.scenario, Format::Mat).unwrap();
    std::fs::rename(rd.join("model.npz"), dir.join("reduced.npz")).unwrap();
    std::fs::rename(rd.join("model.mat"), dir.join("reduced.mat")).unwrap();
    run_checked(
        Command::new(&python).arg("-c").arg(PYTHON_CHECK).arg(&dir),
        "the numpy/scipy check",
        "verify_export: OK",
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn reduce_dispatches_both_methods() {
    let m = &built().model;
    let r = reduce::reduce(m, Truncation::Modal { band: 400.0 }).unwrap();
    assert_eq!(r.method_name(), "modal");
    assert!(
        r.model
            .states
            .iter()
            .all(|s| s.name.starts_with("mode.") && s.unit == "mixed")
    );
}
