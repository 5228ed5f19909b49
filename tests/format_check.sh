#!/usr/bin/env bash
# Fails when a C++ file of the project differs from what clang-format makes of it
# (.clang-format at the top; `make format` rewrites them). Usage: format_check.sh CLANG_FORMAT SOURCE_DIR
set -eu
clang_format=$1 src=$2
cd "$src"
bad=0
while IFS= read -r f; do
  if ! "$clang_format" --dry-run -Werror "$f" >/dev/null 2>&1; then
    echo "not formatted: $f"
    bad=$((bad + 1))
  fi
done < <(git ls-files '*.hpp' '*.cpp' 2>/dev/null || find include tests examples benchmarks -name '*.[ch]pp')
if [ "$bad" -ne 0 ]; then
  echo "$bad file(s) not formatted; run: make format"
  exit 1
fi
echo "every C++ file is formatted"
