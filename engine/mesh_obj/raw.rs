//! [`RawObj`]: what the scanner read from an OBJ file, before triangulation and indexing.
//!
//! It is laid out for size, because a scanned mesh has millions of corners: corners and
//! faces are kept as one list per field (a "structure of arrays"), a list that would hold
//! the same value everywhere is not stored at all (a file of bare `v` corners keeps no
//! `vt`/`vn` lists; a file of triangles keeps no face starts), and the object, group,
//! material and smoothing group, which change rarely, are kept once per run of faces.

/// An index the corner does not have (`v//vn` has no texture coordinate).
pub(crate) const MISSING: u32 = u32::MAX;

/// Smoothing group of faces before any `s` statement: smooth, but a crease angle keeps
/// sharp edges flat. `s off` / `s 0` is group 0 (flat); `s N` is group N.
pub(crate) const SMOOTH_DEFAULT: u32 = u32::MAX;

/// The corners of all faces: 0-based indices into the file's `v`, `vt` and `vn` lists.
/// `vt` and `vn` stay empty while no corner has one ([`MISSING`] everywhere).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Corners {
    pub v: Vec<u32>,
    vt: Vec<u32>,
    vn: Vec<u32>,
    /// At least the largest `v`, `vt`, `vn` index pushed (so the range check after the
    /// scan is one comparison per list when every index is in range).
    pub max: [u32; 3],
}

impl Corners {
    pub fn len(&self) -> usize {
        self.v.len()
    }

    /// The texture coordinate index of corner `i`, or [`MISSING`].
    #[inline]
    pub fn vt(&self, i: usize) -> u32 {
        self.vt.get(i).copied().unwrap_or(MISSING)
    }

    /// The normal index of corner `i`, or [`MISSING`].
    #[inline]
    pub fn vn(&self, i: usize) -> u32 {
        self.vn.get(i).copied().unwrap_or(MISSING)
    }

    /// All `vt` indices, or an empty slice if no corner has one.
    pub fn vt_list(&self) -> &[u32] {
        &self.vt
    }

    /// All `vn` indices, or an empty slice if no corner has one.
    pub fn vn_list(&self) -> &[u32] {
        &self.vn
    }

    #[inline]
    pub fn push(&mut self, v: u32, vt: u32, vn: u32) {
        if vt != MISSING || !self.vt.is_empty() {
            Self::push_optional(&mut self.vt, &mut self.max[1], self.v.len(), vt);
        }
        if vn != MISSING || !self.vn.is_empty() {
            Self::push_optional(&mut self.vn, &mut self.max[2], self.v.len(), vn);
        }
        self.max[0] = self.max[0].max(v);
        self.v.push(v);
    }

    #[inline]
    fn push_optional(list: &mut Vec<u32>, max: &mut u32, len: usize, i: u32) {
        if list.len() < len {
            // The first corner that has one: the corners before it had none.
            list.reserve(len.max(1024));
            list.resize(len, MISSING);
        }
        if i != MISSING {
            *max = (*max).max(i);
        }
        list.push(i);
    }

    pub fn truncate(&mut self, n: usize) {
        self.v.truncate(n);
        if self.vt.len() > n {
            self.vt.truncate(n);
        }
        if self.vn.len() > n {
            self.vn.truncate(n);
        }
    }

    pub fn reserve(&mut self, n: usize) {
        self.v.reserve(n);
    }

    /// Moves the `vn` indices out (empty if no corner has one).
    pub fn take_vn(&mut self) -> Vec<u32> {
        std::mem::take(&mut self.vn)
    }

    /// Forgets every `vt` index (the file has no `vt` lines for them to point at).
    pub fn clear_vt(&mut self) {
        self.vt = Vec::new();
    }

    /// Forgets every `vn` index (the file has no `vn` lines for them to point at).
    pub fn clear_vn(&mut self) {
        self.vn = Vec::new();
    }

    /// Appends the corners of the next part of the file.
    #[cfg(feature = "obj-parallel")]
    pub fn append(&mut self, mut later: Corners) {
        let n = self.v.len();
        for k in 0..3 {
            self.max[k] = self.max[k].max(later.max[k]);
        }
        for (mine, theirs) in [(&mut self.vt, &mut later.vt), (&mut self.vn, &mut later.vn)] {
            if !theirs.is_empty() || !mine.is_empty() {
                mine.resize(n, MISSING);
                if theirs.is_empty() {
                    theirs.resize(later.v.len(), MISSING);
                }
                mine.append(theirs);
            }
        }
        self.v.append(&mut later.v);
    }
}

/// What a face inherits from the statements before it: `s`, `o`, `g`, `usemtl`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct FaceState {
    pub smoothing: u32,
    /// Index into [`RawObj::objects`].
    pub object: u32,
    /// Index into [`RawObj::groups`].
    pub group: u32,
    /// Index into [`RawObj::material_names`], or [`MISSING`] before any `usemtl`.
    pub material: u32,
    /// While a piece of a file is scanned on its own (parallel parsing): which of the
    /// fields above are not known yet, because they come from the piece before (bits
    /// `INHERIT_*` in `parse.rs`). Always 0 in a whole file.
    pub inherit: u8,
}

impl FaceState {
    /// The state at the top of a file.
    pub const START: FaceState =
        FaceState { smoothing: SMOOTH_DEFAULT, object: 0, group: 0, material: MISSING, inherit: 0 };
}

/// The faces: face `i` has corners `range(i)`, was written on `line[i]`, and has the state
/// of the run it belongs to.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Faces {
    /// First corner of each face plus the end of the last one; empty while every face is a
    /// triangle (face `i` then starts at corner `3 i`).
    start: Vec<u32>,
    count: usize,
    pub line: Vec<u32>,
    /// Runs of faces with one state: `(first face, state)`, in order.
    pub runs: Vec<(u32, FaceState)>,
}

impl Faces {
    pub fn len(&self) -> usize {
        self.count
    }

    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// The corners of face `i`.
    #[inline]
    pub fn range(&self, i: usize) -> std::ops::Range<usize> {
        if self.start.is_empty() {
            3 * i..3 * i + 3
        } else {
            self.start[i] as usize..self.start[i + 1] as usize
        }
    }

    /// Whether every face is a triangle.
    pub fn all_triangles(&self) -> bool {
        self.start.is_empty()
    }

    /// Adds a face of corners `first..end` (end = the corner count so far).
    #[inline]
    pub fn push(&mut self, first: usize, end: usize, line: usize, state: FaceState) {
        if self.start.is_empty() && end - first != 3 {
            // The first face that is not a triangle: write out the starts so far.
            self.start = (0..=self.count as u32).map(|i| 3 * i).collect();
        }
        if !self.start.is_empty() {
            self.start.push(end as u32);
        }
        self.line.push(u32::try_from(line).unwrap_or(u32::MAX));
        if self.runs.last().is_none_or(|r| r.1 != state) {
            self.runs.push((self.count as u32, state));
        }
        self.count += 1;
    }

    /// Appends the faces of the next part of the file, whose corners start at `corner_base`
    /// and whose runs have already been given this file's states.
    #[cfg(feature = "obj-parallel")]
    pub fn append(&mut self, mut later: Faces, corner_base: usize) {
        let face_base = self.count as u32;
        if !self.start.is_empty() || !later.start.is_empty() {
            if self.start.is_empty() {
                self.start = (0..=self.count as u32).map(|i| 3 * i).collect();
            }
            self.start.pop();
            if later.start.is_empty() {
                later.start = (0..=later.count as u32).map(|i| 3 * i).collect();
            }
            self.start.extend(later.start.iter().map(|&s| s + corner_base as u32));
        }
        self.line.append(&mut later.line);
        for (first, state) in later.runs {
            if self.runs.last().is_none_or(|r| r.1 != state) {
                self.runs.push((first + face_base, state));
            }
        }
        self.count += later.count;
    }

    /// Calls `f(face, state)` for every face in order.
    pub fn for_each_state(&self, mut f: impl FnMut(usize, &FaceState)) {
        for (k, (first, state)) in self.runs.iter().enumerate() {
            let end = self.runs.get(k + 1).map_or(self.count, |r| r.0 as usize);
            for i in *first as usize..end {
                f(i, state);
            }
        }
    }
}

/// Everything the scanner read, validated: every index is in range.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct RawObj {
    pub positions: Vec<[f32; 3]>,
    pub texcoords: Vec<[f32; 2]>,
    /// Unit length, or exactly zero where the file's normal had no length.
    pub normals: Vec<[f32; 3]>,
    pub corners: Corners,
    pub faces: Faces,
    pub objects: Vec<String>,
    pub groups: Vec<String>,
    pub material_names: Vec<String>,
    /// `mtllib` statements: the line and the rest of the line.
    pub mtllibs: Vec<(usize, String)>,
}

impl RawObj {
    /// An empty file: one unnamed object and the group `default`.
    pub fn new() -> Self {
        RawObj { objects: vec![String::new()], groups: vec![String::from("default")], ..Default::default() }
    }
}
