//! model.npz: numpy's archive of arrays (`numpy.load(path)` reads it without `allow_pickle`).
//!
//! Each variable is one `.npy` member written by the `npyz` crate (already in the dependency
//! tree through faer; NPY format version 1.0: magic `\x93NUMPY`, version, header length, a
//! Python dict literal with `descr`, `fortran_order`, `shape`, padded to 64 bytes, then the
//! data). Matrices are `<f8` in C order, scalars 0-d `<f8` (integers `<i8`), name lists
//! `<U{longest}` unicode arrays (UTF-32 code points, no pickled objects).
//!
//! npyz's own `npz` feature pulls in an old `zip` 0.6 with all its compression back ends, so
//! the zip container is written here instead: stored members (method 0, no compression, which
//! is what `numpy.savez` writes), each a local file header, the data, then the central
//! directory and its end record, following PKWARE's APPNOTE.TXT 6.3 (§ 4.3.7 local file
//! header, § 4.3.12 central directory header, § 4.3.16 end of central directory record;
//! CRC-32 of § 4.4.7 by `crc32fast`). No ZIP64: members and archive stay below 4 GiB.

use npyz::WriterBuilder;

use super::{Data, Variable};
use crate::files::OutputError;

/// The NPY bytes of `values` (`T`'s own dtype) in C order with `shape`.
fn numbers<T: npyz::AutoSerialize>(
    shape: &[u64],
    values: impl IntoIterator<Item = T>,
) -> Result<Vec<u8>, OutputError> {
    let mut buf = Vec::new();
    let mut w = npyz::WriteOptions::<T>::new()
        .default_dtype()
        .shape(shape)
        .writer(&mut buf)
        .begin_nd()?;
    w.extend(values)?;
    w.finish()?;
    Ok(buf)
}

/// The NPY bytes of `<U{longest}` strings with `shape`.
fn strings(shape: &[u64], values: &[&str]) -> Result<Vec<u8>, OutputError> {
    let width = values.iter().map(|s| s.chars().count()).max().unwrap_or(0);
    let mut buf = Vec::new();
    let mut w = npyz::WriteOptions::<str>::new()
        .dtype(unicode_dtype(width)?)
        .shape(shape)
        .writer(&mut buf)
        .begin_nd()?;
    for s in values {
        w.push(*s)?;
    }
    w.finish()?;
    Ok(buf)
}

/// The NPY bytes of one variable.
pub fn npy_bytes(data: &Data) -> Result<Vec<u8>, OutputError> {
    match data {
        // C order: row by row (nalgebra stores columns, so index explicitly).
        Data::Matrix(m) => numbers(
            &[m.nrows() as u64, m.ncols() as u64],
            (0..m.nrows()).flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)])),
        ),
        Data::Vector(v) => numbers(&[v.len() as u64], v.iter().copied()),
        Data::Scalar(x) => numbers(&[], [*x]),
        Data::Int(x) => numbers(&[], [*x]),
        Data::Strings(list) => {
            let list: Vec<&str> = list.iter().map(String::as_str).collect();
            strings(&[list.len() as u64], &list)
        }
        Data::Text(s) => strings(&[], &[s.as_str()]),
    }
}

/// `<U{n}` (numpy's smallest unicode width is 1, also for empty strings).
fn unicode_dtype(chars: usize) -> Result<npyz::DType, OutputError> {
    let ts: npyz::TypeStr = format!("<U{}", chars.max(1))
        .parse()
        .map_err(|e| OutputError::encode(format!("bad unicode dtype: {e}")))?;
    Ok(npyz::DType::Plain(ts))
}

fn u16le(out: &mut Vec<u8>, v: u16) {
    out.extend_from_slice(&v.to_le_bytes());
}

fn u32le(out: &mut Vec<u8>, v: u32) {
    out.extend_from_slice(&v.to_le_bytes());
}

/// MS-DOS time and date of every member: 1980-01-01 00:00 (APPNOTE § 4.4.6), so the archive's
/// bytes depend on the model only.
const DOS_TIME: u16 = 0;
const DOS_DATE: u16 = (1 << 5) | 1;

/// The whole .npz archive of `vars` (member `<name>.npy` per variable).
pub fn npz_bytes(vars: &[Variable]) -> Result<Vec<u8>, OutputError> {
    let mut out = Vec::new();
    let mut central = Vec::new();
    let count = u16::try_from(vars.len())
        .map_err(|_| OutputError::encode("too many arrays for a zip without ZIP64"))?;
    for v in vars {
        let data = npy_bytes(&v.data)
            .map_err(|e| OutputError::encode(format!("array `{}`: {e}", v.name)))?;
        let name = npyz::npz::file_name_from_array_name(&v.name);
        let offset =
            u32::try_from(out.len()).map_err(|_| OutputError::encode("npz larger than 4 GiB"))?;
        let size = u32::try_from(data.len())
            .map_err(|_| OutputError::encode("array larger than 4 GiB"))?;
        let name_len =
            u16::try_from(name.len()).map_err(|_| OutputError::encode("array name too long"))?;
        let crc = crc32fast::hash(&data);
        // § 4.3.7 local file header.
        u32le(&mut out, 0x0403_4b50);
        u16le(&mut out, 20); // version needed to extract: 2.0
        u16le(&mut out, 0); // general purpose flags
        u16le(&mut out, 0); // compression method: stored
        u16le(&mut out, DOS_TIME);
        u16le(&mut out, DOS_DATE);
        u32le(&mut out, crc);
        u32le(&mut out, size); // compressed size
        u32le(&mut out, size); // uncompressed size
        u16le(&mut out, name_len);
        u16le(&mut out, 0); // extra field length
        out.extend_from_slice(name.as_bytes());
        out.extend_from_slice(&data);
        // § 4.3.12 central directory file header.
        u32le(&mut central, 0x0201_4b50);
        u16le(&mut central, 20); // version made by: 2.0, MS-DOS attributes
        u16le(&mut central, 20); // version needed to extract
        u16le(&mut central, 0);
        u16le(&mut central, 0);
        u16le(&mut central, DOS_TIME);
        u16le(&mut central, DOS_DATE);
        u32le(&mut central, crc);
        u32le(&mut central, size);
        u32le(&mut central, size);
        u16le(&mut central, name_len);
        u16le(&mut central, 0); // extra field length
        u16le(&mut central, 0); // comment length
        u16le(&mut central, 0); // disk number start
        u16le(&mut central, 0); // internal attributes
        u32le(&mut central, 0); // external attributes
        u32le(&mut central, offset); // offset of the local header
        central.extend_from_slice(name.as_bytes());
    }
    let cd_offset =
        u32::try_from(out.len()).map_err(|_| OutputError::encode("npz larger than 4 GiB"))?;
    let cd_size =
        u32::try_from(central.len()).map_err(|_| OutputError::encode("npz larger than 4 GiB"))?;
    out.extend_from_slice(&central);
    // § 4.3.16 end of central directory record.
    u32le(&mut out, 0x0605_4b50);
    u16le(&mut out, 0); // number of this disk
    u16le(&mut out, 0); // disk with the central directory
    u16le(&mut out, count); // entries on this disk
    u16le(&mut out, count); // entries in total
    u32le(&mut out, cd_size);
    u32le(&mut out, cd_offset);
    u16le(&mut out, 0); // comment length
    if out.len() > u32::MAX as usize {
        return Err(OutputError::encode("npz larger than 4 GiB"));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn export_npy_header_is_version_1() {
        let b = npy_bytes(&Data::Strings(vec!["heave".into(), "pitch_rate".into()])).unwrap();
        assert_eq!(&b[..8], b"\x93NUMPY\x01\x00");
        let hlen = u16::from_le_bytes([b[8], b[9]]) as usize;
        assert_eq!((10 + hlen) % 64, 0);
        let header = std::str::from_utf8(&b[10..10 + hlen]).unwrap();
        assert!(header.contains("'descr': '<U10'"), "{header}");
        assert_eq!(b.len(), 10 + hlen + 2 * 10 * 4);
    }
}
