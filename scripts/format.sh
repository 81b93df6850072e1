#!/usr/bin/env bash
# Lays out every C++ file of the tree by .clang-format, with clang-format 14 (Debian 12's; other
# versions lay out some lines differently).
#   scripts/format.sh           rewrite the files in place
#   scripts/format.sh --check   name the files that differ and exit 1 if any does (77: no
#                               clang-format 14 here, nothing checked)
set -euo pipefail
cd "$(dirname "$0")/.."
format=${CLANG_FORMAT:-clang-format}
version=$("$format" --version 2>/dev/null | sed -n 's/.*clang-format version \([0-9]*\)\..*/\1/p' || true)
if [ "$version" != 14 ]; then
  echo "format.sh: needs clang-format 14 (found: ${version:-none}); apt-get install clang-format" >&2
  exit 77
fi
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cpp' '*.h' '*.hxx')
else
  mapfile -t files < <(find . -path ./build -prune -o \( -name '*.cpp' -o -name '*.h' \) -print)
fi
if [ "${1:-}" = "--check" ]; then
  "$format" --dry-run -Werror "${files[@]}"
else
  "$format" -i "${files[@]}"
fi
