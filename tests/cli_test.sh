#!/usr/bin/env bash
# The tristereo tool on good and bad input: every error is one line on stderr, exit status 2,
# and no output file (nor a leftover temporary). Usage: cli_test.sh TOOL DATA_DIR WORK_DIR
set -u
tool=$1 data=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
cones=$data/middlebury/cones tsukuba=$data/middlebury/tsukuba
failures=0

fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect_error NAME PATTERN ARGS...: exit 2, one stderr line matching PATTERN, no outputs
expect_error() {
  local name=$1 pattern=$2; shift 2
  rm -f "$work"/out.* "$work"/*.partial
  "$tool" "$@" >"$work/stdout" 2>"$work/stderr"
  local rc=$?
  local lines; lines=$(wc -l <"$work/stderr")
  [ $rc -eq 2 ] || fail "$name: exit status $rc, want 2"
  [ "$lines" -eq 1 ] || fail "$name: $lines lines on stderr, want 1: $(cat "$work/stderr")"
  grep -q -- "$pattern" "$work/stderr" || fail "$name: stderr '$(cat "$work/stderr")' lacks '$pattern'"
  ls "$work"/out.* "$work"/*.partial >/dev/null 2>&1 && fail "$name: left an output file behind"
  echo "ok: $name -> $(cat "$work/stderr")"
}

match=(match --left "$cones/left.png" --right "$cones/right.png" -d 64 --output "$work/out.pfm" --color "$work/out.png")

# bad files
head -c 1000 "$cones/left.png" >"$work/truncated.png"
echo "not an image" >"$work/text.png"
: >"$work/empty.png"
mkdir -p "$work/folder.png"
expect_error "missing file" "cannot read '$work/none.png'" match --left "$work/none.png" --right "$cones/right.png" -d 64 --output "$work/out.pfm"
expect_error "truncated PNG" "corrupt or truncated" match --left "$work/truncated.png" --right "$cones/right.png" -d 64 --output "$work/out.pfm"
expect_error "not an image" "not a readable image" match --left "$cones/left.png" --right "$work/text.png" -d 64 --output "$work/out.pfm"
expect_error "empty file" "empty" match --left "$work/empty.png" --right "$cones/right.png" -d 64 --output "$work/out.pfm"
expect_error "a folder" "cannot read" match --left "$work/folder.png" --right "$cones/right.png" -d 64 --output "$work/out.pfm"
# bad sizes and ranges
expect_error "size mismatch" "450x375 but --right is 384x288" match --left "$cones/left.png" --right "$tsukuba/right.png" -d 16 --output "$work/out.pfm"
expect_error "N larger than the width" "exceeds the image width" match --left "$tsukuba/left.png" --right "$tsukuba/right.png" -d 400 --output "$work/out.pfm"
expect_error "N = 0" "must be in \[1, 4096\]" match --left "$cones/left.png" --right "$cones/right.png" -d 0 --output "$work/out.pfm"
expect_error "N not a number" "needs an integer" match --left "$cones/left.png" --right "$cones/right.png" -d twelve --output "$work/out.pfm"
expect_error "P2 below P1" "P2 must be at least P1" "${match[@]}" --p1 50 --p2 20
expect_error "P2 overflows" "overflow 16 bits" "${match[@]}" --p2 9000
expect_error "uniqueness out of range" "--uniqueness" "${match[@]}" --uniqueness 1.5
expect_error "bad census" "--census must be" "${match[@]}" --census 3x3
expect_error "bad paths" "--paths must be 4 or 8" "${match[@]}" --paths 6
# bad command lines
expect_error "missing --right" "missing --right" match --left "$cones/left.png" -d 64 --output "$work/out.pfm"
expect_error "missing -d" "missing -d" match --left "$cones/left.png" --right "$cones/right.png" --output "$work/out.pfm"
expect_error "missing --output" "missing --output" match --left "$cones/left.png" --right "$cones/right.png" -d 64
expect_error "output not PFM" "must name a .pfm" match --left "$cones/left.png" --right "$cones/right.png" -d 64 --output "$work/out.png"
expect_error "unknown option" "unknown option --frobnicate" "${match[@]}" --frobnicate
expect_error "option without value" "needs a value" match --left
expect_error "unknown command" "unknown command" frobnicate
expect_error "no command" "missing command"
# unwritable outputs: neither file appears when one of them cannot be written
expect_error "output folder missing" "cannot write '$work/no/such/dir/out.png'" match --left "$cones/left.png" --right "$cones/right.png" -d 64 --output "$work/out.pfm" --color "$work/no/such/dir/out.png"
expect_error "eval without scenes" "no scene folders" eval --dataset "$work"

# a good run: both files, whole, and the timing line
rm -f "$work"/out.*
if "$tool" "${match[@]}" --timing --repeat 2 >"$work/stdout" 2>"$work/stderr"; then
  [ "$(grep -c '"total_ms"' "$work/stdout")" -eq 2 ] || fail "good run: want 2 timing lines, got $(cat "$work/stdout")"
  head -c 13 "$work/out.pfm" | grep -q "^Pf" || fail "good run: output is not a PFM"
  size=$(stat -c %s "$work/out.pfm")
  [ "$size" -eq $((14 + 450 * 375 * 4)) ] || fail "good run: PFM has $size bytes"
  [ -s "$work/out.png" ] || fail "good run: no colour PNG"
  [ -s "$work/stderr" ] && fail "good run: wrote to stderr: $(cat "$work/stderr")"
  ls "$work"/*.partial >/dev/null 2>&1 && fail "good run: left a temporary file"
  echo "ok: good run"
else
  fail "good run failed: $(cat "$work/stderr")"
fi

[ $failures -eq 0 ] && echo "all tool checks passed" || echo "$failures tool checks failed"
[ $failures -eq 0 ]
