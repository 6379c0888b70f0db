//! A CDR encoder for ROS 2 messages: the 4-byte encapsulation header `00 01 00 00` (plain CDR,
//! little-endian) followed by the fields in declaration order, each primitive aligned to its
//! own size (1, 2, 4 or 8 bytes) relative to the first byte after the header; strings as a
//! `u32` length that counts the terminating NUL, the bytes and the NUL; sequences as a `u32`
//! element count followed by the elements; fixed-size arrays as the elements alone.

/// The encapsulation header of a little-endian plain-CDR payload (`CDR_LE`).
pub const CDR_LE_HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// Builds one CDR payload.
#[derive(Debug, Clone)]
pub struct CdrWriter {
    buf: Vec<u8>,
}

impl Default for CdrWriter {
    fn default() -> Self {
        Self::new()
    }
}

impl CdrWriter {
    /// A payload holding only the encapsulation header.
    pub fn new() -> Self {
        CdrWriter {
            buf: CDR_LE_HEADER.to_vec(),
        }
    }

    /// Bytes written after the header (the offset alignment is measured from).
    pub fn body_len(&self) -> usize {
        self.buf.len() - CDR_LE_HEADER.len()
    }

    /// Pads with zero bytes until the body length is a multiple of `n` (1, 2, 4 or 8).
    pub fn align(&mut self, n: usize) {
        let rem = self.body_len() % n;
        if rem != 0 {
            self.buf.resize(self.buf.len() + (n - rem), 0);
        }
    }

    /// A `uint8` / `byte` / `char`.
    pub fn u8(&mut self, v: u8) {
        self.buf.push(v);
    }

    /// An `int8`.
    pub fn i8(&mut self, v: i8) {
        self.buf.push(v as u8);
    }

    /// A `bool` (one byte, 0 or 1).
    pub fn bool(&mut self, v: bool) {
        self.buf.push(u8::from(v));
    }

    /// A `uint16`, 2-byte aligned.
    pub fn u16(&mut self, v: u16) {
        self.align(2);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// An `int16`, 2-byte aligned.
    pub fn i16(&mut self, v: i16) {
        self.align(2);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A `uint32`, 4-byte aligned.
    pub fn u32(&mut self, v: u32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// An `int32`, 4-byte aligned.
    pub fn i32(&mut self, v: i32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A `uint64`, 8-byte aligned.
    pub fn u64(&mut self, v: u64) {
        self.align(8);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// An `int64`, 8-byte aligned.
    pub fn i64(&mut self, v: i64) {
        self.align(8);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A `float32`, 4-byte aligned.
    pub fn f32(&mut self, v: f32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A `float64`, 8-byte aligned.
    pub fn f64(&mut self, v: f64) {
        self.align(8);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A `string`: `u32` length including the NUL, the UTF-8 bytes, a NUL.
    ///
    /// # Panics
    /// When the string is longer than `u32::MAX - 1` bytes.
    pub fn string(&mut self, s: &str) {
        self.seq_len(s.len() + 1);
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(0);
    }

    /// The element count that starts a sequence (`T[]`).
    ///
    /// # Panics
    /// When `n` exceeds `u32::MAX` (CDR cannot represent it).
    pub fn seq_len(&mut self, n: usize) {
        let n = u32::try_from(n).expect("CDR sequence longer than u32::MAX");
        self.u32(n);
    }

    /// A `uint8[]` sequence: count and raw bytes.
    pub fn u8_seq(&mut self, v: &[u8]) {
        self.seq_len(v.len());
        self.buf.extend_from_slice(v);
    }

    /// An `int8[]` sequence: count and raw bytes.
    pub fn i8_seq(&mut self, v: &[i8]) {
        self.seq_len(v.len());
        self.buf.extend(v.iter().map(|&x| x as u8));
    }

    /// A `float64[]` sequence: count, then each value 8-byte aligned.
    pub fn f64_seq(&mut self, v: &[f64]) {
        self.seq_len(v.len());
        self.f64_array(v);
    }

    /// A fixed-size `float64[N]` array: the values alone, each 8-byte aligned.
    pub fn f64_array(&mut self, v: &[f64]) {
        for &x in v {
            self.f64(x);
        }
    }

    /// A `string[]` sequence.
    pub fn string_seq(&mut self, v: &[String]) {
        self.seq_len(v.len());
        for s in v {
            self.string(s);
        }
    }

    /// The payload: header and body.
    pub fn finish(self) -> Vec<u8> {
        self.buf
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_only() {
        assert_eq!(CdrWriter::new().finish(), vec![0, 1, 0, 0]);
    }

    #[test]
    fn alignment_counts_from_after_the_header() {
        // u8 at body offset 0, then a u32 pads to offset 4, then f64 pads to offset 8.
        let mut w = CdrWriter::new();
        w.u8(0xAB);
        w.u32(0x0102_0304);
        w.f64(1.0);
        let want: Vec<u8> = [
            &[0, 1, 0, 0][..],
            &[0xAB, 0, 0, 0],
            &[0x04, 0x03, 0x02, 0x01],
            &1.0f64.to_le_bytes(),
        ]
        .concat();
        assert_eq!(w.finish(), want);
        // A u32 after five bytes pads three; an f64 after twelve pads four.
        let mut w = CdrWriter::new();
        w.u32(7);
        w.u8(1);
        w.u32(9);
        w.f64(-2.5);
        let b = w.finish();
        assert_eq!(b.len(), 4 + 16 + 8);
        assert_eq!(&b[4..8], &[7, 0, 0, 0]);
        assert_eq!(&b[8..12], &[1, 0, 0, 0]);
        assert_eq!(&b[12..16], &[9, 0, 0, 0]);
        assert_eq!(&b[16..20], &[0, 0, 0, 0]);
        assert_eq!(&b[20..28], &(-2.5f64).to_le_bytes());
    }

    #[test]
    fn small_integers_and_bool() {
        let mut w = CdrWriter::new();
        w.bool(true);
        w.i16(-2);
        w.i8(-1);
        w.u16(0x0A0B);
        w.i32(-3);
        w.u64(1);
        w.i64(-1);
        w.f32(1.5);
        let b = w.finish();
        let want: [u8; 36] = [
            1, 0, 0xFE, 0xFF, // bool at 0, pad, i16 −2 at 2
            0xFF, 0, 0x0B, 0x0A, // i8 −1 at 4, pad, u16 at 6
            0xFD, 0xFF, 0xFF, 0xFF, // i32 −3 at 8
            0, 0, 0, 0, // pad to 16
            1, 0, 0, 0, 0, 0, 0, 0, // u64 1 at 16
            0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, // i64 −1 at 24
            0x00, 0x00, 0xC0, 0x3F, // f32 1.5 at 32
        ];
        assert_eq!(&b[4..], &want[..]);
    }

    #[test]
    fn strings_count_the_nul() {
        let mut w = CdrWriter::new();
        w.string("map");
        w.string("");
        let b = w.finish();
        assert_eq!(
            &b[4..],
            &[4, 0, 0, 0, b'm', b'a', b'p', 0, 1, 0, 0, 0, 0][..]
        );
    }

    #[test]
    fn sequences() {
        let mut w = CdrWriter::new();
        w.u8_seq(&[9, 8, 7]);
        w.f64_seq(&[0.5]);
        w.i8_seq(&[-1, 100]);
        w.string_seq(&["a".to_string(), "bc".to_string()]);
        let b = w.finish();
        let mut want = vec![3, 0, 0, 0, 9, 8, 7, 0]; // count, bytes, pad to 8
        want.extend([1, 0, 0, 0, 0, 0, 0, 0]); // count 1 at 8, pad to 16
        want.extend(0.5f64.to_le_bytes()); // 16..24
        want.extend([2, 0, 0, 0, 0xFF, 100, 0, 0]); // 24: count, two bytes, pad
        want.extend([2, 0, 0, 0]); // 32: two strings
        want.extend([2, 0, 0, 0, b'a', 0, 0, 0]); // "a" + NUL, pad
        want.extend([3, 0, 0, 0, b'b', b'c', 0]); // "bc" + NUL
        assert_eq!(&b[4..], &want[..]);
    }
}
