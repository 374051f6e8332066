//! Reading OBJ and MTL text as bytes: lines (LF or CRLF, `\` continuation), comments,
//! UTF-8 checks, numbers, and the warnings a file collects.
//!
//! The scanner works on bytes, not `&str`: most of a large file is digits, and checking
//! it as UTF-8 first would read every byte twice. The fast path reads a line's numbers up to
//! its LF in one pass ([`fast_numbers`], [`digits`]: eight digits at a time), with
//! `fast-float2` for the numbers it does not read itself, which rounds exactly as Rust's own
//! `str::parse::<f32>` does (the nearest `f32`), only faster. The general path and the MTL
//! reader cut lines with `memchr` (a SIMD search for `\n`, [`for_each_line`]). Anything
//! unusual on a line (a byte that is not ASCII, a number either parser rejects) goes to the
//! general path, which decodes the line and names the problem.

use crate::mesh_obj::ObjWarning;

/// The most warnings kept in full; the rest are counted in a last warning.
const MAX_WARNINGS: usize = 100;

/// Collects warnings for one file; repeated kinds (unsupported statements) are counted.
#[derive(Debug, Default)]
pub(crate) struct Warnings {
    list: Vec<ObjWarning>,
    dropped: usize,
    /// (kind, first line, count, message), in the order the kinds first appear.
    counted: Vec<(String, usize, usize, String)>,
}

impl Warnings {
    pub fn new() -> Self {
        Warnings::default()
    }

    /// Adds a warning for `file` at `line`.
    pub fn push(&mut self, file: &str, line: Option<usize>, message: impl Into<String>) {
        if self.list.len() < MAX_WARNINGS {
            self.list.push(ObjWarning { file: file.to_string(), line, message: message.into() });
        } else {
            self.dropped += 1;
        }
    }

    /// Counts a warning of kind `key`; one warning per kind is emitted by `finish`.
    pub fn count(&mut self, key: &str, line: usize, message: impl FnOnce() -> String) {
        self.count_n(key, line, 1, message);
    }

    fn count_n(&mut self, key: &str, line: usize, n: usize, message: impl FnOnce() -> String) {
        if let Some(entry) = self.counted.iter_mut().find(|e| e.0 == key) {
            entry.2 += n;
        } else if self.counted.len() < 32 {
            self.counted.push((key.to_string(), line, n, message()));
        } else {
            self.dropped += n;
        }
    }

    /// Appends the warnings of the next part of the same file (parallel parsing), exactly
    /// as if they had been pushed and counted here in file order.
    #[cfg(feature = "obj-parallel")]
    pub fn append(&mut self, later: Warnings) {
        for w in later.list {
            self.push(&w.file, w.line, w.message);
        }
        self.dropped += later.dropped;
        for (key, line, n, message) in later.counted {
            self.count_n(&key, line, n, || message);
        }
    }

    /// Emits the counted warnings and the number of dropped ones.
    pub fn finish(mut self, file: &str) -> Vec<ObjWarning> {
        for (_, line, n, message) in std::mem::take(&mut self.counted) {
            let more = if n > 1 { format!(" ({n} such lines, the first here)") } else { String::new() };
            self.push(file, Some(line), format!("{message}{more}"));
        }
        if self.dropped > 0 {
            let n = self.dropped;
            self.list.push(ObjWarning { file: file.to_string(), line: None, message: format!("{n} more warnings") });
        }
        self.list
    }
}

/// White space between words: what `u8::is_ascii_whitespace` and `str::split_ascii_whitespace`
/// accept (space, tab, LF, form feed, CR; not the vertical tab).
#[inline]
pub(crate) fn is_space(b: u8) -> bool {
    b.is_ascii_whitespace()
}

/// Whether the line ends in a `\` that joins the next line to it (before an optional CR).
#[inline]
pub(crate) fn continues(line: &[u8]) -> bool {
    let line = line.strip_suffix(b"\r").unwrap_or(line);
    line.last() == Some(&b'\\')
}

/// Cuts `bytes` into statements: LF or CRLF endings, a trailing `\` joins the next line
/// (the OBJ continuation), and the line number given is the first line of the statement,
/// counted from `first_line`. Returns the number of lines (`\n` bytes plus one).
pub(crate) fn for_each_line<E>(
    bytes: &[u8],
    first_line: usize,
    mut f: impl FnMut(&[u8], usize) -> Result<(), E>,
) -> Result<usize, E> {
    let mut pending: Vec<u8> = Vec::new();
    let mut pending_line = 0;
    let mut line_no = first_line;
    let mut at = 0;
    // As `bytes.split(b'\n')`: the piece after the last `\n` is a line too (often empty).
    // One iterator over the whole text: a new search per line would pay the SIMD set-up
    // of `memchr` for every 30-byte line.
    let ends = memchr::memchr_iter(b'\n', bytes).chain(std::iter::once(bytes.len()));
    for end in ends {
        let raw = &bytes[at..end];
        let raw = raw.strip_suffix(b"\r").unwrap_or(raw);
        if let Some(head) = raw.strip_suffix(b"\\") {
            if pending.is_empty() {
                pending_line = line_no;
            }
            pending.extend_from_slice(head);
            pending.push(b' ');
        } else if pending.is_empty() {
            f(raw, line_no)?;
        } else {
            pending.extend_from_slice(raw);
            f(&pending, pending_line)?;
            pending.clear();
        }
        at = end + 1;
        line_no += 1;
    }
    if !pending.is_empty() {
        f(&pending, pending_line)?;
    }
    Ok(line_no - first_line)
}

/// The first word of a statement (up to ASCII white space), or an empty slice for a blank
/// line or a comment: the keyword exactly as the general path finds it (it splits the
/// decoded line at ASCII white space, and a comment can only start a word). The first pass
/// of parallel parsing counts the `v`, `vt` and `vn` statements of each piece with it.
#[inline]
#[cfg_attr(not(feature = "obj-parallel"), allow(dead_code))]
pub(crate) fn keyword(line: &[u8]) -> &[u8] {
    let start = line.iter().position(|&b| !is_space(b)).unwrap_or(line.len());
    let rest = &line[start..];
    let end = rest.iter().position(|&b| is_space(b)).unwrap_or(rest.len());
    if rest.first() == Some(&b'#') {
        &[]
    } else {
        &rest[..end]
    }
}

/// Splits off a comment: `#` at the start of the line or after white space. (`1.#IND`, the
/// way old Windows programs print NaN, is then a bad number, not a number and a comment.)
pub(crate) fn strip_comment(line: &[u8]) -> (&[u8], &[u8]) {
    let mut at = None;
    for (i, &b) in line.iter().enumerate() {
        if b == b'#' && (i == 0 || line[i - 1].is_ascii_whitespace()) {
            at = Some(i);
            break;
        }
    }
    match at {
        Some(i) => (&line[..i], &line[i..]),
        None => (line, &[]),
    }
}

/// Decodes a statement as UTF-8. A non-UTF-8 byte in a comment is ignored with a warning
/// (tobj rejects the whole file for it); in a statement it is replaced by U+FFFD with a
/// warning, so a name still loads and a number fails with an error on this line.
pub(crate) fn decode<'a>(
    line: &'a [u8],
    line_no: usize,
    file: &str,
    warnings: &mut Warnings,
) -> std::borrow::Cow<'a, str> {
    let (statement, comment) = strip_comment(line);
    if !comment.is_ascii() && std::str::from_utf8(comment).is_err() {
        warnings.push(file, Some(line_no), "a comment holds bytes that are not UTF-8; it is ignored");
    }
    match std::str::from_utf8(statement) {
        Ok(s) => std::borrow::Cow::Borrowed(s),
        Err(e) => {
            warnings.push(
                file,
                Some(line_no),
                format!(
                    "byte {} is not UTF-8; it was replaced by U+FFFD (save the file as UTF-8)",
                    e.valid_up_to() + 1
                ),
            );
            String::from_utf8_lossy(statement)
        }
    }
}

/// A finite `f32`, or a message saying why `tok` is not one (the general path).
pub(crate) fn number(tok: &str) -> std::result::Result<f32, String> {
    match tok.parse::<f32>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(format!("`{tok}` is not a finite number (NaN and infinity are not valid coordinates)")),
        Err(_) if tok.contains("#IND") || tok.contains("#INF") || tok.contains("#QNAN") => {
            Err(format!("`{tok}` is how some programs print NaN or infinity; it is not a valid coordinate"))
        }
        Err(_) => Err(format!("cannot read `{tok}` as a number")),
    }
}

/// Powers of ten that are exact in `f32` (5^10 < 2^24).
const POW10: [f32; 11] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10];

/// White space inside a line: space, tab, CR, form feed (the `u8::is_ascii_whitespace` set
/// without the LF that ends a line).
#[inline]
pub(crate) fn is_blank(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\x0c')
}

/// Where a statement that the fast path has read ends, at `s[i..]`: blanks, then the LF
/// (or the end of the text), possibly after a comment. The bytes used up to and including
/// the LF, or `None` if something else follows, or the comment holds bytes that are not
/// ASCII or ends in a `\` that continues it (the general path deals with those).
#[inline]
pub(crate) fn statement_end(s: &[u8], mut i: usize) -> Option<usize> {
    while i < s.len() && is_blank(s[i]) {
        i += 1;
    }
    match s.get(i) {
        None => Some(s.len()),
        Some(b'\n') => Some(i + 1),
        Some(b'#') => {
            let end = memchr::memchr(b'\n', &s[i..]).map_or(s.len(), |k| i + k);
            let comment = &s[i..end];
            (comment.is_ascii() && !continues(comment)).then_some((end + 1).min(s.len()))
        }
        Some(_) => None,
    }
}

/// The fast path's numbers, read from the text after a keyword: up to `N` finite `f32`s
/// separated by blanks, up to the end of the line (a comment may follow), exactly as
/// `str::parse::<f32>` reads them. Returns them, how many there were, and the bytes used up
/// to and including the LF; `None` for more than `N`, a word that is not a finite number,
/// or anything [`statement_end`] refuses.
///
/// The common form, `[-]digits[.digits]` whose digits read as one integer m are at most
/// 2^24, with at most 10 after the point, is read in the same pass that finds the word:
/// `m / 10^k` in `f32`. Both are exact in `f32` (every integer up to 2^24 is, and 10^k ≤
/// 10^10 is) and IEEE division rounds correctly, so that is the nearest `f32` to the
/// decimal, as a full parser gives (Clinger's fast path). Every other word (exponents,
/// more digits, a `+`) goes to `fast-float2`, which rounds exactly as well.
#[inline]
pub(crate) fn fast_numbers<const N: usize>(s: &[u8]) -> Option<([f32; N], usize, usize)> {
    let mut values = [0.0f32; N];
    let (mut n, mut i) = (0, 0);
    loop {
        while i < s.len() && is_blank(s[i]) {
            i += 1;
        }
        if matches!(s.get(i), None | Some(b'\n' | b'#')) {
            return Some((values, n, statement_end(s, i)?));
        }
        if n == N {
            return None;
        }
        let start = i;
        let negative = s[i] == b'-';
        i += usize::from(negative);
        // The whole part is one or two digits in most files: read those directly.
        let (whole, a) = match (s.get(i).map(|b| b.wrapping_sub(b'0')), s.get(i + 1).map(|b| b.wrapping_sub(b'0'))) {
            (Some(d), Some(e)) if d <= 9 && e > 9 => (u64::from(d), 1),
            (Some(d), None) if d <= 9 => (u64::from(d), 1),
            _ => digits(&s[i..]),
        };
        i += a;
        let (mut fraction, mut b) = (0, 0);
        if s.get(i) == Some(&b'.') {
            (fraction, b) = digits(&s[i + 1..]);
            i += 1 + b;
        }
        let ends = s.get(i).is_none_or(|&c| is_space(c));
        // The digits as one integer: at most 19 of them fit in u64 without overflow.
        let mantissa = (a + b <= 19).then(|| whole * POW10_U64[b] + fraction);
        values[n] = match mantissa {
            Some(m) if ends && a + b > 0 && m <= 1 << 24 && b < POW10.len() => {
                let x = m as f32 / POW10[b];
                if negative {
                    -x
                } else {
                    x
                }
            }
            _ => {
                while i < s.len() && !is_space(s[i]) {
                    i += 1;
                }
                match fast_float2::parse::<f32, _>(&s[start..i]) {
                    Ok(x) if x.is_finite() => x,
                    _ => return None,
                }
            }
        };
        n += 1;
    }
}

/// The decimal digits at the start of `s`: their value (wrapping beyond 19 digits, which
/// callers refuse) and how many there are.
///
/// Eight bytes are looked at at once where the text allows ("SWAR", SIMD within a
/// register): a byte is a digit when subtracting `'0'` does not wrap and adding `0x46`
/// does not reach `0x80`; the lowest byte where either shows is the first non-digit (a
/// borrow or carry only moves towards later bytes, so it cannot hide an earlier one). The
/// digits before it are then combined by three multiplications instead of one per digit.
#[inline]
pub(crate) fn digits(s: &[u8]) -> (u64, usize) {
    let (mut value, mut n) = (0u64, 0usize);
    while let Some(chunk) = s.get(n..n + 8).and_then(|c| <[u8; 8]>::try_from(c).ok()) {
        let word = u64::from_le_bytes(chunk);
        let x = word.wrapping_sub(0x3030_3030_3030_3030);
        let not_digit = (x | word.wrapping_add(0x4646_4646_4646_4646)) & 0x8080_8080_8080_8080;
        let k = (not_digit.trailing_zeros() / 8) as usize; // 8 when all eight are digits
        if k == 0 {
            return (value, n);
        }
        // Keep the k digits, moved to the top (the first digit is the lowest byte), so the
        // bytes below them read as leading zeros.
        let top = x << (8 * (8 - k));
        value = value.wrapping_mul(POW10_U64[k]).wrapping_add(eight_digits(top));
        n += k;
        if k < 8 {
            return (value, n);
        }
    }
    for &b in &s[n..] {
        let d = b.wrapping_sub(b'0');
        if d > 9 {
            break;
        }
        value = value.wrapping_mul(10).wrapping_add(u64::from(d));
        n += 1;
    }
    (value, n)
}

/// Powers of ten as integers, 10^0 to 10^19 (the largest below 2^64).
const POW10_U64: [u64; 20] = {
    let mut p = [1u64; 20];
    let mut i = 1;
    while i < 20 {
        p[i] = p[i - 1] * 10;
        i += 1;
    }
    p
};

/// The value of eight digit values 0 to 9 held in the bytes of `x`, the first (most
/// significant) in the lowest byte: pairs, then fours, then all eight, each step one
/// multiplication on the whole register (as in `fast_float` and simdjson).
#[inline]
fn eight_digits(x: u64) -> u64 {
    let x = x.wrapping_mul(10).wrapping_add(x >> 8); // pairs: 10 a + b in every other byte
    let pairs = x & 0x0000_00FF_0000_00FF;
    let pairs2 = (x >> 16) & 0x0000_00FF_0000_00FF;
    let x = pairs.wrapping_mul(100 + (1_000_000 << 32)).wrapping_add(pairs2.wrapping_mul(1 + (10_000 << 32)));
    (x >> 32) & 0xFFFF_FFFF
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comments_start_only_at_a_word() {
        assert_eq!(strip_comment(b"v 1 2 3 # c").0, b"v 1 2 3 ");
        assert_eq!(strip_comment(b"v 1.#IND 0 0").0, b"v 1.#IND 0 0");
        assert!(number("1.#IND").unwrap_err().contains("NaN"));
        assert_eq!(number(".5"), Ok(0.5));
        assert_eq!(number("-1e-3"), Ok(-0.001));
        assert!(number("nan").is_err() && number("inf").is_err() && number("1e39").is_err());
        assert_eq!(keyword(b"  vt 1 2"), b"vt");
        assert_eq!(keyword(b"#v 1 2 3"), b"");
        assert_eq!(keyword(b"v#x 1"), b"v#x");
        assert_eq!(keyword(b"\x0bv 1"), b"\x0bv");
    }

    /// The fast float parser must accept only what `str::parse::<f32>` accepts and give the
    /// same bits, or the two paths would load different meshes. Every word of up to four
    /// characters over an alphabet of digits, signs, dots, exponents and the letters of
    /// `inf`/`nan`, plus long and edge-case numbers.
    #[test]
    fn fast_numbers_agree_with_std() {
        let alphabet = b"0159.+-eEinfaINF#x";
        let mut words: Vec<Vec<u8>> = vec![Vec::new()];
        let mut all = Vec::new();
        for _ in 0..4 {
            let mut next = Vec::new();
            for w in &words {
                for &c in alphabet {
                    let mut v = w.clone();
                    v.push(c);
                    next.push(v);
                }
            }
            all.extend(next.iter().cloned());
            words = next;
        }
        for w in [
            "3.4028235e38",
            "3.4028236e38",
            "1.17549435e-38",
            "1e-45",
            "7e-46",
            "0.000000000000000000000000000000000000000000001401298464324817",
            "123456789012345678901234567890",
            "0.1000000000000000055511151231257827021181583404541015625",
            "-0",
            "+.5",
            "1.e5",
            ".e5",
            "1e+",
            "infinity",
            "-Infinity",
            "NaN",
            "1_0",
            "0x10",
            "1,5",
        ] {
            all.push(w.as_bytes().to_vec());
        }
        for w in &all {
            let fast = fast_numbers::<1>(w).filter(|r| r.1 == 1).map(|r| r.0[0]);
            let std = std::str::from_utf8(w).ok().and_then(|s| s.parse::<f32>().ok()).filter(|x| x.is_finite());
            if let Some(x) = fast {
                assert_eq!(Some(x.to_bits()), std.map(f32::to_bits), "{:?}", String::from_utf8_lossy(w));
            }
        }
    }

    /// Numbers as exporters print them (`{:.6}`, `%g`: 1 to 10 digits, the point anywhere,
    /// a sign) against `str::parse`, and the cases around the short path's limits.
    #[test]
    fn short_decimals_agree_with_std() {
        let mut state = 0x1234_5678_9abc_def0u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut checked = 0;
        for _ in 0..400_000 {
            let digits = 1 + (next() % 10) as usize;
            let point = (next() % (digits as u64 + 2)) as usize;
            let mut w = String::new();
            if next() % 2 == 0 {
                w.push('-');
            }
            for k in 0..digits {
                if k == point {
                    w.push('.');
                }
                w.push(char::from(b'0' + (next() % 10) as u8));
            }
            let (x, n, _) = fast_numbers::<1>(w.as_bytes()).unwrap();
            assert_eq!((n, x[0].to_bits()), (1, w.parse::<f32>().unwrap().to_bits()), "{w}");
            checked += 1;
        }
        assert_eq!(checked, 400_000);
        let one = |w: &str| fast_numbers::<1>(w.as_bytes()).map(|r| (r.1, r.0[0].to_bits()));
        for w in ["0.1", "0.3", "16777216", "16777217", "16.777216", "99.999999", "1.000000", "-0.000000", "1e-3"] {
            assert_eq!(one(w), Some((1, w.parse::<f32>().unwrap().to_bits())), "{w}");
        }
        for w in [".5", "5.", "-.5", "+1", "0.00000000001", "123456789012345678901234567890.5"] {
            assert_eq!(one(w), Some((1, w.parse::<f32>().unwrap().to_bits())), "{w}");
        }
        for w in [".", "-", "1..2", "1.#IND", "1e", "nan", "inf", "1e39", "0x1", "1,5"] {
            assert_eq!(one(w), None, "{w}");
        }
        assert_eq!(one(""), Some((0, 0)));
        // Up to the end of the line, comment included; the next line is not read.
        let text = b" 1 -2.5\t3e1 # note\nv 4 5 6\n";
        assert_eq!(fast_numbers::<3>(text), Some(([1.0, -2.5, 30.0], 3, 19)));
        assert_eq!(fast_numbers::<3>(b"1 2\r\n"), Some(([1.0, 2.0, 0.0], 2, 5)));
        assert_eq!(fast_numbers::<2>(b"1 2 3"), None);
        assert_eq!(fast_numbers::<3>("1 2 # caf\u{e9}".as_bytes()), None);
        assert_eq!(fast_numbers::<3>(b"1 2 # continued \\\n3\n"), None);
        assert_eq!(fast_numbers::<3>(b"1 2 \\\n3\n"), None);
    }

    #[test]
    fn digits_are_counted_and_read_eight_at_a_time() {
        for w in [
            "",
            "x",
            "0",
            "7/",
            "12345678",
            "123456789",
            "1234567/8",
            "00000000000000000001 ",
            "99999999999999999",
            "1 2",
        ] {
            let n = w.bytes().take_while(u8::is_ascii_digit).count();
            let value = w[..n].parse::<u64>().unwrap_or(0);
            assert_eq!(digits(w.as_bytes()), (value, n), "{w:?}");
        }
        // Every byte value after two digits, inside one group of eight: a digit continues the
        // run, anything else ends it there.
        for b in 0..=255u8 {
            let w = [b'4', b'2', b, b'1', b'1', b'1', b'1', b'1', b'1', b'1'];
            let expect =
                if b.is_ascii_digit() { (format!("42{}1111111", b - b'0').parse().unwrap(), 10) } else { (42, 2) };
            assert_eq!(digits(&w), expect, "{b}");
        }
    }

    #[test]
    fn lines_split_as_the_format_says() {
        let mut seen = Vec::new();
        let n = for_each_line::<()>(b"a\r\nb \\\nc\n\\\nd\n", 1, |l, no| {
            seen.push((String::from_utf8_lossy(l).into_owned(), no));
            Ok(())
        })
        .unwrap();
        assert_eq!(n, 6);
        let expected = [("a", 1), ("b  c", 2), (" d", 4), ("", 6)];
        assert_eq!(seen, expected.map(|(s, n)| (s.to_string(), n)));
    }
}
