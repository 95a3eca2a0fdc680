# Shared by the scripts that run what cargo built (sourced).

# cargo_target_dir: the absolute target directory cargo builds the workspace of the current
# folder into, as cargo itself resolves it: CARGO_TARGET_DIR (absolute, or relative to the
# current folder), a `build.target-dir` of a .cargo/config.toml, or the workspace's `target`.
cargo_target_dir() {
  local dir
  dir=$(cargo metadata --format-version 1 --no-deps --offline |
    sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')
  [ -n "$dir" ] || { echo "cannot find cargo's target directory (cargo metadata)" >&2; return 2; }
  printf '%s\n' "$dir"
}
