//! Reading OBJ and MTL text as bytes: lines (LF or CRLF, `\` continuation), comments,
//! UTF-8 checks, numbers, and the warnings a file collects.
//!
//! The scanner works on bytes, not `&str`: most of a large file is digits, and checking
//! it as UTF-8 first would read every byte twice. Lines are found with `memchr` (a SIMD
//! search for `\n`), and numbers are parsed straight from the bytes with `fast-float2`,
//! which rounds exactly as Rust's own `str::parse::<f32>` does (the nearest `f32`), only
//! faster. Anything unusual on a line (a byte that is not ASCII, a number either parser
//! rejects) goes to the general path, which decodes the line and names the problem.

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
    loop {
        let end = memchr::memchr(b'\n', &bytes[at..]).map_or(bytes.len(), |i| at + i);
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
        if end == bytes.len() {
            break;
        }
        at = end + 1;
        line_no += 1;
    }
    if !pending.is_empty() {
        f(&pending, pending_line)?;
    }
    Ok(line_no - first_line + 1)
}

/// The first word of a statement (up to white space), or an empty slice for a blank line
/// or a comment. Every path that looks at keywords uses this, so they always agree.
#[inline]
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

/// A cursor over the words of one statement, for the fast paths: it never fails, it only
/// says "not here" (`None`), and the caller then hands the whole line to the general path.
pub(crate) struct Words<'a> {
    rest: &'a [u8],
}

impl<'a> Words<'a> {
    pub fn new(rest: &'a [u8]) -> Self {
        Words { rest }
    }

    /// The next word; `Ok(None)` at the end of the statement or at a comment; `Err(())`
    /// if the comment holds bytes that are not ASCII (the general path checks those).
    #[inline]
    pub fn next_word(&mut self) -> Result<Option<&'a [u8]>, ()> {
        let start = self.rest.iter().position(|&b| !is_space(b)).unwrap_or(self.rest.len());
        let rest = &self.rest[start..];
        if rest.is_empty() {
            self.rest = rest;
            return Ok(None);
        }
        if rest[0] == b'#' {
            self.rest = &[];
            return if rest.is_ascii() { Ok(None) } else { Err(()) };
        }
        let end = rest.iter().position(|&b| is_space(b)).unwrap_or(rest.len());
        self.rest = &rest[end..];
        Ok(Some(&rest[..end]))
    }
}

/// A finite `f32` from one word, exactly as `str::parse::<f32>` gives it, or `None` (not a
/// number, not finite, or a form only the general path reads).
#[inline]
pub(crate) fn fast_number(word: &[u8]) -> Option<f32> {
    if let Some(x) = short_decimal(word) {
        return Some(x);
    }
    match fast_float2::parse::<f32, _>(word) {
        Ok(x) if x.is_finite() => Some(x),
        _ => None,
    }
}

/// Powers of ten that are exact in `f32` (5^10 < 2^24).
const POW10: [f32; 11] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10];

/// The most common number in an OBJ file, `[-]digits.digits` with at most 7 significant
/// digits and 10 after the point, the quick way: `m / 10^k` in `f32`. Both are exact in
/// `f32` (m < 10^7 < 2^24, 10^k ≤ 10^10), and IEEE division rounds correctly, so this is the
/// nearest `f32` to the decimal, as a full parser gives (Clinger's fast path). `None` for
/// everything else.
#[inline]
fn short_decimal(word: &[u8]) -> Option<f32> {
    let (negative, digits) = match word.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, word),
    };
    let (mut mantissa, mut significant, mut after_point) = (0u32, 0u32, 0usize);
    let (mut point, mut any) = (false, false);
    for &b in digits {
        if b == b'.' {
            if point {
                return None;
            }
            point = true;
            continue;
        }
        let d = b.wrapping_sub(b'0');
        if d > 9 {
            return None;
        }
        any = true;
        after_point += usize::from(point);
        if mantissa == 0 && d == 0 {
            continue; // a leading zero is not significant
        }
        mantissa = mantissa * 10 + u32::from(d);
        significant += 1;
        if significant > 7 {
            return None;
        }
    }
    if !any || after_point >= POW10.len() {
        return None;
    }
    let x = mantissa as f32 / POW10[after_point];
    Some(if negative { -x } else { x })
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
            let fast = fast_number(w);
            let std = std::str::from_utf8(w).ok().and_then(|s| s.parse::<f32>().ok()).filter(|x| x.is_finite());
            if let Some(x) = fast {
                assert_eq!(Some(x.to_bits()), std.map(f32::to_bits), "{:?}", String::from_utf8_lossy(w));
            }
        }
    }

    /// The short-decimal path on numbers as exporters print them (`{:.6}`, `%g`, 1 to 9
    /// digits with the point anywhere), against `str::parse`.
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
            let digits = 1 + (next() % 9) as usize;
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
            if let Some(x) = short_decimal(w.as_bytes()) {
                assert_eq!(x.to_bits(), w.parse::<f32>().unwrap().to_bits(), "{w}");
                checked += 1;
            }
        }
        assert!(checked > 100_000, "{checked}");
        for w in ["0.1", "0.3", "1677721", "1.000000", "-0.000000", "0.0000000001", ".5", "5.", "-.5"] {
            assert_eq!(short_decimal(w.as_bytes()).map(f32::to_bits), w.parse::<f32>().ok().map(f32::to_bits), "{w}");
        }
        for w in ["", ".", "-", "1..2", "1e5", "+1", "12345678", "0.00000000001"] {
            assert_eq!(short_decimal(w.as_bytes()), None, "{w}");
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
