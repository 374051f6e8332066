#!/usr/bin/env bash
# Writes a starter crate on parvo into a new folder: `make new-crate DIR=../my_task6`.
#
# The crate (templates in starter/) has
#   Cargo.toml          parvo by path with default features off, parvo-shader-build for build.rs
#   Cargo.lock          parvo's, so it builds with the versions parvo is tested with
#   .cargo/config.toml  parvo's: links Debian's static glslang instead of building it from source
#   build.rs            compiles shaders/*.vert|frag|comp with parvo-shader-build
#   shaders/            quad.vert, quad.frag
#   src/main.rs         opens a device, draws one textured quad, writes out/quad.png
#   assets/texture.png  parvo's assets/textures/crate.png
#   rustfmt.toml, .gitignore, README.md
set -euo pipefail

die() { echo "new-crate: $*" >&2; exit 1; }

[ $# -eq 1 ] && [ -n "$1" ] || die "usage: make new-crate DIR=../my_task6 (or tools/new_crate.sh DIR)"
parvo=$(cd "$(dirname "$0")/.." && pwd -P)
dir=$1
if [ -e "$dir" ] && [ -n "$(ls -A "$dir" 2>/dev/null)" ]; then
  die "$dir already exists and is not empty; choose a new folder"
fi

# The package name: the folder's name in lower case, other characters as `_`, starting with a letter.
name=$(basename "$dir" | tr '[:upper:]' '[:lower:]' | sed 's/[^a-z0-9_-]/_/g')
case "$name" in [a-z]*) ;; *) name="task_$name" ;; esac

mkdir -p "$dir/src" "$dir/shaders" "$dir/assets" "$dir/.cargo"
dir=$(cd "$dir" && pwd -P)
# A relative path keeps working when both folders move together (e.g. ../parvo).
rel=$(realpath --relative-to="$dir" "$parvo")

sed -e "s|@NAME@|$name|g" -e "s|@PARVO@|$rel|g" "$parvo/starter/Cargo.toml.template" >"$dir/Cargo.toml"
cp "$parvo/starter/build.rs" "$dir/build.rs"
cp "$parvo/starter/src/main.rs" "$dir/src/main.rs"
cp "$parvo"/starter/shaders/* "$dir/shaders/"
cp "$parvo/starter/README.md" "$parvo/starter/.gitignore" "$dir/"
cp "$parvo/.cargo/config.toml" "$dir/.cargo/config.toml"
cp "$parvo/Cargo.lock" "$dir/Cargo.lock"
cp "$parvo/rustfmt.toml" "$dir/rustfmt.toml"
cp "$parvo/assets/textures/crate.png" "$dir/assets/texture.png"

echo "new-crate: wrote crate \`$name\` in $dir (parvo at $rel)"
echo "  next: cd $dir && cargo run --release    # writes out/quad.png"
