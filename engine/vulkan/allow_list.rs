//! The validation allow list: layer messages that do not apply to parvo, each with its reason.
//!
//! The list is `validation-allow.txt` at the top of the repository, compiled into the engine
//! (so a lesson never depends on the working directory). The debug messenger in
//! [`crate::vulkan::instance`] looks every warning up here: an allowed message is still
//! printed, marked as allowed, but not counted, so it does not fail a lesson or a test. An
//! error is never allowed.
//!
//! The file is a list of entries separated by blank lines; `#` starts a comment line. Each
//! entry has `key: value` lines (an indented line continues the value above it):
//!
//! ```text
//! id:       UNASSIGNED-BestPractices-ImageBarrierAccessLayout
//! contains: | VK_ACCESS_2_SHADER_SAMPLED_READ_BIT: accessMask is
//! reason:   why the message does not apply here
//! ```
//!
//! `id` is the message id the layer prints between `[ ]`; `contains` (optional) narrows the
//! entry to messages whose text contains that exact text; `reason` is required. One entry per
//! message id.

use crate::error::{Error, Result};

/// The file's name, for messages.
pub const FILE: &str = "validation-allow.txt";

/// The allow list the engine uses, embedded at build time.
pub const TEXT: &str = include_str!("../../validation-allow.txt");

/// One allowed message id.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AllowEntry {
    /// The layer's message id, e.g. `UNASSIGNED-BestPractices-Pipeline-SortAndBind`.
    pub id: String,
    /// When set, only messages whose text contains this are allowed.
    pub contains: Option<String>,
    /// Why the message does not apply.
    pub reason: String,
    /// The entry's first line in the file (1-based).
    pub line: usize,
}

/// The parsed allow list.
#[derive(Clone, Debug, Default)]
pub struct AllowList {
    /// The entries, in file order.
    pub entries: Vec<AllowEntry>,
}

impl AllowList {
    /// The engine's list, parsed from [`TEXT`].
    pub fn builtin() -> Result<Self> {
        Self::parse(FILE, TEXT)
    }

    /// Parses an allow list; `file` names it in error messages, which give the line and the fix.
    pub fn parse(file: &str, text: &str) -> Result<Self> {
        let mut entries = Vec::new();
        // The entry being read: `(line, key, value)` for each of its fields so far.
        let mut fields: Vec<(usize, String, String)> = Vec::new();
        for (index, raw) in text.lines().enumerate() {
            let line = index + 1;
            let trimmed = raw.trim();
            if trimmed.starts_with('#') {
                continue;
            }
            if trimmed.is_empty() {
                finish_entry(file, &mut fields, &mut entries)?;
                continue;
            }
            if raw.starts_with(char::is_whitespace) {
                // A continuation of the value above.
                let Some((_, _, value)) = fields.last_mut() else {
                    return Err(entry_error(
                        file,
                        line,
                        "an indented line outside an entry; fix: remove the indentation",
                    ));
                };
                value.push(' ');
                value.push_str(trimmed);
                continue;
            }
            let Some((key, value)) = trimmed.split_once(':') else {
                return Err(entry_error(
                    file,
                    line,
                    format!("`{trimmed}` is not `key: value`; fix: write `id:`, `contains:` or `reason:`"),
                ));
            };
            fields.push((line, key.trim().to_string(), value.trim().to_string()));
        }
        finish_entry(file, &mut fields, &mut entries)?;
        Ok(AllowList { entries })
    }

    /// The entry that allows a message with this id and text, if any.
    pub fn find(&self, id: &str, message: &str) -> Option<&AllowEntry> {
        self.entries.iter().find(|e| e.id == id && e.contains.as_deref().is_none_or(|c| message.contains(c)))
    }
}

fn entry_error(file: &str, line: usize, message: impl Into<String>) -> Error {
    Error::invalid(format!("allow-list entry at {file}:{line}"), message)
}

/// Checks the fields of one entry and appends it to `entries`; empties `fields`.
fn finish_entry(file: &str, fields: &mut Vec<(usize, String, String)>, entries: &mut Vec<AllowEntry>) -> Result<()> {
    let Some(&(line, _, _)) = fields.first() else { return Ok(()) };
    let err = |line, message: String| entry_error(file, line, message);
    let (mut id, mut contains, mut reason) = (None, None, None);
    for (l, key, value) in fields.drain(..) {
        let slot = match key.as_str() {
            "id" => &mut id,
            "contains" => &mut contains,
            "reason" => &mut reason,
            other => return Err(err(l, format!("unknown key `{other}`; fix: use `id:`, `contains:` or `reason:`"))),
        };
        if slot.is_some() {
            return Err(err(l, format!("`{key}:` appears twice; fix: give it once per entry")));
        }
        if value.is_empty() {
            return Err(err(l, format!("`{key}:` is empty; fix: give it a value or remove the line")));
        }
        *slot = Some(value);
    }
    let id: String = id.ok_or_else(|| err(line, "no `id:` line; fix: start the entry with `id: MESSAGE-ID`".into()))?;
    if id.contains(char::is_whitespace) {
        return Err(err(line, format!("id `{id}` has spaces; fix: copy the id the layer prints between `[ ]`")));
    }
    let reason =
        reason.ok_or_else(|| err(line, format!("`{id}` has no `reason:`; fix: say why the message does not apply")))?;
    if let Some(first) = entries.iter().find(|e| e.id == id) {
        return Err(err(
            line,
            format!("`{id}` is already listed at line {}; fix: one entry per message id", first.line),
        ));
    }
    entries.push(AllowEntry { id, contains, reason, line });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_builtin_list_parses_and_every_entry_has_a_reason() {
        let list = AllowList::builtin().unwrap_or_else(|e| panic!("{e}"));
        assert!(!list.entries.is_empty());
        for e in &list.entries {
            assert!(e.reason.len() > 40, "{}: a reason of a few words explains nothing", e.id);
        }
    }

    #[test]
    fn contains_narrows_an_entry() {
        let text = "id: SOME-ID\ncontains: | FLAG_A: mask\nreason: flag A is fine\n  (continued)\n";
        let list = AllowList::parse("t.txt", text).unwrap();
        assert_eq!(list.entries[0].reason, "flag A is fine (continued)");
        assert!(list.find("SOME-ID", "x | FLAG_A: mask is ...").is_some());
        assert!(list.find("SOME-ID", "x | FLAG_B|FLAG_A: mask is ...").is_none());
        assert!(list.find("OTHER-ID", "x | FLAG_A: mask is ...").is_none());
    }

    #[test]
    fn mistakes_name_the_line_and_the_fix() {
        for (text, line, needle) in [
            ("id: A\n", 1, "no `reason:`"),
            ("# c\n\nreason: r\n", 3, "no `id:`"),
            ("id: A\nreason: r\n\nid: A\nreason: r\n", 4, "one entry per message id"),
            ("id: A\nwhy: r\n", 2, "unknown key"),
            ("id: A B\nreason: r\n", 1, "spaces"),
            ("  indented\n", 1, "indented"),
            ("id: A\nreason r\n", 2, "not `key: value`"),
        ] {
            let err = AllowList::parse("t.txt", text).err().unwrap_or_else(|| panic!("accepted {text:?}"));
            let msg = err.to_string();
            assert!(msg.contains(&format!("t.txt:{line}")) && msg.contains(needle) && msg.contains("fix:"), "{msg}");
        }
    }
}
