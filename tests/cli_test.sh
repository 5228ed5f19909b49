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

# malformed files that fuzzing suggested (tests/fuzz; the regressions are fuzz_image's crash inputs)
seeds=$data/../fuzz/corpus/fuzz_image regressions=$data/../fuzz/regressions/fuzz_image
small=(--right "$cones/right.png" -d 64 --output "$work/out.pfm")
expect_error "PNG claiming 100000x100000 pixels" "image too large" match --left "$seeds/huge_header.png" "${small[@]}"
# 16384 x 16384 (within the reader's limit) without pixel data (stb does not check CRCs)
printf '\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0\x40\0\0\0\x40\0\x08\0\0\0\0\0\0\0\0\0\0\0\0IEND\xaeB`\x82' >"$work/big_empty.png"
expect_error "PNG of 16384x16384 with no pixels" "corrupt or truncated" match --left "$work/big_empty.png" "${small[@]}"
expect_error "PNG chunk longer than the file" "corrupt or truncated" match --left "$regressions/png_chunk_longer_than_file.png" "${small[@]}"
expect_error "PGM header number past INT_MAX" "header number out of range" match --left "$cones/left.png" --right "$regressions/pnm_header_int_overflow.pgm" -d 64 --output "$work/out.pfm"
printf 'P5\n99999999999 2\n255\n' >"$work/long_width.pgm"
expect_error "PGM width of 11 digits" "header number out of range" match --left "$work/long_width.pgm" "${small[@]}"
printf 'P5\n4000 4000\n255\n\1\2\3' >"$work/short.pgm"
expect_error "PGM shorter than its header says" "corrupt or truncated" match --left "$work/short.pgm" "${small[@]}"
expect_error "GIF (not PNG, PGM or PPM)" "not a readable image" match --left "$regressions/gif_huge_dimensions.gif" "${small[@]}"
expect_error "BMP (not PNG, PGM or PPM)" "not a readable image" match --left "$seeds/rgb.bmp" "${small[@]}"
expect_error "truncated --polar-raw" "cannot read '$work/truncated.png': corrupt or truncated" match --polar-raw "$work/truncated.png" "${small[@]}"
expect_error "truncated --top" "cannot read '$work/truncated.png'" match --left "$cones/left.png" --top "$work/truncated.png" "${small[@]}"
# tiny scenes from PGM bytes (the reader goes by content, not by name)
mkdir -p "$work/tiny/a"
pgm8() { printf 'P5\n6 4\n255\n'; for i in $(seq 0 23); do printf "\\$(printf %o $(( (i * 37 + 11) % 200 + 20 )))"; done; }
pgm16() { printf 'P5\n6 4\n65535\n'; for i in $(seq 0 23); do printf "\\$(printf %o $(( (i * 37 + 11) % 200 + 20 )))\\0"; done; }
pgm8 >"$work/tiny/a/left.png"
pgm16 >"$work/tiny/a/right.png"
# a 16-bit --right is read as documented (shifted to its top 8 bits), not refused
rm -f "$work"/out.*
if "$tool" match --left "$work/tiny/a/left.png" --right "$work/tiny/a/right.png" -d 4 --output "$work/out.pfm" 2>"$work/stderr"; then
  [ -s "$work/out.pfm" ] && echo "ok: 16-bit --right with an 8-bit --left is read" || fail "16-bit --right: no output"
else
  fail "16-bit --right: $(cat "$work/stderr")"
fi
rm -f "$work"/out.*
printf '{"num_disparities": 4}\n' >"$work/tiny/a/scene.json"
nan_pfm() { printf 'Pf\n6 4\n-1\n'; for i in $(seq 1 24); do printf '\0\0\300\177'; done; }  # NaN, little-endian
nan_pfm >"$work/tiny/a/gt.pfm"
if "$tool" eval --dataset "$work/tiny" >"$work/stdout" 2>"$work/stderr"; then
  grep -q "| a | 4 | - |" "$work/stdout" && echo "ok: gt.pfm of NaN counts as unknown ground truth" || fail "NaN gt: $(cat "$work/stdout")"
else
  fail "NaN gt: $(cat "$work/stderr")"
fi
head -c 30 "$work/tiny/a/gt.pfm" >"$work/short.pfm" && mv "$work/short.pfm" "$work/tiny/a/gt.pfm"
expect_error "truncated gt.pfm" "truncated PFM data" eval --dataset "$work/tiny"
printf 'Pf\n99999999999 4\n-1\n' >"$work/tiny/a/gt.pfm"
expect_error "PFM width of 11 digits" "bad PFM size" eval --dataset "$work/tiny"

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
