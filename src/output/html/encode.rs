//! Numbers for the page: typed arrays as base64 of their little-endian bytes, which the page
//! turns back into `Float32Array`s (and the like) without parsing any text.
//!
//! An array is the JSON object `{"type": "f32", "length": n, "base64": "…"}` with `type` one of
//! `f64`, `f32`, `u32`, `u16`. Values are rounded to the type once, here (`f64 as f32` rounds to
//! nearest), so the page draws exactly the numbers written.

use serde_json::{Value, json};

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Standard base64 (RFC 4648 §4, with `=` padding).
pub fn base64(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(char::from(ALPHABET[(n >> (18 - 6 * k)) as usize & 63]));
            } else {
                out.push('=');
            }
        }
    }
    out
}

fn array(kind: &str, length: usize, bytes: &[u8]) -> Value {
    json!({ "type": kind, "length": length, "base64": base64(bytes) })
}

/// A `Float64Array`: exact.
pub fn f64s(values: &[f64]) -> Value {
    let bytes: Vec<u8> = values.iter().flat_map(|x| x.to_le_bytes()).collect();
    array("f64", values.len(), &bytes)
}

/// A `Float32Array`: each value rounded to the nearest f32 (NaN stays NaN).
pub fn f32s(values: &[f64]) -> Value {
    let bytes: Vec<u8> = values
        .iter()
        .flat_map(|&x| (x as f32).to_le_bytes())
        .collect();
    array("f32", values.len(), &bytes)
}

/// A `Uint16Array`.
pub fn u16s(values: &[u16]) -> Value {
    let bytes: Vec<u8> = values.iter().flat_map(|x| x.to_le_bytes()).collect();
    array("u16", values.len(), &bytes)
}

/// A `Uint32Array`.
pub fn u32s(values: &[u32]) -> Value {
    let bytes: Vec<u8> = values.iter().flat_map(|x| x.to_le_bytes()).collect();
    array("u32", values.len(), &bytes)
}

/// The inverse of [`base64`], for the tests (`None` for anything but padded standard base64).
#[cfg(test)]
pub fn decode_base64(text: &str) -> Option<Vec<u8>> {
    let value = |c: u8| ALPHABET.iter().position(|&a| a == c).map(|v| v as u32);
    if !text.len().is_multiple_of(4) {
        return None;
    }
    let mut out = Vec::with_capacity(text.len() / 4 * 3);
    for quad in text.as_bytes().chunks(4) {
        let pad = quad.iter().rev().take_while(|&&c| c == b'=').count();
        let mut n = 0u32;
        for &c in &quad[..4 - pad] {
            n = (n << 6) | value(c)?;
        }
        n <<= 6 * pad as u32;
        out.extend_from_slice(&n.to_be_bytes()[1..4 - pad]);
    }
    Some(out)
}

/// The numbers of an array written by this module, as f64, for the tests.
#[cfg(test)]
pub fn decode(array: &Value) -> Option<Vec<f64>> {
    let bytes = decode_base64(array["base64"].as_str()?)?;
    let values: Vec<f64> = match array["type"].as_str()? {
        "f64" => bytes
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
            .collect(),
        "f32" => bytes
            .chunks_exact(4)
            .map(|c| f64::from(f32::from_le_bytes(c.try_into().unwrap_or([0; 4]))))
            .collect(),
        "u32" => bytes
            .chunks_exact(4)
            .map(|c| f64::from(u32::from_le_bytes(c.try_into().unwrap_or([0; 4]))))
            .collect(),
        "u16" => bytes
            .chunks_exact(2)
            .map(|c| f64::from(u16::from_le_bytes([c[0], c[1]])))
            .collect(),
        _ => return None,
    };
    (values.len() as u64 == array["length"].as_u64()?).then_some(values)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_the_rfc_4648_vectors() {
        let vectors = [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ];
        for (plain, encoded) in vectors {
            assert_eq!(base64(plain.as_bytes()), encoded);
            assert_eq!(decode_base64(encoded).unwrap(), plain.as_bytes());
        }
        let all: Vec<u8> = (0..=255).collect();
        assert_eq!(decode_base64(&base64(&all)).unwrap(), all);
    }

    #[test]
    fn arrays_round_trip_at_their_precision() {
        let x = [0.1, -2.5e-7, 1234.5678, f64::NAN];
        let back = decode(&f64s(&x)).unwrap();
        assert_eq!(back[..3], x[..3]);
        assert!(back[3].is_nan());
        let back = decode(&f32s(&x)).unwrap();
        for (a, b) in back.iter().zip(&x).take(3) {
            assert_eq!(*a, f64::from(*b as f32));
        }
        assert_eq!(decode(&u16s(&[0, 1, 65535])).unwrap(), [0.0, 1.0, 65535.0]);
        assert_eq!(decode(&u32s(&[7, 1 << 31])).unwrap(), [7.0, 2147483648.0]);
    }
}
