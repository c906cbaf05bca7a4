#!/usr/bin/env bash
# Runs every isu command of the README's code blocks verbatim (each line that starts with
# build/cli/isu, with its continuation lines), in order, in a scratch folder where build/, cases/
# and examples/ are the project's: a command the README shows must run on a fresh clone.
#   scripts/readme-commands.sh [BUILD_DIR]     exit 1 naming the first command that fails
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"
work="$(mktemp -d "${TMPDIR:-/tmp}/isu-readme.XXXXXX")"
trap 'rm -rf "$work"' EXIT
ln -s "$build" "$work/build"
ln -s "$root/cases" "$work/cases"
ln -s "$root/examples" "$work/examples"
# The commands: inside ``` blocks, a line starting with build/cli/isu, joined with the lines its
# trailing backslashes continue.
mapfile -t commands < <(awk '
  /^```/ { inblock = !inblock; next }
  !inblock { next }
  cont { line = line "\n" $0; if ($0 !~ /\\$/) { print_cmd(line); cont = 0 } ; next }
  /^build\/cli\/isu / { line = $0; if ($0 ~ /\\$/) cont = 1; else print_cmd(line) }
  function print_cmd(s) { gsub(/\\\n/, " ", s); print s }
' "$root/README.md")
(( ${#commands[@]} > 20 )) || { echo "readme-commands: found only ${#commands[@]} commands in README.md" >&2; exit 2; }
n=0
for c in "${commands[@]}"; do
  n=$((n + 1))
  if ! (cd "$work" && bash -c "$c" > "$work/out-$n.txt" 2>&1); then
    echo "readme-commands: command $n of ${#commands[@]} failed: $c" >&2
    tail -5 "$work/out-$n.txt" >&2
    exit 1
  fi
done
echo "readme-commands: all ${#commands[@]} commands of README.md ran" >&2
