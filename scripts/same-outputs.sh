#!/usr/bin/env bash
# Behaviour check for refactors: every output of the command line, byte for byte.
#
#   scripts/same-outputs.sh record BIN DIR     write every output of BIN into DIR
#   scripts/same-outputs.sh compare OLD NEW    record both binaries, diff the two trees
#   scripts/same-outputs.sh against REV        build REV (a git revision) in a worktree
#                                              and compare it with this tree's release build
#
# What is recorded (from the repository root, so scene paths read the same):
# - `run WORLD --json` for every scene under worlds/ (the JSON on stdout and every
#   file of --out: summary.json, CSVs, SVGs), and the text summary with the wall
#   time masked (the one figure that is not deterministic);
# - `force WORLD --json` and `force WORLD` for every scene;
# - `validate --json`, `validate`, `figure 1..3 --json`, `figure 1..3` and their files;
# - bare `sandsim` (the built-in default world), run in an empty folder;
# - every command's exit status.
# Exits 1 if `compare`/`against` finds any difference, listing the files that differ.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD

record() {
  local bin dir
  bin=$(realpath "$1")
  mkdir -p "$2"
  dir=$(realpath "$2")
  local status="$dir/status.txt"
  : >"$status"
  # Runs the command line with $dir masked as OUT in its text (paths of --out).
  each() {
    local name=$1
    shift
    local code=0
    "$bin" "$@" >"$dir/$name.stdout" 2>"$dir/$name.stderr" || code=$?
    sed -i -e "s#$dir#OUT#g" \
      -e 's/[0-9.]* s wall, [0-9.]*x real time/WALL/' "$dir/$name.stdout" "$dir/$name.stderr"
    echo "$name $code" >>"$status"
  }
  mkdir -p "$dir/run" "$dir/run_text" "$dir/force" "$dir/figure" "$dir/validate"
  while IFS= read -r world; do
    local key=${world#worlds/}
    key=${key%.toml}
    key=${key//\//_}
    each "run/$key" run "$world" --json --out "$dir/run/$key.out"
    each "run_text/$key" run "$world" --out "$dir/run_text/$key.out"
    each "force/$key.json" force "$world" --json
    each "force/$key" force "$world"
  done < <(find worlds -name '*.toml' | LC_ALL=C sort)
  each validate/json validate --json --out "$dir/validate/json.out"
  each validate/text validate --out "$dir/validate/text.out"
  for n in 1 2 3; do
    each "figure/$n.json" figure "$n" --json --out "$dir/figure/$n.json.out"
    each "figure/$n" figure "$n" --out "$dir/figure/$n.out"
  done
  mkdir -p "$dir/default"
  (cd "$dir/default" && each default/bare)
}

compare() {
  local old=$1 new=$2 work
  work=$(mktemp -d)
  echo "recording $old"
  record "$old" "$work/old"
  echo "recording $new"
  record "$new" "$work/new"
  if diff -r -q "$work/old" "$work/new"; then
    echo "same outputs: $(find "$work/old" -type f | wc -l) files byte for byte"
    rm -rf "$work"
  else
    echo "outputs differ (trees kept in $work)"
    exit 1
  fi
}

case "${1:-}" in
  record) record "$2" "$3" ;;
  compare) compare "$2" "$3" ;;
  against)
    rev=$2
    tree="$repo/target/same-outputs/tree"
    rm -rf "$tree"
    git worktree prune
    git worktree add --detach "$tree" "$rev" >/dev/null
    (cd "$tree" && cargo build --release --quiet -p sandsim --target-dir "$repo/target/same-outputs/target")
    # The worktree stays until the comparison is done: an older binary may
    # read its default world from the source tree it was built in.
    trap 'git worktree remove --force "$tree"' EXIT
    cargo build --release --quiet -p sandsim
    compare "$repo/target/same-outputs/target/release/sandsim" "$repo/target/release/sandsim"
    ;;
  *)
    sed -n '2,16p' "$0"
    exit 2
    ;;
esac
