# Sourced by the scripts that keep a generated block of a document current (published-table.sh,
# readme-default.sh): replace_generated_block DOC BEGIN END TEXT CHECK rewrites the lines between
# the marker lines BEGIN and END of DOC with TEXT, or with CHECK=1 shows the difference and returns
# 1 when they are stale. The markers missing: exit 2.
replace_generated_block() {
  local doc="$1" begin="$2" end="$3" text="$4" check="$5" new tmp
  grep -qxF "$begin" "$doc" && grep -qxF "$end" "$doc" || { echo "$doc: the generated block's markers are missing" >&2; exit 2; }
  new="$(awk -v b="$begin" -v e="$end" -v t="$text" '
    $0 == b { print; print t; skip = 1; next }
    $0 == e { skip = 0 }
    !skip { print }' "$doc")"
  if (( check )); then
    diff -u "$doc" <(printf '%s\n' "$new") || return 1
    return 0
  fi
  tmp="$(mktemp "$doc.XXXXXX")"
  printf '%s\n' "$new" > "$tmp"
  mv "$tmp" "$doc"
}
