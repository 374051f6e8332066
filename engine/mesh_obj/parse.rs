//! parvo's OBJ line scanner: reads every statement of an `.obj` file, validates it and
//! reports problems with the file name and the line number.
//!
//! tobj reports no line numbers, fails a whole file on one non-UTF-8 byte in a comment,
//! reads `v x y z w` differently from version to version and computes indices with
//! arithmetic that overflows (and panics in debug builds) on absurd relative indices; so
//! the geometry is scanned here, in bytes, and every index is checked with overflow-free
//! arithmetic before anything uses it.

use std::collections::HashMap;

use crate::error::{Error, Result};
use crate::mesh_obj::ObjWarning;

/// An index the corner does not have (`v//vn` has no texture coordinate).
pub(crate) const MISSING: u32 = u32::MAX;

/// Smoothing group of faces before any `s` statement: smooth, but a crease angle keeps
/// sharp edges flat. `s off` / `s 0` is group 0 (flat); `s N` is group N.
pub(crate) const SMOOTH_DEFAULT: u32 = u32::MAX;

/// The most warnings kept in full; the rest are counted in a last warning.
const MAX_WARNINGS: usize = 100;

/// One corner of a face: 0-based indices into the file's `v`, `vt` and `vn` lists.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Corner {
    pub v: u32,
    pub vt: u32,
    pub vn: u32,
}

/// One `f` statement: its corners are `corners[first..first + count]`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Face {
    pub first: u32,
    pub count: u32,
    pub line: u32,
    pub smoothing: u32,
    pub object: u32,
    pub group: u32,
    /// Index into [`RawObj::material_names`], or [`MISSING`] before any `usemtl`.
    pub material: u32,
}

/// Everything the scanner read, validated: every index is in range.
#[derive(Debug, Default)]
pub(crate) struct RawObj {
    pub positions: Vec<[f32; 3]>,
    pub texcoords: Vec<[f32; 2]>,
    /// Unit length, or exactly zero where the file's normal had no length.
    pub normals: Vec<[f32; 3]>,
    pub corners: Vec<Corner>,
    pub faces: Vec<Face>,
    pub objects: Vec<String>,
    pub groups: Vec<String>,
    pub material_names: Vec<String>,
    /// `mtllib` statements: the line and the rest of the line.
    pub mtllibs: Vec<(usize, String)>,
}

/// Collects warnings for one file; repeated kinds (unsupported statements) are counted.
pub(crate) struct Warnings {
    pub list: Vec<ObjWarning>,
    dropped: usize,
    counted: Vec<(String, usize, usize, String)>,
}

impl Warnings {
    pub fn new() -> Self {
        Warnings { list: Vec::new(), dropped: 0, counted: Vec::new() }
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
    fn count(&mut self, key: &str, line: usize, message: impl FnOnce() -> String) {
        if let Some(entry) = self.counted.iter_mut().find(|e| e.0 == key) {
            entry.2 += 1;
        } else if self.counted.len() < 32 {
            self.counted.push((key.to_string(), line, 1, message()));
        } else {
            self.dropped += 1;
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

/// Cuts `bytes` into lines: LF or CRLF endings, a trailing `\` joins the next line (the
/// OBJ continuation), and the line number reported is the first line of the statement.
pub(crate) fn for_each_line(bytes: &[u8], mut f: impl FnMut(&[u8], usize) -> Result<()>) -> Result<()> {
    let mut pending: Vec<u8> = Vec::new();
    let mut pending_line = 0;
    for (i, raw) in bytes.split(|&b| b == b'\n').enumerate() {
        let line_no = i + 1;
        let raw = raw.strip_suffix(b"\r").unwrap_or(raw);
        if let Some(head) = raw.strip_suffix(b"\\") {
            if pending.is_empty() {
                pending_line = line_no;
            }
            pending.extend_from_slice(head);
            pending.push(b' ');
            continue;
        }
        if pending.is_empty() {
            f(raw, line_no)?;
        } else {
            pending.extend_from_slice(raw);
            f(&pending, pending_line)?;
            pending.clear();
        }
    }
    if !pending.is_empty() {
        f(&pending, pending_line)?;
    }
    Ok(())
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

/// A finite `f32`, or a message saying why `tok` is not one.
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

/// Reads between `min` and `max` numbers from `tokens` (all of them).
fn numbers<'a>(
    tokens: impl Iterator<Item = &'a str>,
    min: usize,
    max: usize,
    form: &str,
) -> std::result::Result<Vec<f32>, String> {
    let values = tokens.map(number).collect::<std::result::Result<Vec<_>, _>>()?;
    if values.len() < min || values.len() > max {
        return Err(format!("expected `{form}`, found {} numbers", values.len()));
    }
    Ok(values)
}

/// Resolves one OBJ index (1-based, or negative: relative to the `count` elements read so
/// far) to a 0-based index, without any arithmetic that could overflow.
fn resolve(tok: &str, count: usize, kind: &str) -> std::result::Result<u32, String> {
    let raw: i64 = tok.parse().map_err(|_| {
        if !tok.is_empty() && tok.bytes().all(|b| b.is_ascii_digit() || b == b'-' || b == b'+') {
            format!("{kind} index `{tok}` is absurdly large")
        } else {
            format!("cannot read `{tok}` as a {kind} index (an integer)")
        }
    })?;
    if raw == 0 {
        return Err(format!("{kind} index 0: OBJ indices start at 1 (or count back from -1)"));
    }
    if raw > 0 {
        // Checked against the final count after the whole file is read (OBJ allows
        // positive indices to refer to elements defined later).
        return u32::try_from(raw - 1)
            .ok()
            .filter(|&i| i != MISSING)
            .ok_or_else(|| format!("{kind} index {raw} is absurdly large"));
    }
    let back = raw.unsigned_abs();
    if back > count as u64 {
        return Err(format!(
            "relative {kind} index {raw} points before the first {kind}: only {count} are defined above this line"
        ));
    }
    // `back <= count`, so this neither underflows nor exceeds u32 (count fits as checked on push).
    u32::try_from(count as u64 - back).map_err(|_| format!("{kind} index {raw} is absurdly large"))
}

/// Parses one corner `v`, `v/vt`, `v//vn` or `v/vt/vn`.
fn corner(tok: &str, counts: [usize; 3]) -> std::result::Result<Corner, String> {
    let mut parts = tok.split('/');
    let v = parts.next().unwrap_or("");
    let vt = parts.next().unwrap_or("");
    let vn = parts.next().unwrap_or("");
    if parts.next().is_some() {
        return Err(format!("corner `{tok}` has more than three parts (forms: v, v/vt, v//vn, v/vt/vn)"));
    }
    if v.is_empty() {
        return Err(format!("corner `{tok}` has no position index"));
    }
    Ok(Corner {
        v: resolve(v, counts[0], "position")?,
        vt: if vt.is_empty() { MISSING } else { resolve(vt, counts[1], "texture coordinate")? },
        vn: if vn.is_empty() { MISSING } else { resolve(vn, counts[2], "normal")? },
    })
}

/// Statements of the OBJ format that describe curves and surfaces, or rendering hints;
/// parvo reads polygons only and skips these with one warning per kind.
const UNSUPPORTED: &[&str] = &[
    "vp",
    "cstype",
    "deg",
    "bmat",
    "step",
    "curv",
    "curv2",
    "surf",
    "parm",
    "trim",
    "hole",
    "scrv",
    "sp",
    "end",
    "con",
    "mg",
    "bevel",
    "c_interp",
    "d_interp",
    "lod",
    "usemap",
    "maplib",
    "shadow_obj",
    "trace_obj",
    "ctech",
    "stech",
    "call",
    "csh",
];

/// The state of the scanner while it reads one file.
struct Scanner<'w> {
    file: String,
    raw: RawObj,
    warnings: &'w mut Warnings,
    smoothing: u32,
    object: u32,
    group: u32,
    material: u32,
    object_ids: HashMap<String, u32>,
    group_ids: HashMap<String, u32>,
    material_ids: HashMap<String, u32>,
}

/// Scans a whole OBJ file (as bytes) and validates every index.
pub(crate) fn scan(bytes: &[u8], file: &str, warnings: &mut Warnings) -> Result<RawObj> {
    let mut s = Scanner {
        file: file.to_string(),
        raw: RawObj { objects: vec![String::new()], groups: vec![String::from("default")], ..Default::default() },
        warnings,
        smoothing: SMOOTH_DEFAULT,
        object: 0,
        group: 0,
        material: MISSING,
        object_ids: HashMap::new(),
        group_ids: HashMap::new(),
        material_ids: HashMap::new(),
    };
    // A rough reservation: OBJ lines are 20 to 40 bytes.
    s.raw.corners.reserve(bytes.len() / 16);
    for_each_line(bytes, |line, no| s.statement(line, no))?;
    s.check_indices()?;
    if s.raw.faces.is_empty() {
        return Err(Error::Obj {
            path: s.file,
            line: None,
            message: "the file has no faces (`f` lines), so there is nothing to draw".into(),
        });
    }
    Ok(s.raw)
}

impl Scanner<'_> {
    fn err(&self, line: usize, message: String) -> Error {
        Error::Obj { path: self.file.clone(), line: Some(line), message }
    }

    fn statement(&mut self, bytes: &[u8], no: usize) -> Result<()> {
        let text = decode(bytes, no, &self.file, self.warnings);
        let mut tokens = text.split_ascii_whitespace();
        let Some(keyword) = tokens.next() else { return Ok(()) };
        let rest = text.trim_start_matches(|c: char| c.is_ascii_whitespace()).get(keyword.len()..).unwrap_or("").trim();
        let limit = |len: usize, what: &str| {
            if len >= MISSING as usize - 1 {
                Err(Error::Obj {
                    path: self.file.clone(),
                    line: Some(no),
                    message: format!("more than {} {what}: too many for 32-bit indices", MISSING - 1),
                })
            } else {
                Ok(())
            }
        };
        match keyword {
            "v" => {
                limit(self.raw.positions.len(), "positions")?;
                // x y z, then an optional w (a weight for rational curves; polygons ignore
                // it) or, as an extension some programs write, a colour r g b.
                let n = numbers(tokens, 3, 7, "v x y z [w]").map_err(|m| self.err(no, m))?;
                if n.len() == 5 {
                    return Err(self.err(no, "expected `v x y z [w]` (or `v x y z r g b`), found 5 numbers".into()));
                }
                if n.len() >= 6 {
                    self.warnings.count("vcolor", no, || "vertex colours (`v x y z r g b`) are ignored".into());
                }
                self.raw.positions.push([n[0], n[1], n[2]]);
            }
            "vt" => {
                limit(self.raw.texcoords.len(), "texture coordinates")?;
                // u [v [w]]: v defaults to 0; w is for 3D textures and ignored.
                let n = numbers(tokens, 1, 3, "vt u v [w]").map_err(|m| self.err(no, m))?;
                self.raw.texcoords.push([n[0], n.get(1).copied().unwrap_or(0.0)]);
            }
            "vn" => {
                limit(self.raw.normals.len(), "normals")?;
                let n = numbers(tokens, 3, 3, "vn x y z").map_err(|m| self.err(no, m))?;
                // OBJ normals need not be unit length (the slide says so): normalise in f64
                // so tiny and huge vectors both come out right.
                let (x, y, z) = (f64::from(n[0]), f64::from(n[1]), f64::from(n[2]));
                let len = (x * x + y * y + z * z).sqrt();
                if len > 1e-30 && len.is_finite() {
                    self.raw.normals.push([(x / len) as f32, (y / len) as f32, (z / len) as f32]);
                } else {
                    self.warnings.push(
                        &self.file,
                        Some(no),
                        "normal of zero length; corners using it get a computed normal",
                    );
                    self.raw.normals.push([0.0; 3]);
                }
            }
            "f" | "fo" => self.face(tokens, no)?,
            "l" => self.warnings.count("l", no, || "polylines (`l`) are not drawn; skipped".into()),
            "p" => self.warnings.count("p", no, || "points (`p`) are not drawn; skipped".into()),
            "o" => {
                let name = if rest.is_empty() { "unnamed".to_string() } else { rest.to_string() };
                let next = self.raw.objects.len() as u32;
                self.object = *self.object_ids.entry(name.clone()).or_insert(next);
                if self.object == next {
                    self.raw.objects.push(name);
                }
            }
            "g" => {
                let name = if rest.is_empty() { "default".to_string() } else { rest.to_string() };
                let next = self.raw.groups.len() as u32;
                self.group = *self.group_ids.entry(name.clone()).or_insert(next);
                if self.group == next {
                    self.raw.groups.push(name);
                }
            }
            "s" => {
                self.smoothing = match rest {
                    "off" | "0" => 0,
                    "on" => 1,
                    _ => match rest.parse::<u32>() {
                        Ok(n) => n.min(SMOOTH_DEFAULT - 1),
                        Err(_) => {
                            self.warnings.push(
                                &self.file,
                                Some(no),
                                format!("smoothing group `{rest}` is not a number; ignored"),
                            );
                            self.smoothing
                        }
                    },
                }
            }
            "usemtl" => {
                if rest.is_empty() {
                    self.warnings.push(&self.file, Some(no), "`usemtl` without a material name; ignored");
                } else {
                    let next = self.raw.material_names.len() as u32;
                    self.material = *self.material_ids.entry(rest.to_string()).or_insert(next);
                    if self.material == next {
                        self.raw.material_names.push(rest.to_string());
                    }
                }
            }
            "mtllib" => {
                if rest.is_empty() {
                    self.warnings.push(&self.file, Some(no), "`mtllib` without a file name; ignored");
                } else {
                    self.raw.mtllibs.push((no, rest.to_string()));
                }
            }
            k if UNSUPPORTED.contains(&k) => self
                .warnings
                .count(k, no, || format!("`{k}` (curves, surfaces, render hints) is not supported; skipped")),
            k => {
                let shown: String = k.chars().take(24).collect();
                self.warnings.count("unknown", no, || format!("unknown statement `{shown}`; skipped"))
            }
        }
        Ok(())
    }

    fn face<'a>(&mut self, tokens: impl Iterator<Item = &'a str>, no: usize) -> Result<()> {
        let counts = [self.raw.positions.len(), self.raw.texcoords.len(), self.raw.normals.len()];
        let first = self.raw.corners.len();
        for tok in tokens {
            match corner(tok, counts) {
                Ok(c) => self.raw.corners.push(c),
                Err(m) => {
                    self.raw.corners.truncate(first);
                    return Err(self.err(no, m));
                }
            }
        }
        let count = self.raw.corners.len() - first;
        if count < 3 {
            self.raw.corners.truncate(first);
            return Err(self.err(no, format!("a face needs at least three corners, this one has {count}")));
        }
        if count > crate::mesh_obj::triangulate::MAX_CONCAVE_CORNERS.max(1 << 20)
            || self.raw.corners.len() >= MISSING as usize
        {
            return Err(self.err(no, format!("a face of {count} corners is beyond what parvo reads")));
        }
        self.raw.faces.push(Face {
            first: first as u32,
            count: count as u32,
            line: u32::try_from(no).unwrap_or(u32::MAX),
            smoothing: self.smoothing,
            object: self.object,
            group: self.group,
            material: self.material,
        });
        Ok(())
    }

    /// Positive indices may point forward, so they are checked once the file is read.
    fn check_indices(&self) -> Result<()> {
        let (np, nt, nn) = (self.raw.positions.len(), self.raw.texcoords.len(), self.raw.normals.len());
        for f in &self.raw.faces {
            let range = f.first as usize..(f.first + f.count) as usize;
            for c in &self.raw.corners[range] {
                let bad = if c.v as usize >= np {
                    Some(("position", c.v, np, "v"))
                } else if c.vt != MISSING && c.vt as usize >= nt {
                    Some(("texture coordinate", c.vt, nt, "vt"))
                } else if c.vn != MISSING && c.vn as usize >= nn {
                    Some(("normal", c.vn, nn, "vn"))
                } else {
                    None
                };
                if let Some((kind, i, n, kw)) = bad {
                    return Err(self.err(
                        f.line as usize,
                        format!("{kind} index {} is out of range: the file has {n} `{kw}` lines", u64::from(i) + 1),
                    ));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_indices_resolve_without_overflow() {
        assert_eq!(resolve("-1", 3, "position"), Ok(2));
        assert_eq!(resolve("-3", 3, "position"), Ok(0));
        assert!(resolve("-4", 3, "position").is_err());
        assert!(resolve("-9223372036854775808", 3, "position").is_err());
        assert!(resolve("99999999999999999999999", 3, "position").unwrap_err().contains("absurdly large"));
        assert!(resolve("0", 3, "position").unwrap_err().contains("start at 1"));
        // The largest 0-based index that fits is accepted here and range-checked later.
        assert_eq!(resolve("4294967295", 3, "position"), Ok(4_294_967_294));
        assert!(resolve("4294967296", 3, "position").is_err());
    }

    #[test]
    fn comments_start_only_at_a_token() {
        assert_eq!(strip_comment(b"v 1 2 3 # c").0, b"v 1 2 3 ");
        assert_eq!(strip_comment(b"v 1.#IND 0 0").0, b"v 1.#IND 0 0");
        assert!(number("1.#IND").unwrap_err().contains("NaN"));
        assert_eq!(number(".5"), Ok(0.5));
        assert_eq!(number("-1e-3"), Ok(-0.001));
        assert!(number("nan").is_err() && number("inf").is_err() && number("1e39").is_err());
    }
}
