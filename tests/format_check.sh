#!/usr/bin/env bash
# Fails when a C++ file of the project differs from what clang-format makes of it
# (.clang-format at the top; `make format` rewrites them). Usage: format_check.sh CLANG_FORMAT SOURCE_DIR
set -eu
clang_format=$1 src=$2
cd "$src"
files=$(git ls-files '*.hpp' '*.cpp' 2>/dev/null || find include tests examples benchmarks python -name '*.[ch]pp')
# one run over every file (clang-format's start-up dominates one run per file); its warnings
# name each file and line that differs
if ! printf '%s\n' $files | xargs "$clang_format" --dry-run -Werror 2>"${TMPDIR:-/tmp}/tristereo_format_check.log"; then
  grep -o '^[^:]*:' "${TMPDIR:-/tmp}/tristereo_format_check.log" | sort -u | sed 's/:$//; s/^/not formatted: /'
  echo "run: make format"
  exit 1
fi
echo "every C++ file is formatted ($(printf '%s\n' $files | wc -l) files)"
