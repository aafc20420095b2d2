//! A CDR encoder for ROS 2 messages: little-endian plain CDR (XCDR1, the `cdr` message encoding
//! of rosbag2 and of every ROS 2 middleware), written by hand because the messages trajopt
//! writes need only a handful of rules:
//!
//! - a 4-byte encapsulation header `00 01 00 00` (CDR, little-endian, no options) first;
//! - every primitive aligned to its own size (1, 2, 4 or 8 bytes), measured from the end of that
//!   header, with zero bytes as padding;
//! - a `string` is a `uint32` length that counts the terminating NUL, the UTF-8 bytes, then NUL;
//! - a sequence (`T[]`) is a `uint32` element count, then the elements, each aligned as its type;
//! - a nested message is its fields in order, with no padding of its own.
//!
//! Sizes are checked: a sequence or string longer than `u32::MAX` is an error, not a wrap.

/// The encapsulation header of little-endian plain CDR.
pub const HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// A sequence or string too long for CDR's `uint32` length.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TooLong(pub usize);

impl std::fmt::Display for TooLong {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "a CDR sequence of {} elements is longer than 2³² − 1",
            self.0
        )
    }
}

impl std::error::Error for TooLong {}

/// One message being encoded.
#[derive(Clone, Debug)]
pub struct Cdr {
    buf: Vec<u8>,
}

impl Default for Cdr {
    fn default() -> Self {
        Cdr::new()
    }
}

impl Cdr {
    /// An empty message: the encapsulation header only.
    pub fn new() -> Self {
        Cdr {
            buf: HEADER.to_vec(),
        }
    }

    /// The encoded message, header included.
    pub fn into_bytes(self) -> Vec<u8> {
        self.buf
    }

    /// Zero padding up to a multiple of `n` bytes past the header.
    fn align(&mut self, n: usize) {
        let offset = self.buf.len() - HEADER.len();
        let pad = (n - offset % n) % n;
        self.buf.resize(self.buf.len() + pad, 0);
    }

    pub fn u32(&mut self, v: u32) -> &mut Self {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
        self
    }

    pub fn i32(&mut self, v: i32) -> &mut Self {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
        self
    }

    pub fn f64(&mut self, v: f64) -> &mut Self {
        self.align(8);
        self.buf.extend_from_slice(&v.to_le_bytes());
        self
    }

    /// A sequence length (or a string's length with its NUL).
    pub fn len(&mut self, n: usize) -> Result<&mut Self, TooLong> {
        let n = u32::try_from(n).map_err(|_| TooLong(n))?;
        Ok(self.u32(n))
    }

    pub fn string(&mut self, s: &str) -> Result<&mut Self, TooLong> {
        self.len(s.len() + 1)?;
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(0);
        Ok(self)
    }

    /// `float64[]`.
    pub fn f64s(&mut self, values: &[f64]) -> Result<&mut Self, TooLong> {
        self.len(values.len())?;
        for &v in values {
            self.f64(v);
        }
        Ok(self)
    }

    /// `string[]`.
    pub fn strings<S: AsRef<str>>(&mut self, values: &[S]) -> Result<&mut Self, TooLong> {
        self.len(values.len())?;
        for s in values {
            self.string(s.as_ref())?;
        }
        Ok(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alignment_is_counted_from_the_end_of_the_header() {
        let mut c = Cdr::new();
        c.string("ab").unwrap().f64(1.0);
        // u32 3, "ab\0", one pad byte to offset 8, then the double.
        assert_eq!(
            c.into_bytes(),
            [
                0, 1, 0, 0, 3, 0, 0, 0, b'a', b'b', 0, 0, 0, 0, 0, 0, 0, 0, 0xf0, 0x3f
            ]
        );
        let mut c = Cdr::new();
        c.i32(-1).f64s(&[]).unwrap().f64s(&[2.0]).unwrap();
        let b = c.into_bytes();
        // -1, count 0, count 1 (offset 8), the double at offset 12 → padded to 16.
        assert_eq!(&b[4..8], &[0xff; 4]);
        assert_eq!(&b[8..12], &[0; 4]);
        assert_eq!(&b[12..16], &[1, 0, 0, 0]);
        assert_eq!(b.len(), 4 + 16 + 8);
        assert_eq!(&b[20..], &2.0f64.to_le_bytes());
    }

    #[test]
    fn an_empty_string_is_its_nul() {
        let mut c = Cdr::new();
        c.string("").unwrap().strings(&["x"]).unwrap();
        assert_eq!(
            c.into_bytes(),
            [
                0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, b'x', 0
            ]
        );
    }
}
