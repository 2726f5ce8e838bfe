//! model.mat: a MATLAB level-5 MAT-file (`load model.mat` in MATLAB or Octave,
//! `scipy.io.loadmat`). No maintained Rust crate writes MAT v5 (the `matfile` crate only
//! reads), so the small subset needed is written here, little-endian, uncompressed, after
//! MathWorks' "MAT-File Format" (R2018a PDF), chapter 1 "MAT-File Level 5 Format":
//!
//! - "MAT-File Header Format": 116 bytes of descriptive text, 8 bytes of subsystem data offset
//!   (zeros: none), version 0x0100 and the endian indicator "IM" as written little-endian;
//! - "Data Element Format": an 8-byte tag (data type, byte count) then the data, padded to a
//!   multiple of 8 bytes (the "Small Data Element Format" is not used);
//! - "MAT-File Data Types" (Table 1-1): miINT8 = 1, miINT32 = 5, miUINT32 = 6, miDOUBLE = 9,
//!   miMATRIX = 14, miUTF8 = 16, miUTF16 = 17;
//! - "Array Data Element Format" (miMATRIX): Array Flags (miUINT32 x 2: class in the low byte,
//!   flags in the next), Dimensions (miINT32, at least 2), Array Name (miINT8), then the data:
//!   "Numeric and Character Arrays" store the real part column-major (mxDOUBLE_CLASS = 6 as
//!   miDOUBLE; mxCHAR_CLASS = 4 as miUTF8 for ASCII text, as scipy writes it, miUTF16
//!   otherwise), "Cell Arrays" (mxCELL_CLASS = 1) store one miMATRIX per cell, column-major,
//!   each with an empty name (the table "MATLAB Array Types and Classes").
//!
//! Variables: matrices as doubles (column-major), scalars and integers as 1 x 1 doubles, vectors
//! as 1 x n rows, name lists as n x 1 cell arrays of char rows (`model.states{3}`), text as a
//! char row.

use super::{Data, Variable};
use crate::files::OutputError;

const MI_INT8: u32 = 1;
const MI_INT32: u32 = 5;
const MI_UINT32: u32 = 6;
const MI_DOUBLE: u32 = 9;
const MI_MATRIX: u32 = 14;
const MI_UTF8: u32 = 16;
const MI_UTF16: u32 = 17;
const MX_CELL_CLASS: u32 = 1;
const MX_CHAR_CLASS: u32 = 4;
const MX_DOUBLE_CLASS: u32 = 6;

/// "Data Element Format": tag, data, padding to 8 bytes.
fn element(out: &mut Vec<u8>, data_type: u32, data: &[u8]) -> Result<(), OutputError> {
    let len = u32::try_from(data.len())
        .map_err(|_| OutputError::encode("a MAT-file data element is limited to 4 GiB"))?;
    out.extend_from_slice(&data_type.to_le_bytes());
    out.extend_from_slice(&len.to_le_bytes());
    out.extend_from_slice(data);
    out.resize(out.len().next_multiple_of(8), 0);
    Ok(())
}

/// One miMATRIX element: flags, dimensions, name, then `body` (the data subelements).
fn matrix(name: &str, class: u32, dims: &[usize], body: &[u8]) -> Result<Vec<u8>, OutputError> {
    let mut inner = Vec::new();
    let flags: Vec<u8> = [class, 0].iter().flat_map(|v| v.to_le_bytes()).collect();
    element(&mut inner, MI_UINT32, &flags)?;
    let mut d = Vec::new();
    for &n in dims {
        let n = i32::try_from(n)
            .map_err(|_| OutputError::encode(format!("dimension {n} too large")))?;
        d.extend_from_slice(&n.to_le_bytes());
    }
    element(&mut inner, MI_INT32, &d)?;
    element(&mut inner, MI_INT8, name.as_bytes())?;
    inner.extend_from_slice(body);
    let mut out = Vec::new();
    element(&mut out, MI_MATRIX, &inner)?;
    Ok(out)
}

fn double(
    name: &str,
    rows: usize,
    cols: usize,
    column_major: &[f64],
) -> Result<Vec<u8>, OutputError> {
    let bytes: Vec<u8> = column_major.iter().flat_map(|v| v.to_le_bytes()).collect();
    let mut body = Vec::new();
    element(&mut body, MI_DOUBLE, &bytes)?;
    matrix(name, MX_DOUBLE_CLASS, &[rows, cols], &body)
}

/// A 1 x n char row (0 x 0 for an empty string, as MATLAB stores '').
fn char_row(name: &str, s: &str) -> Result<Vec<u8>, OutputError> {
    let mut body = Vec::new();
    let n = if s.is_ascii() {
        element(&mut body, MI_UTF8, s.as_bytes())?;
        s.len()
    } else {
        let units: Vec<u16> = s.encode_utf16().collect();
        let bytes: Vec<u8> = units.iter().flat_map(|u| u.to_le_bytes()).collect();
        element(&mut body, MI_UTF16, &bytes)?;
        units.len()
    };
    let dims = if n == 0 { [0, 0] } else { [1, n] };
    matrix(name, MX_CHAR_CLASS, &dims, &body)
}

/// A MATLAB variable name: a letter, then letters, digits and underscores, at most 63.
fn check_name(name: &str) -> Result<(), OutputError> {
    let mut c = name.chars();
    let ok = c.next().is_some_and(|f| f.is_ascii_alphabetic())
        && c.all(|ch| ch.is_ascii_alphanumeric() || ch == '_')
        && name.len() <= 63;
    if !ok {
        return Err(OutputError::encode(format!(
            "`{name}` is not a MATLAB variable name"
        )));
    }
    Ok(())
}

/// The miMATRIX element of one variable.
pub fn variable_bytes(v: &Variable) -> Result<Vec<u8>, OutputError> {
    check_name(&v.name)?;
    match &v.data {
        Data::Matrix(m) => double(&v.name, m.nrows(), m.ncols(), m.as_slice()),
        Data::Vector(x) => double(&v.name, 1, x.len(), x),
        Data::Scalar(x) => double(&v.name, 1, 1, &[*x]),
        Data::Int(x) => double(&v.name, 1, 1, &[*x as f64]),
        Data::Text(s) => char_row(&v.name, s),
        Data::Strings(list) => {
            let mut body = Vec::new();
            for s in list {
                body.extend(char_row("", s)?);
            }
            matrix(&v.name, MX_CELL_CLASS, &[list.len(), 1], &body)
        }
    }
}

/// The whole MAT-file of `vars`.
pub fn mat_bytes(vars: &[Variable]) -> Result<Vec<u8>, OutputError> {
    let mut out = Vec::new();
    // "MAT-File Header Format": text (116 bytes, space padded), subsystem offset, version, "IM".
    let text = format!(
        "MATLAB 5.0 MAT-file, Platform: doublet {}, continuous state space for control design",
        env!("CARGO_PKG_VERSION")
    );
    let mut header = text.into_bytes();
    header.truncate(116);
    header.resize(116, b' ');
    out.extend_from_slice(&header);
    out.extend_from_slice(&[0u8; 8]);
    out.extend_from_slice(&0x0100u16.to_le_bytes());
    out.extend_from_slice(b"IM");
    for v in vars {
        out.extend(variable_bytes(v)?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn export_mat_elements_are_8_byte_aligned() {
        let v = Variable {
            name: "states".into(),
            data: Data::Strings(vec!["heave".into(), "pitch".into(), "".into()]),
        };
        let b = variable_bytes(&v).unwrap();
        assert_eq!(b.len() % 8, 0);
        assert_eq!(u32::from_le_bytes(b[0..4].try_into().unwrap()), MI_MATRIX);
        assert_eq!(
            u32::from_le_bytes(b[4..8].try_into().unwrap()) as usize,
            b.len() - 8
        );
        let m = mat_bytes(&[v]).unwrap();
        assert_eq!(&m[126..128], b"IM");
        assert!(
            variable_bytes(&Variable {
                name: "1x".into(),
                data: Data::Scalar(1.0)
            })
            .is_err()
        );
    }
}
