//! Parallel parsing (`ObjOptions::threads`, cargo feature `obj-parallel`): the file is cut
//! into pieces at line ends, the pieces are scanned at the same time on rayon's thread
//! pool, and the results are joined in file order, so the mesh, the warnings and the first
//! error are exactly those of the serial scanner.
//!
//! Two things in an OBJ file depend on what came before a line, and a piece in the middle
//! of the file does not see that:
//!
//! * **Relative indices** (`f -3 -2 -1`) count back from the `v`, `vt`, `vn` lines read so
//!   far, and error messages name the line. So a first, quick pass counts the lines and the
//!   `v`/`vt`/`vn` statements of every piece (also in parallel); each piece is then scanned
//!   knowing exactly where it starts.
//! * **The state** (`o`, `g`, `usemtl`, `s`): a piece's faces before its own first such
//!   statement take the state at the end of the piece before. The scanner marks those runs
//!   of faces, and the join fills them in; names get their file-wide numbers in the order
//!   they first appear, as the serial scanner numbers them.
//!
//! A piece never starts inside a statement: cuts are made only after a `\n` that does not
//! end a `\`-continued line. A cut cannot split a UTF-8 character either, since `\n` is
//! never part of one.

use std::collections::HashMap;

use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::mesh_obj::parse::{
    corner_limit, finish, scan_piece, Scanned, Start, INHERIT_GROUP, INHERIT_MATERIAL, INHERIT_OBJECT,
    INHERIT_SMOOTHING,
};
use crate::mesh_obj::raw::{FaceState, RawObj, MISSING};
use crate::mesh_obj::text::{self, continues, keyword, Warnings};

/// Cuts `bytes` into at most `pieces` parts of about equal size, each ending after a `\n`
/// (the last one at the end of the file).
pub(crate) fn split(bytes: &[u8], pieces: usize) -> Vec<&[u8]> {
    let mut out = Vec::with_capacity(pieces);
    let mut start = 0;
    for k in 1..pieces.max(1) {
        let mut at = (bytes.len() / pieces * k).max(start);
        let cut = loop {
            let Some(i) = memchr::memchr(b'\n', &bytes[at..]) else { break None };
            let nl = at + i;
            if !continues(&bytes[nl.saturating_sub(2)..nl]) {
                break Some(nl + 1);
            }
            at = nl + 1;
        };
        match cut {
            Some(c) if c < bytes.len() => {
                out.push(&bytes[start..c]);
                start = c;
            }
            _ => break,
        }
    }
    out.push(&bytes[start..]);
    out
}

/// What the first pass learns about a piece: its `\n` bytes and its `v`, `vt`, `vn` lines.
fn count(piece: &[u8]) -> (usize, [usize; 3]) {
    let mut elements = [0usize; 3];
    let lines = text::for_each_line::<()>(piece, 0, |line, _| {
        match keyword(line) {
            b"v" => elements[0] += 1,
            b"vt" => elements[1] += 1,
            b"vn" => elements[2] += 1,
            _ => {}
        }
        Ok(())
    });
    (lines.unwrap_or(1) - 1, elements)
}

/// Scans the file in `threads` pieces at once and joins them.
pub(crate) fn scan(bytes: &[u8], file: &str, threads: usize, fast: bool) -> Result<(RawObj, Warnings)> {
    let pieces = split(bytes, threads);
    let counts: Vec<(usize, [usize; 3])> = pieces.par_iter().map(|p| count(p)).collect();
    let mut starts = Vec::with_capacity(pieces.len());
    let mut next = Start::FILE;
    for (k, (lines, elements)) in counts.iter().enumerate() {
        starts.push(Start { top: k == 0, ..next });
        next.line += lines;
        for (before, n) in next.before.iter_mut().zip(elements) {
            *before += n;
        }
    }
    let scanned: Vec<Scanned> =
        pieces.par_iter().zip(starts).map(|(piece, start)| scan_piece(piece, file, start, fast)).collect();
    join(scanned, file)
}

/// Gives the names of a later piece their file-wide numbers: the number of a name seen
/// before, or the next one. Returns the piece's numbers, local to file-wide.
fn renumber(names: &mut Vec<String>, ids: &mut HashMap<String, u32>, local: Vec<String>) -> Vec<u32> {
    local
        .into_iter()
        .map(|name| {
            let next = names.len() as u32;
            let id = *ids.entry(name.clone()).or_insert(next);
            if id == next {
                names.push(name);
            }
            id
        })
        .collect()
}

/// Joins the pieces in file order, as if one scanner had read them one after another.
fn join(pieces: Vec<Scanned>, file: &str) -> Result<(RawObj, Warnings)> {
    let mut pieces = pieces.into_iter();
    let Some(mut all) = pieces.next() else {
        return Err(Error::Obj { path: file.into(), line: None, message: "nothing was scanned".into() });
    };
    corner_limit(&all.raw, 0, file)?;
    if let Some(e) = all.error.take() {
        return Err(e);
    }
    let mut state = all.end_state;
    for mut p in pieces {
        let corner_base = all.raw.corners.len();
        corner_limit(&p.raw, corner_base, file)?;
        let objects = renumber(&mut all.raw.objects, &mut all.object_ids, std::mem::take(&mut p.raw.objects));
        let groups = renumber(&mut all.raw.groups, &mut all.group_ids, std::mem::take(&mut p.raw.groups));
        let materials =
            renumber(&mut all.raw.material_names, &mut all.material_ids, std::mem::take(&mut p.raw.material_names));
        let before = state;
        let resolve = |s: FaceState| FaceState {
            inherit: 0,
            smoothing: if s.inherit & INHERIT_SMOOTHING != 0 { before.smoothing } else { s.smoothing },
            object: if s.inherit & INHERIT_OBJECT != 0 { before.object } else { objects[s.object as usize] },
            group: if s.inherit & INHERIT_GROUP != 0 { before.group } else { groups[s.group as usize] },
            material: if s.inherit & INHERIT_MATERIAL != 0 {
                before.material
            } else if s.material == MISSING {
                MISSING
            } else {
                materials[s.material as usize]
            },
        };
        for run in p.raw.faces.runs.iter_mut() {
            run.1 = resolve(run.1);
        }
        state = resolve(p.end_state);

        let raw = &mut all.raw;
        raw.positions.append(&mut p.raw.positions);
        raw.texcoords.append(&mut p.raw.texcoords);
        raw.normals.append(&mut p.raw.normals);
        raw.corners.append(std::mem::take(&mut p.raw.corners));
        raw.faces.append(std::mem::take(&mut p.raw.faces), corner_base);
        raw.mtllibs.append(&mut p.raw.mtllibs);
        all.warnings.append(p.warnings);
        for k in 0..2 {
            if all.deferred[k].is_none() {
                all.deferred[k] = p.deferred[k].take();
            }
            all.deferred_corners[k] += p.deferred_corners[k];
        }
        if let Some(e) = p.error {
            return Err(e);
        }
    }
    finish(&mut all.raw, file, all.deferred, all.deferred_corners, &mut all.warnings)?;
    Ok((all.raw, all.warnings))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cuts_fall_after_line_ends_but_not_inside_continued_lines() {
        let text = b"v 1 2 3\nv 4 \\\n5 6\r\nf 1 2 3\n";
        for n in 1..12 {
            let pieces = split(text, n);
            assert_eq!(pieces.concat(), text.to_vec());
            for p in &pieces[..pieces.len() - 1] {
                assert!(p.ends_with(b"\n") && !continues(&p[..p.len() - 1]), "{n}: {:?}", String::from_utf8_lossy(p));
            }
        }
        assert_eq!(count(b"v 1 2 3\nvt 1\n# v\n  vn 0 0 1\nv \\\n 1 2 3\n"), (6, [2, 1, 1]));
    }
}
