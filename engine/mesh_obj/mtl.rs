//! Materials: `.mtl` files named by `mtllib`, read with `tobj::load_mtl_buf` after parvo
//! has checked every line, and texture statements (`map_Kd -s 2 2 1 brick.png`) split into
//! their options and the file name.
//!
//! tobj 4.0.5 panics on a colour with fewer than three numbers (`Kd 0.5`, which the MTL
//! format allows and means grey), fails a whole library on `Kd spectral ...`, reports no
//! line numbers and returns texture options inside the file name. The pre-pass here closes
//! each of these before tobj sees the text.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::mesh_obj::text::{decode, for_each_line, number, Warnings};

/// A surface material from an `.mtl` file: what the lesson's shader needs to light and
/// texture the faces that `usemtl` it.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// The name given by `newmtl`.
    pub name: String,
    /// The `.mtl` file it came from.
    pub library: PathBuf,
    /// `Kd`, the diffuse (Lambert) colour, linear RGB in 0..1; `None` if the file has none.
    pub diffuse: Option<[f32; 3]>,
    /// `Ks`, the specular colour; `None` if the file has none.
    pub specular: Option<[f32; 3]>,
    /// `Ns`, the specular exponent (Blinn-Phong shininess); `None` if the file has none.
    pub shininess: Option<f32>,
    /// `map_Kd`, the diffuse texture, multiplied with `Kd`.
    pub diffuse_texture: Option<TextureMap>,
}

/// A texture statement such as `map_Kd -o 0.5 0 -s 2 2 bricks.png`.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureMap {
    /// The file name as written after the options (it may contain spaces).
    pub name: String,
    /// The file, relative to the `.mtl` file's folder as the MTL format specifies.
    pub path: PathBuf,
    /// The options before the name.
    pub options: TextureOptions,
}

/// Options of a texture statement. `-o` and `-s` transform the texture coordinates,
/// `uv' = uv * scale + offset` (tiling: `-s 4 4` repeats the texture four times).
#[derive(Clone, Debug, PartialEq)]
pub struct TextureOptions {
    /// `-o u [v [w]]`: offset added to the texture coordinates (default 0).
    pub offset: [f32; 3],
    /// `-s u [v [w]]`: scale of the texture coordinates (default 1).
    pub scale: [f32; 3],
    /// `-clamp on`: clamp coordinates to 0..1 instead of repeating.
    pub clamp: bool,
    /// `-bm mult`: bump multiplier (for bump maps).
    pub bump_multiplier: Option<f32>,
    /// Options parvo reads but does not use (`-blendu`, `-mm`, `-imfchan`, ...), as written.
    pub other: Vec<String>,
}

impl Default for TextureOptions {
    fn default() -> Self {
        TextureOptions { offset: [0.0; 3], scale: [1.0; 3], clamp: false, bump_multiplier: None, other: Vec::new() }
    }
}

/// How many arguments each MTL texture option takes: (minimum, maximum, numeric).
fn option_arity(opt: &str) -> Option<(usize, usize, bool)> {
    Some(match opt {
        "-o" | "-s" | "-t" => (1, 3, true),
        "-mm" => (2, 2, true),
        "-bm" | "-boost" | "-texres" => (1, 1, true),
        "-blendu" | "-blendv" | "-cc" | "-clamp" | "-imfchan" | "-type" => (1, 1, false),
        _ => return None,
    })
}

/// Splits a texture statement's arguments into options and the file name.
pub(crate) fn parse_texture(args: &str, dir: &Path) -> std::result::Result<TextureMap, String> {
    let mut options = TextureOptions::default();
    let tokens: Vec<&str> = args.split_ascii_whitespace().collect();
    let mut i = 0;
    while i < tokens.len() {
        let opt = tokens[i];
        let Some((min, max, numeric)) = option_arity(opt) else { break };
        let mut values = Vec::new();
        let mut j = i + 1;
        // Numeric options take up to `max` numbers; the file name never parses as one
        // unless it is the very last token, which must stay the name.
        while j < tokens.len() && values.len() < max && j + 1 < tokens.len() {
            if numeric {
                match number(tokens[j]) {
                    Ok(x) => values.push(x),
                    Err(_) => break,
                }
            } else {
                values.push(0.0);
            }
            j += 1;
        }
        if values.len() < min {
            return Err(format!("texture option `{opt}` needs {min} value(s)"));
        }
        match opt {
            "-o" | "-s" => {
                let target = if opt == "-o" { &mut options.offset } else { &mut options.scale };
                // Missing v and w keep their defaults.
                target[..values.len()].copy_from_slice(&values);
            }
            "-clamp" => options.clamp = tokens[i + 1] == "on",
            "-bm" => options.bump_multiplier = Some(values[0]),
            _ => options.other.push(tokens[i..j].join(" ")),
        }
        i = j;
    }
    let name = tokens.get(i..).map(|t| t.join(" ")).unwrap_or_default();
    if name.is_empty() {
        return Err("texture statement without a file name".into());
    }
    Ok(TextureMap { path: dir.join(&name), name, options })
}

/// Checks one `.mtl` file line by line and rewrites what tobj cannot read safely; returns
/// the text for tobj (same number of lines) and the raw `map_Kd` arguments by material.
fn sanitize(bytes: &[u8], file: &str, warnings: &mut Warnings) -> Result<(String, Vec<(String, String)>)> {
    let mut out = String::with_capacity(bytes.len());
    let mut maps = Vec::new();
    let mut current = String::new();
    for_each_line(bytes, 1, |line, no| {
        let text = decode(line, no, file, warnings);
        let err = |message: String| Error::Obj { path: file.to_string(), line: Some(no), message };
        // Split exactly as tobj does (Unicode white space, which includes the vertical tab
        // that ASCII splitting keeps), and hand tobj the line rebuilt from these tokens, so
        // that what tobj parses is what was checked here. (The fuzzer found a `Ks` after a
        // vertical tab that a different split let through to tobj's panic.)
        let mut tokens = text.split_whitespace();
        let keyword = tokens.next().unwrap_or("");
        let rest = text.trim_start().get(keyword.len()..).unwrap_or("").trim();
        let args: Vec<&str> = tokens.collect();
        let mut keep = if rest.is_empty() { keyword.to_string() } else { format!("{keyword} {rest}") };
        match keyword {
            "" => keep.clear(),
            "newmtl" => {
                if rest.is_empty() {
                    return Err(err("`newmtl` needs a material name".into()));
                }
                current = rest.to_string();
                keep = format!("newmtl {rest}");
            }
            "Ka" | "Kd" | "Ks" | "Ke" | "Tf" => {
                if matches!(args.first(), Some(&"spectral") | Some(&"xyz")) {
                    warnings.push(
                        file,
                        Some(no),
                        format!("`{keyword} {}` colours are not supported; ignored", args[0]),
                    );
                    keep.clear();
                } else {
                    let values =
                        args.iter().map(|a| number(a)).collect::<std::result::Result<Vec<_>, _>>().map_err(err)?;
                    // One value means grey (r = g = b); tobj would panic on it.
                    let rgb = match values.len() {
                        1 => [values[0]; 3],
                        3 => [values[0], values[1], values[2]],
                        n => return Err(err(format!("`{keyword}` needs 1 or 3 numbers, found {n}"))),
                    };
                    keep = format!("{keyword} {} {} {}", rgb[0], rgb[1], rgb[2]);
                }
            }
            "Ns" | "Ni" | "d" | "Tr" | "sharpness" => {
                // `d -halo 0.5`: the last token is the value.
                let Some(value) = args.last() else { return Err(err(format!("`{keyword}` needs a number"))) };
                let value = number(value).map_err(err)?;
                keep = format!("{keyword} {value}");
            }
            "illum" => {
                let model = args.first().and_then(|a| a.parse::<u8>().ok());
                if args.len() != 1 || model.is_none_or(|m| m > 10) {
                    return Err(err("`illum` needs one illumination model number, 0 to 10".into()));
                }
            }
            k if k.starts_with("map_") || matches!(k, "bump" | "disp" | "decal" | "refl") => {
                // Validate now (with the line), parse again after tobj with the folder.
                parse_texture(rest, Path::new("")).map_err(err)?;
                if k == "map_Kd" {
                    if current.is_empty() {
                        return Err(err("`map_Kd` before any `newmtl`".into()));
                    }
                    maps.push((current.clone(), rest.to_string()));
                }
            }
            _ => {}
        }
        out.push_str(&keep);
        out.push('\n');
        Ok(())
    })?;
    Ok((out, maps))
}

/// Reads one `.mtl` file. A missing or unreadable file is a warning (the geometry is still
/// fine and draws in a default colour); a malformed line is an error naming it.
pub(crate) fn load_library(
    path: &Path,
    obj_file: &str,
    obj_line: usize,
    warnings: &mut Warnings,
) -> Result<Vec<Material>> {
    let shown = path.display().to_string();
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) => {
            warnings.push(
                obj_file,
                Some(obj_line),
                format!("cannot read material library {shown} ({e}); its materials draw in a default colour"),
            );
            return Ok(Vec::new());
        }
    };
    load_library_bytes(&bytes, path, warnings)
}

/// Reads `.mtl` text; `path` names it in messages and gives the folder for texture files.
pub(crate) fn load_library_bytes(bytes: &[u8], path: &Path, warnings: &mut Warnings) -> Result<Vec<Material>> {
    let shown = path.display().to_string();
    let (text, maps) = sanitize(bytes, &shown, warnings)?;
    let (materials, _) = tobj::load_mtl_buf(&mut text.as_bytes()).map_err(|e| Error::Obj {
        path: shown.clone(),
        line: None,
        message: format!("tobj could not read the material library: {e}"),
    })?;
    let dir = path.parent().unwrap_or(Path::new(""));
    materials
        .into_iter()
        .map(|m| {
            // tobj keeps `map_Kd`'s options inside the name; parvo's own copy of the raw
            // arguments (the last `map_Kd` of this material) is split properly.
            let raw = maps.iter().rev().find(|(name, _)| *name == m.name).map(|(_, raw)| raw.as_str());
            let diffuse_texture = match raw {
                Some(raw) => Some(parse_texture(raw, dir).map_err(|message| Error::Obj {
                    path: shown.clone(),
                    line: None,
                    message,
                })?),
                None => None,
            };
            Ok(Material {
                name: m.name,
                library: path.to_path_buf(),
                diffuse: m.diffuse,
                specular: m.specular,
                shininess: m.shininess,
                diffuse_texture,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn texture_options_are_split_from_the_name() {
        let t = parse_texture("-s 2 2 1 -o 0.5 -clamp on -blendu off my bricks.png", Path::new("tex")).unwrap();
        assert_eq!(t.name, "my bricks.png");
        assert_eq!(t.path, Path::new("tex/my bricks.png"));
        assert_eq!(t.options.scale, [2.0, 2.0, 1.0]);
        assert_eq!(t.options.offset, [0.5, 0.0, 0.0]);
        assert!(t.options.clamp);
        assert_eq!(t.options.other, vec!["-blendu off".to_string()]);
        assert!(parse_texture("-s 2 2", Path::new("")).is_ok_and(|t| t.name == "2"));
        assert!(parse_texture("-bm", Path::new("")).is_err());
        assert!(parse_texture("", Path::new("")).is_err());
    }
}
