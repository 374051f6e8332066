//! parvo's OBJ scanner: reads every statement of an `.obj` file, validates it and reports
//! problems with the file name and the line number.
//!
//! tobj reports no line numbers, fails a whole file on one non-UTF-8 byte in a comment,
//! reads `v x y z w` differently from version to version and computes indices with
//! arithmetic that overflows (and panics in debug builds) on absurd relative indices; so
//! the geometry is scanned here, in bytes, and every index is checked with overflow-free
//! arithmetic before anything uses it.
//!
//! Each line takes one of two paths. The **fast path** reads the statements that make up
//! almost all of a mesh (`v`, `vt`, `vn`, `f` with plain numbers, comments) straight from
//! the bytes; it never reports anything, it only gives up. The **general path** reads every
//! statement, decodes the line as text and writes the messages. Whenever the fast path
//! meets anything unusual (a byte that is not ASCII, a number it does not read, an index
//! out of range, a colour after a position) it has changed nothing yet, and the general
//! path reads the line again from the start: so both paths give the same result, and the
//! general path alone decides what is an error. A unit test below compares the two on every
//! test file and asset and on thousands of mutations of them.

use std::collections::HashMap;

use crate::error::{Error, Result};
use crate::mesh_obj::raw::{FaceState, RawObj, MISSING, SMOOTH_DEFAULT};
use crate::mesh_obj::text::{self, decode, fast_numbers, is_blank, is_space, number, statement_end, Warnings};

/// Where a piece of the file starts: its first line and the `v`, `vt`, `vn` lines before
/// it. The whole file starts at line 1 with nothing before it; parallel parsing cuts the
/// file into pieces that start elsewhere (see `mesh_obj/parallel.rs`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Start {
    pub line: usize,
    /// `v`, `vt` and `vn` statements before the piece, for relative indices.
    pub before: [usize; 3],
    /// Whether the piece is the top of the file. Faces in a later piece that come before
    /// its first `s`, `o`, `g` or `usemtl` take those from the piece before (`inherit`).
    pub top: bool,
}

impl Start {
    pub const FILE: Start = Start { line: 1, before: [0; 3], top: true };
}

/// Bits of [`FaceState::inherit`]: which fields of a run's state come from the piece before.
pub(crate) const INHERIT_SMOOTHING: u8 = 1;
pub(crate) const INHERIT_OBJECT: u8 = 2;
pub(crate) const INHERIT_GROUP: u8 = 4;
pub(crate) const INHERIT_MATERIAL: u8 = 8;

/// A relative `vt` or `vn` index into a list that is still empty (`f 1/-1 ...` before any
/// `vt`): an error if the file has such lines after all, else one more dangling reference.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Deferred {
    pub line: usize,
    pub message: String,
}

/// What the scanner read from one piece of a file (the whole file, or one chunk).
#[derive(Debug)]
pub(crate) struct Scanned {
    pub raw: RawObj,
    pub warnings: Warnings,
    /// The first error, if the piece has one; `raw` then holds what came before it.
    pub error: Option<Error>,
    /// The state after the last line.
    pub end_state: FaceState,
    /// First relative `vt` / `vn` index into an empty list, and how many such corners.
    pub deferred: [Option<Deferred>; 2],
    pub deferred_corners: [usize; 2],
    /// Name to index, for objects, groups and materials (names given by `o`, `g`, `usemtl`).
    pub object_ids: HashMap<String, u32>,
    pub group_ids: HashMap<String, u32>,
    pub material_ids: HashMap<String, u32>,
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
    resolve_value(raw, count, kind)
}

fn resolve_value(raw: i64, count: usize, kind: &str) -> std::result::Result<u32, String> {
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

/// The fast path's index: the same result as [`resolve_value`] where that succeeds, and
/// `None` for everything it would reject (then the general path writes the message).
#[inline]
fn fast_index(raw: i64, count: usize) -> Option<u32> {
    if raw > 0 {
        u32::try_from(raw - 1).ok().filter(|&i| i != MISSING)
    } else if raw < 0 && raw.unsigned_abs() <= count as u64 {
        u32::try_from(count as u64 - raw.unsigned_abs()).ok()
    } else {
        None
    }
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

/// The largest face parvo reads (corners); beyond it the file is surely broken.
const MAX_FACE_CORNERS: usize = 1 << 20;

/// The state of the scanner while it reads one piece of a file.
struct Scanner<'f> {
    file: &'f str,
    out: Scanned,
    before: [usize; 3],
    state: FaceState,
    /// Whether the fast path may be taken (the tests turn it off to compare the paths).
    fast: bool,
}

/// Scans `bytes`, a whole file or one piece of it, starting at `start`. Errors are returned
/// in [`Scanned::error`] together with everything read before them.
pub(crate) fn scan_piece(bytes: &[u8], file: &str, start: Start, fast: bool) -> Scanned {
    let state = if start.top {
        FaceState::START
    } else {
        FaceState { inherit: INHERIT_SMOOTHING | INHERIT_OBJECT | INHERIT_GROUP | INHERIT_MATERIAL, ..FaceState::START }
    };
    let mut raw = if start.top { RawObj::new() } else { RawObj { ..Default::default() } };
    // A rough reservation, so the lists grow without copying: OBJ lines are 20 to 40
    // bytes, and a face line holds three or four corners.
    raw.corners.reserve(bytes.len() / 10);
    let mut s = Scanner {
        file,
        out: Scanned {
            raw,
            warnings: Warnings::new(),
            error: None,
            end_state: state,
            deferred: [None, None],
            deferred_corners: [0, 0],
            object_ids: HashMap::new(),
            group_ids: HashMap::new(),
            material_ids: HashMap::new(),
        },
        before: start.before,
        state,
        fast,
    };
    // One statement at a time: the fast path reads a whole line and says how many bytes it
    // used, or gives up; then the general path reads the statement (with its `\`-continued
    // lines). The line numbers are counted as `text::for_each_line` counts them.
    let (mut at, mut no) = (0, start.line);
    while at < bytes.len() {
        let rest = &bytes[at..];
        if let Some(used) = s.fast.then(|| s.fast_line(rest, no)).flatten() {
            at += used;
            no += 1;
            continue;
        }
        match s.general(rest, no) {
            Ok((used, lines)) => {
                at += used;
                no += lines;
            }
            Err(e) => {
                s.out.error = Some(e);
                break;
            }
        }
    }
    s.out.end_state = s.state;
    s.out
}

impl Scanner<'_> {
    fn err(&self, line: usize, message: String) -> Error {
        Error::Obj { path: self.file.to_string(), line: Some(line), message }
    }

    /// How many elements of each kind are defined above the current line.
    #[inline]
    fn counts(&self) -> [usize; 3] {
        let r = &self.out.raw;
        [self.before[0] + r.positions.len(), self.before[1] + r.texcoords.len(), self.before[2] + r.normals.len()]
    }

    /// The fast path for one line at the start of `s`: the bytes used (through the LF), or
    /// `None` with nothing changed.
    #[inline]
    fn fast_line(&mut self, s: &[u8], no: usize) -> Option<usize> {
        let start = s.iter().position(|&b| !is_blank(b)).unwrap_or(s.len());
        let rest = &s[start..];
        let used = match rest {
            [] | [b'\n', ..] | [b'#', ..] => statement_end(rest, 0),
            [b'v', w, ..] if is_blank(*w) => self.fast_position(&rest[2..]).map(|u| u + 2),
            [b'v', b't', w, ..] if is_blank(*w) => self.fast_texcoord(&rest[3..]).map(|u| u + 3),
            [b'v', b'n', w, ..] if is_blank(*w) => self.fast_normal(&rest[3..]).map(|u| u + 3),
            [b'f', w, ..] if is_blank(*w) => self.fast_face(&rest[2..], no).map(|u| u + 2),
            _ => None,
        };
        used.map(|u| u + start)
    }

    /// The general path for one statement at the start of `s`, joined over `\`-continued
    /// lines as `text::for_each_line` joins them: the bytes and lines used.
    fn general(&mut self, s: &[u8], no: usize) -> Result<(usize, usize)> {
        let mut pending: Vec<u8> = Vec::new();
        let (mut at, mut lines) = (0, 0);
        loop {
            let end = memchr::memchr(b'\n', &s[at..]).map_or(s.len(), |k| at + k);
            let raw = &s[at..end];
            let raw = raw.strip_suffix(b"\r").unwrap_or(raw);
            lines += 1;
            let used = (end + 1).min(s.len());
            if let Some(head) = raw.strip_suffix(b"\\") {
                pending.extend_from_slice(head);
                pending.push(b' ');
                if end < s.len() {
                    at = end + 1;
                    continue;
                }
                self.statement(&pending, no)?;
            } else if pending.is_empty() {
                self.statement(raw, no)?;
            } else {
                pending.extend_from_slice(raw);
                self.statement(&pending, no)?;
            }
            return Ok((used, lines));
        }
    }

    fn fast_position(&mut self, rest: &[u8]) -> Option<usize> {
        // `v x y z [w]`; a colour (six numbers) and every error go to the general path.
        match fast_numbers::<4>(rest) {
            Some((p, 3 | 4, used)) if self.counts()[0] < MISSING as usize - 1 => {
                self.out.raw.positions.push([p[0], p[1], p[2]]);
                Some(used)
            }
            _ => None,
        }
    }

    fn fast_texcoord(&mut self, rest: &[u8]) -> Option<usize> {
        match fast_numbers::<3>(rest) {
            Some((t, 1..=3, used)) if self.counts()[1] < MISSING as usize - 1 => {
                self.out.raw.texcoords.push([t[0], t[1]]);
                Some(used)
            }
            _ => None,
        }
    }

    fn fast_normal(&mut self, rest: &[u8]) -> Option<usize> {
        match fast_numbers::<3>(rest) {
            // A zero-length normal goes to the general path, which warns.
            Some((n, 3, used)) if self.counts()[2] < MISSING as usize - 1 => {
                let u = unit_normal(n)?;
                self.out.raw.normals.push(u);
                Some(used)
            }
            _ => None,
        }
    }

    fn fast_face(&mut self, rest: &[u8], no: usize) -> Option<usize> {
        let counts = self.counts();
        let first = self.out.raw.corners.len();
        match self.fast_corners(rest, counts) {
            Some(used) if (3..=MAX_FACE_CORNERS).contains(&(self.out.raw.corners.len() - first)) => {
                let end = self.out.raw.corners.len();
                self.push_face(first, end, no);
                Some(used)
            }
            _ => {
                self.out.raw.corners.truncate(first);
                None
            }
        }
    }

    /// Reads the corners of a face in one pass over the bytes: `v`, `v/vt`, `v//vn`,
    /// `v/vt/vn` words (an empty part is no index, as in the general path's split at `/`),
    /// up to the end of the line; the bytes used.
    #[inline]
    fn fast_corners(&mut self, s: &[u8], counts: [usize; 3]) -> Option<usize> {
        let mut i = 0;
        loop {
            while i < s.len() && is_blank(s[i]) {
                i += 1;
            }
            if matches!(s.get(i), None | Some(b'\n' | b'#')) {
                return statement_end(s, i);
            }
            let (v, j) = index_at(s, i)?;
            i = j;
            let (mut vt, mut vn) = (MISSING, MISSING);
            if s.get(i) == Some(&b'/') {
                i += 1;
                if i < s.len() && s[i] != b'/' && !is_space(s[i]) {
                    let (t, j) = index_at(s, i)?;
                    vt = fast_index(t, counts[1])?;
                    i = j;
                }
                if s.get(i) == Some(&b'/') {
                    i += 1;
                    if i < s.len() && !is_space(s[i]) {
                        let (n, j) = index_at(s, i)?;
                        vn = fast_index(n, counts[2])?;
                        i = j;
                    }
                }
            }
            // The word must end here (a fourth part, `#` or a letter: the general path).
            if i < s.len() && !is_space(s[i]) {
                return None;
            }
            self.out.raw.corners.push(fast_index(v, counts[0])?, vt, vn);
        }
    }

    fn push_face(&mut self, first: usize, end: usize, no: usize) {
        self.out.raw.faces.push(first, end, no, self.state);
    }

    /// The general path: every statement, with a message for every problem.
    fn statement(&mut self, bytes: &[u8], no: usize) -> Result<()> {
        let text = decode(bytes, no, self.file, &mut self.out.warnings);
        let mut tokens = text.split_ascii_whitespace();
        let Some(keyword) = tokens.next() else { return Ok(()) };
        let rest = text.trim_start_matches(|c: char| c.is_ascii_whitespace()).get(keyword.len()..).unwrap_or("").trim();
        let counts = self.counts();
        let limit = |len: usize, what: &str| {
            if len >= MISSING as usize - 1 {
                Err(Error::Obj {
                    path: self.file.to_string(),
                    line: Some(no),
                    message: format!("more than {} {what}: too many for 32-bit indices", MISSING - 1),
                })
            } else {
                Ok(())
            }
        };
        match keyword {
            "v" => {
                limit(counts[0], "positions")?;
                // x y z, then an optional w (a weight for rational curves; polygons ignore
                // it) or, as an extension some programs write, a colour r g b.
                let n = numbers(tokens, 3, 7, "v x y z [w]").map_err(|m| self.err(no, m))?;
                if n.len() == 5 {
                    return Err(self.err(no, "expected `v x y z [w]` (or `v x y z r g b`), found 5 numbers".into()));
                }
                if n.len() >= 6 {
                    self.out.warnings.count("vcolor", no, || "vertex colours (`v x y z r g b`) are ignored".into());
                }
                self.out.raw.positions.push([n[0], n[1], n[2]]);
            }
            "vt" => {
                limit(counts[1], "texture coordinates")?;
                // u [v [w]]: v defaults to 0; w is for 3D textures and ignored.
                let n = numbers(tokens, 1, 3, "vt u v [w]").map_err(|m| self.err(no, m))?;
                self.out.raw.texcoords.push([n[0], n.get(1).copied().unwrap_or(0.0)]);
            }
            "vn" => {
                limit(counts[2], "normals")?;
                let n = numbers(tokens, 3, 3, "vn x y z").map_err(|m| self.err(no, m))?;
                match unit_normal([n[0], n[1], n[2]]) {
                    Some(u) => self.out.raw.normals.push(u),
                    None => {
                        self.out.warnings.push(
                            self.file,
                            Some(no),
                            "normal of zero length; corners using it get a computed normal",
                        );
                        self.out.raw.normals.push([0.0; 3]);
                    }
                }
            }
            "f" | "fo" => self.face(tokens, no)?,
            "l" => self.out.warnings.count("l", no, || "polylines (`l`) are not drawn; skipped".into()),
            "p" => self.out.warnings.count("p", no, || "points (`p`) are not drawn; skipped".into()),
            "o" => {
                let name = if rest.is_empty() { "unnamed".to_string() } else { rest.to_string() };
                let next = self.out.raw.objects.len() as u32;
                self.state.object = *self.out.object_ids.entry(name.clone()).or_insert(next);
                if self.state.object == next {
                    self.out.raw.objects.push(name);
                }
                self.state.inherit &= !INHERIT_OBJECT;
            }
            "g" => {
                let name = if rest.is_empty() { "default".to_string() } else { rest.to_string() };
                let next = self.out.raw.groups.len() as u32;
                self.state.group = *self.out.group_ids.entry(name.clone()).or_insert(next);
                if self.state.group == next {
                    self.out.raw.groups.push(name);
                }
                self.state.inherit &= !INHERIT_GROUP;
            }
            "s" => {
                let smoothing = match rest {
                    "off" | "0" => Some(0),
                    "on" => Some(1),
                    _ => match rest.parse::<u32>() {
                        Ok(n) => Some(n.min(SMOOTH_DEFAULT - 1)),
                        Err(_) => {
                            self.out.warnings.push(
                                self.file,
                                Some(no),
                                format!("smoothing group `{rest}` is not a number; ignored"),
                            );
                            None
                        }
                    },
                };
                if let Some(s) = smoothing {
                    self.state.smoothing = s;
                    self.state.inherit &= !INHERIT_SMOOTHING;
                }
            }
            "usemtl" => {
                if rest.is_empty() {
                    self.out.warnings.push(self.file, Some(no), "`usemtl` without a material name; ignored");
                } else {
                    let next = self.out.raw.material_names.len() as u32;
                    self.state.material = *self.out.material_ids.entry(rest.to_string()).or_insert(next);
                    if self.state.material == next {
                        self.out.raw.material_names.push(rest.to_string());
                    }
                    self.state.inherit &= !INHERIT_MATERIAL;
                }
            }
            "mtllib" => {
                if rest.is_empty() {
                    self.out.warnings.push(self.file, Some(no), "`mtllib` without a file name; ignored");
                } else {
                    self.out.raw.mtllibs.push((no, rest.to_string()));
                }
            }
            k if UNSUPPORTED.contains(&k) => self
                .out
                .warnings
                .count(k, no, || format!("`{k}` (curves, surfaces, render hints) is not supported; skipped")),
            k => {
                let shown: String = k.chars().take(24).collect();
                self.out.warnings.count("unknown", no, || format!("unknown statement `{shown}`; skipped"))
            }
        }
        Ok(())
    }

    fn face<'a>(&mut self, tokens: impl Iterator<Item = &'a str>, no: usize) -> Result<()> {
        let counts = self.counts();
        let first = self.out.raw.corners.len();
        let mut deferred = [0usize; 2];
        for tok in tokens {
            match self.corner(tok, counts, no, &mut deferred) {
                Ok((v, vt, vn)) => self.out.raw.corners.push(v, vt, vn),
                Err(m) => {
                    self.out.raw.corners.truncate(first);
                    return Err(self.err(no, m));
                }
            }
        }
        let count = self.out.raw.corners.len() - first;
        if count < 3 {
            self.out.raw.corners.truncate(first);
            return Err(self.err(no, format!("a face needs at least three corners, this one has {count}")));
        }
        if count > MAX_FACE_CORNERS {
            return Err(self.err(no, format!("a face of {count} corners is beyond what parvo reads")));
        }
        self.out.deferred_corners[0] += deferred[0];
        self.out.deferred_corners[1] += deferred[1];
        self.push_face(first, first + count, no);
        Ok(())
    }

    /// Parses one corner `v`, `v/vt`, `v//vn` or `v/vt/vn`.
    fn corner(
        &mut self,
        tok: &str,
        counts: [usize; 3],
        no: usize,
        deferred: &mut [usize; 2],
    ) -> std::result::Result<(u32, u32, u32), String> {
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
        let v = resolve(v, counts[0], "position")?;
        let mut optional = |tok: &str, k: usize, kind: &str| -> std::result::Result<u32, String> {
            if tok.is_empty() {
                return Ok(MISSING);
            }
            match resolve(tok, counts[k + 1], kind) {
                // A relative index into a list that is still empty: the file may have no
                // such lines at all (stripped normals), which is a warning, not an error.
                Err(m) if counts[k + 1] == 0 && tok.parse::<i64>().is_ok_and(|i| i < 0) => {
                    if self.out.deferred[k].is_none() {
                        self.out.deferred[k] = Some(Deferred { line: no, message: m });
                    }
                    deferred[k] += 1;
                    Ok(MISSING)
                }
                r => r,
            }
        };
        let vt = optional(vt, 0, "texture coordinate")?;
        let vn = optional(vn, 1, "normal")?;
        Ok((v, vt, vn))
    }
}

/// An index at `s[i..]`: an optional `-` and 1 to 18 digits (so no overflow); the value and
/// the position after it, or `None`.
#[inline]
fn index_at(s: &[u8], i: usize) -> Option<(i64, usize)> {
    let negative = s.get(i) == Some(&b'-');
    let start = i + usize::from(negative);
    let (value, n) = text::digits(s.get(start..)?);
    if n == 0 || n > 18 {
        return None;
    }
    let value = value as i64;
    Some((if negative { -value } else { value }, start + n))
}

/// OBJ normals need not be unit length (the slide says so): normalise in f64 so tiny and
/// huge vectors both come out right. `None` for a vector of no length.
#[inline]
fn unit_normal(n: [f32; 3]) -> Option<[f32; 3]> {
    let (x, y, z) = (f64::from(n[0]), f64::from(n[1]), f64::from(n[2]));
    let len = (x * x + y * y + z * z).sqrt();
    (len > 1e-30 && len.is_finite()).then(|| [(x / len) as f32, (y / len) as f32, (z / len) as f32])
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

/// The checks that need the whole file, in this order: a deferred relative index into
/// `vt`/`vn` lines the file does have after all; corners that refer to `vt` or `vn` when
/// the file has none of those lines (a warning: the references are dropped); every index
/// in range (positive indices may point forward); at least one face.
pub(crate) fn finish(
    raw: &mut RawObj,
    file: &str,
    deferred: [Option<Deferred>; 2],
    deferred_corners: [usize; 2],
    warnings: &mut Warnings,
) -> Result<()> {
    let err = |line: usize, message: String| Error::Obj { path: file.to_string(), line: Some(line), message };
    let lists = [raw.texcoords.len(), raw.normals.len()];
    let first_deferred = deferred
        .iter()
        .enumerate()
        .filter_map(|(k, d)| d.as_ref().filter(|_| lists[k] > 0).map(|d| (d.line, k, d)))
        .min_by_key(|(line, k, _)| (*line, *k));
    if let Some((_, _, d)) = first_deferred {
        return Err(err(d.line, d.message.clone()));
    }
    for k in 0..2 {
        dangling(raw, file, k, deferred_corners[k], deferred[k].as_ref().map(|d| d.line), warnings);
    }
    check_indices(raw, file)?;
    if raw.faces.is_empty() {
        return Err(Error::Obj {
            path: file.to_string(),
            line: None,
            message: "the file has no faces (`f` lines), so there is nothing to draw".into(),
        });
    }
    Ok(())
}

/// The rule for a file without any `vt` (k = 0) or `vn` (k = 1) lines whose faces still
/// refer to them, as exporters write after stripping normals: the references are dropped
/// with one warning (the first face and the number of corners), and the mesh loads without
/// UVs or with computed normals.
fn dangling(
    raw: &mut RawObj,
    file: &str,
    k: usize,
    deferred: usize,
    deferred_line: Option<usize>,
    warnings: &mut Warnings,
) {
    let (list, empty) = if k == 0 {
        (raw.corners.vt_list(), raw.texcoords.is_empty())
    } else {
        (raw.corners.vn_list(), raw.normals.is_empty())
    };
    if !empty {
        return;
    }
    let corners = list.iter().filter(|&&i| i != MISSING).count() + deferred;
    if corners == 0 {
        return;
    }
    // The first face with such a corner (a deferred one, stored as MISSING, by its line).
    let line = (0..raw.faces.len())
        .find(|&f| raw.faces.range(f).any(|c| list.get(c).is_some_and(|&i| i != MISSING)))
        .map(|f| raw.faces.line[f] as usize);
    let line = match (line, deferred_line) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    };
    let message = if k == 0 {
        format!(
            "{corners} corners refer to texture coordinates (`v/vt`), but the file has no `vt` lines; the mesh loads without UVs"
        )
    } else {
        format!("{corners} corners refer to normals (`v//vn`, `v/vt/vn`), but the file has no `vn` lines; their normals are computed")
    };
    warnings.push(file, line, message);
    if k == 0 {
        raw.corners.clear_vt();
    } else {
        raw.corners.clear_vn();
    }
}

/// Positive indices may point forward, so they are checked once the file is read.
fn check_indices(raw: &RawObj, file: &str) -> Result<()> {
    let (np, nt, nn) = (raw.positions.len(), raw.texcoords.len(), raw.normals.len());
    let c = &raw.corners;
    let max = c.max.map(|m| m as usize);
    if (c.v.is_empty() || max[0] < np)
        && (c.vt_list().is_empty() || max[1] < nt)
        && (c.vn_list().is_empty() || max[2] < nn)
    {
        return Ok(());
    }
    // One pass per list over plain integers (fast); a face is looked for only on failure.
    let bad_v = c.v.iter().position(|&i| i as usize >= np);
    let bad_t = c.vt_list().iter().position(|&i| i != MISSING && i as usize >= nt);
    let bad_n = c.vn_list().iter().position(|&i| i != MISSING && i as usize >= nn);
    let Some(first) = [bad_v, bad_t, bad_n].into_iter().flatten().min() else { return Ok(()) };
    // The face of that corner, and within it the first bad corner, position first.
    let face = (0..raw.faces.len()).find(|&f| raw.faces.range(f).contains(&first)).unwrap_or(0);
    for ci in raw.faces.range(face) {
        let bad = if c.v[ci] as usize >= np {
            Some(("position", c.v[ci], np, "v"))
        } else if c.vt(ci) != MISSING && c.vt(ci) as usize >= nt {
            Some(("texture coordinate", c.vt(ci), nt, "vt"))
        } else if c.vn(ci) != MISSING && c.vn(ci) as usize >= nn {
            Some(("normal", c.vn(ci), nn, "vn"))
        } else {
            None
        };
        if let Some((kind, i, n, kw)) = bad {
            return Err(Error::Obj {
                path: file.to_string(),
                line: Some(raw.faces.line[face] as usize),
                message: format!("{kind} index {} is out of range: the file has {n} `{kw}` lines", u64::from(i) + 1),
            });
        }
    }
    Ok(())
}

/// The error for more corners than 32-bit indices can number, at the face where the count
/// is reached, for a piece whose corners start at `corner_base`. Checked after the scan, so
/// that pieces scanned in parallel (which do not know their corner base) give the same.
pub(crate) fn corner_limit(raw: &RawObj, corner_base: usize, file: &str) -> Result<()> {
    if corner_base + raw.corners.len() < MISSING as usize {
        return Ok(());
    }
    let face = (0..raw.faces.len()).find(|&f| corner_base + raw.faces.range(f).end >= MISSING as usize).unwrap_or(0);
    Err(Error::Obj {
        path: file.to_string(),
        line: raw.faces.line.get(face).map(|&l| l as usize),
        message: format!("more than {} corners: too many for 32-bit indices", MISSING - 1),
    })
}

/// Scans a whole file on one thread.
pub(crate) fn scan(bytes: &[u8], file: &str, fast: bool) -> Result<(RawObj, Warnings)> {
    let mut s = scan_piece(bytes, file, Start::FILE, fast);
    corner_limit(&s.raw, 0, file)?;
    if let Some(e) = s.error {
        return Err(e);
    }
    finish(&mut s.raw, file, s.deferred, s.deferred_corners, &mut s.warnings)?;
    Ok((s.raw, s.warnings))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh_obj::{MeshObjFile, ObjOptions};

    /// The whole result as text, without the timings (`{:?}` of an f32 tells every bit).
    fn fingerprint(result: Result<MeshObjFile>) -> String {
        match result {
            Err(e) => format!("error: {e}"),
            Ok(mut m) => {
                m.stats.load_time = Default::default();
                m.stats.steps = Default::default();
                format!("{m:?}")
            }
        }
    }

    /// The fast path may only ever give up, never differ: every test file, asset and a few
    /// thousand mutations of them (tokens the fast path must hand over: signs, exponents,
    /// non-ASCII bytes, vertical tabs, absurd indices, continuations) load the same with the
    /// fast path on and off.
    #[test]
    fn fast_and_general_paths_load_the_same() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut inputs = Vec::new();
        for dir in ["tests/obj", "tests/obj/bad", "assets"] {
            let mut paths: Vec<_> = std::fs::read_dir(root.join(dir)).unwrap().map(|e| e.unwrap().path()).collect();
            paths.sort();
            inputs.extend(paths.into_iter().filter(|p| p.extension().is_some_and(|e| e == "obj")).map(|p| {
                let mut bytes = std::fs::read(p).unwrap();
                bytes.truncate(4000);
                bytes
            }));
        }
        let tokens: &[&[u8]] = &[
            b"-1",
            b"0",
            b"-0",
            b"1e5",
            b"+2",
            b"1.#IND",
            b"nan",
            b"inf",
            b"/",
            b"//",
            b" ",
            b"\t",
            b"\r\n",
            b"\\\n",
            b"#",
            "\u{fffd}".as_bytes(),
            b"\xff",
            b"v",
            b"vt",
            b"vn",
            b"f",
            b"s 1",
            b"o x",
            b"g y",
            b"usemtl m",
            b"\x0b",
            b"99999999999999999999",
            b".",
            b"1.",
            b".5",
            b"16777217",
            b"16.777217",
            b"3.4e38",
            b"1e-50",
            b"123456789",
        ];
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move |n: usize| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % n as u64) as usize
        };
        let originals = inputs.len();
        for k in 0..4000 {
            let mut m = inputs[k % originals].clone();
            for _ in 0..1 + next(3) {
                let at = next(m.len() + 1);
                let t = tokens[next(tokens.len())];
                if next(2) == 0 && at < m.len() {
                    let end = (at + 1 + next(4)).min(m.len());
                    m.splice(at..end, t.iter().copied());
                } else {
                    m.splice(at..at, t.iter().copied());
                }
            }
            inputs.push(m);
        }
        let options = ObjOptions::default();
        for bytes in &inputs {
            let fast = fingerprint(MeshObjFile::from_bytes_with(bytes, "t.obj", &options, true));
            let general = fingerprint(MeshObjFile::from_bytes_with(bytes, "t.obj", &options, false));
            assert!(fast == general, "{:?}\nfast: {fast}\ngeneral: {general}", String::from_utf8_lossy(bytes));
        }
    }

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
        for (raw, count) in [(1, 0), (-1, 3), (-3, 3), (-4, 3), (0, 3), (4_294_967_295, 0), (4_294_967_296, 0)] {
            assert_eq!(fast_index(raw, count), resolve_value(raw, count, "position").ok(), "{raw} {count}");
        }
    }

    #[test]
    fn indices_read_like_the_general_path() {
        for w in ["1", "-1", "0", "-0", "007", "123456789012345678", "1234567890123456789", "+1", "", "-", "1a", "٣"] {
            if let Some((x, end)) = index_at(w.as_bytes(), 0) {
                assert_eq!(w[..end].parse::<i64>().ok(), Some(x), "{w}");
            }
        }
        assert_eq!(index_at(b"12/3", 0), Some((12, 2)));
        assert_eq!(index_at(b"1234567890123456789", 0), None);
        assert_eq!(index_at(b"-", 0), None);
    }
}
