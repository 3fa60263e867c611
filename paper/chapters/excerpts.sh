#!/bin/sh
# Keep the code excerpts of the chapters equal to the source they quote.
#   usage: paper/chapters/excerpts.sh --check|--update [CHAPTER.md ...]
# (default: every paper/chapters/*.md). In a chapter,
#   <!-- excerpt src/isph/pressure/ppe_source.cpp velocity_divergence -->
#   ```cpp
#   ...
#   ```
#   <!-- end excerpt -->
# stands for the lines of that file between `// book: velocity_divergence`
# and `// book: end velocity_divergence` (the marker lines left out).
# --update rewrites the blocks from the source; --check fails (exit 1),
# naming the chapter, if a block differs from its source or a marker is
# missing (ctest unit.book_excerpts runs it).
set -eu
mode=${1:?usage: excerpts.sh --check|--update [CHAPTER.md ...]}
shift
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
[ $# -gt 0 ] || set -- "$here"/*.md
status=0
for chapter in "$@"; do
  tmp=$(mktemp)
  if ! awk -v root="$root" -v chapter="$chapter" '
    function excerpt(path, marker,   line, inside, seen, done) {
      inside = 0; seen = 0; done = 0
      while ((getline line < (root "/" path)) > 0) {
        if (line ~ ("// book: end " marker "$")) { if (inside) done = 1; inside = 0; continue }
        if (line ~ ("// book: " marker "$")) { inside = 1; seen = 1; continue }
        if (inside) print line
      }
      close(root "/" path)
      if (!seen || !done) {
        printf "excerpts.sh: %s: no block \"// book: %s\" ... \"// book: end %s\" in %s\n", chapter, marker, marker, path > "/dev/stderr"
        failed = 1
      }
    }
    /^<!-- excerpt [^ ]+ [^ ]+ -->$/ {
      print; print "```cpp"; excerpt($3, $4); print "```"
      skipping = 1; next
    }
    /^<!-- end excerpt -->$/ { skipping = 0; print; next }
    !skipping { print }
    END { if (skipping) { printf "excerpts.sh: %s: an excerpt is not closed\n", chapter > "/dev/stderr"; exit 1 }
          exit failed }
  ' "$chapter" > "$tmp"; then
    status=1
    rm -f "$tmp"
    continue
  fi
  if cmp -s "$tmp" "$chapter"; then
    rm -f "$tmp"
  elif [ "$mode" = --update ]; then
    mv "$tmp" "$chapter"
    echo "excerpts.sh: updated $chapter"
  else
    echo "excerpts.sh: $chapter quotes code that has changed (paper/chapters/excerpts.sh --update)" >&2
    diff "$chapter" "$tmp" | head -n 20 >&2 || true
    rm -f "$tmp"
    status=1
  fi
done
exit $status
