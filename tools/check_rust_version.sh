#!/usr/bin/env bash
# Checks that the rust-version parvo declares is true: at least the rust-version of every
# package in Cargo.lock (cargo metadata reports each package's own `rust-version` field).
# A lower value would promise students a toolchain that cannot build the locked
# dependencies. Needs no second toolchain: it compares the declared numbers.
#
# Usage: tools/check_rust_version.sh   (run by `make lint`)
set -euo pipefail
cd "$(dirname "$0")/.."

# --locked: also fails if Cargo.lock is not current for Cargo.toml.
meta=$(cargo metadata --format-version 1 --locked)

# "1.88" and "1.88.0" are the same version: compare three numbers.
norm() { awk -F. '{ printf "%d.%d.%d\n", $1, $2, ($3 == "" ? 0 : $3) }' <<<"$1"; }

# The dependencies: every locked package that is not a member of this workspace.
deps=$(jq -r '(.workspace_members) as $m | .packages[]
  | select(.rust_version != null and (.id as $id | $m | index($id) | not))
  | "\(.rust_version) \(.name) \(.version)"' <<<"$meta")
highest=$(while read -r rv name version; do echo "$(norm "$rv") $name $version"; done <<<"$deps" | sort -V | tail -n 1)
read -r need need_name need_version <<<"$highest"

status=0
while read -r name declared; do
  if [ "$declared" = "null" ]; then
    echo "rust-version: $name declares none; set rust-version = \"${need%.0}\" in Cargo.toml ([workspace.package])"
    status=1
  elif [ "$(printf '%s\n%s\n' "$(norm "$declared")" "$need" | sort -V | head -n 1)" != "$need" ]; then
    echo "rust-version: $name declares $declared, but the locked $need_name $need_version needs $need;" \
      "raise rust-version in Cargo.toml ([workspace.package])"
    status=1
  else
    echo "rust-version: $name declares $declared; the highest locked dependency needs $need ($need_name $need_version)"
  fi
done < <(jq -r '(.workspace_members) as $m | .packages[] | select(.id as $id | $m | index($id))
  | "\(.name) \(.rust_version)"' <<<"$meta")
exit $status
