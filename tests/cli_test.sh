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
expect_error "N larger than the width" "-d 400 exceeds the image width 384 (use -d at most 384" match --left "$tsukuba/left.png" --right "$tsukuba/right.png" -d 400 --output "$work/out.pfm"
expect_error "N = 0" "must be in \[1, 4096\]" match --left "$cones/left.png" --right "$cones/right.png" -d 0 --output "$work/out.pfm"
expect_error "N not a number" "needs an integer" match --left "$cones/left.png" --right "$cones/right.png" -d twelve --output "$work/out.pfm"
expect_error "P2 below P1" "P2 must be at least P1" "${match[@]}" --p1 50 --p2 20
expect_error "P2 overflows" "overflow 16 bits.*use --p2 at most" "${match[@]}" --p2 9000 --exact-sums
expect_error "P2 above 254 without --exact-sums" "--p2 300 needs --exact-sums" "${match[@]}" --p2 300
expect_error "N larger than the width, with the numbers" "-d 1000 exceeds the image width 450 (use -d at most 450" match --left "$cones/left.png" --right "$cones/right.png" -d 1000 --output "$work/out.pfm"
expect_error "uniqueness out of range" "--uniqueness" "${match[@]}" --uniqueness 1.5
expect_error "negative speckle size" "--speckle-size must be in \[0, " "${match[@]}" --speckle-size -1
expect_error "speckle range not a number" "--speckle-range must be a number in \[0, 4096\]" "${match[@]}" --speckle-size 100 --speckle-range nan
expect_error "negative speckle range" "--speckle-range must be a number" "${match[@]}" --speckle-size 100 --speckle-range -1
expect_error "disparity range off the image" "must lie inside (-width, width)" "${match[@]}" --min-disparity 400
expect_error "odd minimum disparity with 2 levels" "min_disparity must be even" "${match[@]}" --min-disparity -3 --scales 2
expect_error "minimum disparity not a number" "--min-disparity needs an integer" "${match[@]}" --min-disparity x
expect_error "confidence not PFM or PNG" "--confidence must name a .pfm or .png" "${match[@]}" --confidence "$work/out.tif"
expect_error "right output not PFM" "--right-output must name a .pfm" "${match[@]}" --right-output "$work/out.right.png"
expect_error "bad census" "--census must be" "${match[@]}" --census 3x3
expect_error "bad paths" "--paths must be 4 or 8" "${match[@]}" --paths 6
# bad command lines
expect_error "missing --right" "missing --right" match --left "$cones/left.png" -d 64 --output "$work/out.pfm"
expect_error "missing -d" "missing -d" match --left "$cones/left.png" --right "$cones/right.png" --output "$work/out.pfm"
expect_error "missing --output" "missing --output" match --left "$cones/left.png" --right "$cones/right.png" -d 64
expect_error "output not PFM" "must name a .pfm" match --left "$cones/left.png" --right "$cones/right.png" -d 64 --output "$work/out.png"
expect_error "unknown option" "unknown option --frobnicate" "${match[@]}" --frobnicate
expect_error "a typo gets a suggestion" "unknown option --lefft (did you mean --left?)" match --lefft "$cones/left.png" --right "$cones/right.png" -d 64 --output "$work/out.pfm"
expect_error "a typo in --opt=value form" "unknown option --scals (did you mean --scales?)" "${match[@]}" --scals=2
expect_error "a typo in eval" "did you mean --dataset?" eval --datset "$data/middlebury"
expect_error "option given twice" "option -d given twice" "${match[@]}" -d 32
expect_error "stray argument" "unexpected argument stray" "${match[@]}" stray
expect_error "legend without --color" "--legend needs --color" match --left "$cones/left.png" --right "$cones/right.png" -d 64 --output "$work/out.pfm" --legend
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
if "$tool" match --left "$work/tiny/a/left.png" --right "$work/tiny/a/right.png" -d 4 --output "$work/out.pfm" --quiet 2>"$work/stderr"; then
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

# --help: every command's options with their defaults, exit status 0, nothing on stderr
expect_help() {
  local name=$1; shift
  local want=("$@")
  "$tool" $name --help >"$work/help" 2>"$work/stderr"
  local rc=$?
  [ $rc -eq 0 ] || fail "$name --help: exit status $rc"
  [ -s "$work/stderr" ] && fail "$name --help: wrote to stderr: $(cat "$work/stderr")"
  for w in "${want[@]}"; do grep -qF -- "$w" "$work/help" || fail "$name --help lacks '$w'"; done
  echo "ok: tristereo $name --help"
}
expect_help "" match eval demo "COMMAND --help"
expect_help match --left --right --top --output --color --legend "-d N" "--census 5x5|7x7|9x7" "default 9x7" "--paths 4|8" \
  "default 8" "--p1" "default 24" "--p2" "default 160" "--uniqueness" "--lr-check" "--threads" "--repeat" "--timing" \
  "--speckle-size" "--speckle-range" "--min-disparity" "--confidence" "--right-output" "--quiet" "--weight-regularization" "--vertical-ratio" "--level-weights" "--upsample" "--spatial" "--adaptive-p2" \
  "--no-subpixel" "--exact-sums" "--weighting" "--polar-raw" "--polar-pattern" "--polar-bits" "--dolp" \
  "--dolp-threshold" "--specular-cleanup" "--span-gap" "--reflection-reach" "--no-plane-fill" "--wires" \
  "--wire-prob-left" "--wire-prob-right" "--wire-prob-top" "[1, 4096]"
expect_help eval --dataset --json --baseline --cameras --polarized --wires "-d N" "--census" "--threads" "--polar-bits" \
  "--speckle-size" "--speckle-range"
expect_help demo --scene --out --threads tristereo-demo
"$tool" match --help >"$work/help"
legend_rows=$(grep -o 'in [0-9]* extra rows' "$work/help" | grep -o '[0-9]*')
[ -n "$legend_rows" ] || fail "match --help does not give the legend's rows"
if "$tool" scene --list >/dev/null 2>&1; then
  expect_help scene --preset --seed --out --all --list --width --height --threads --baseline-ratio "default 1"
fi

json_ok() { python3 -c 'import json,sys; json.load(open(sys.argv[1]))' "$1" 2>/dev/null; }
png_size() { python3 -c 'import struct,sys; print(*struct.unpack(">II", open(sys.argv[1],"rb").read(24)[16:24]))' "$1"; }

# --opt=value, the summary line (not with --quiet), the colour legend's rows
rm -f "$work"/out.*
if "$tool" match --left="$cones/left.png" --right="$cones/right.png" -d=64 --output="$work/out.pfm" --color="$work/out.png" \
    >"$work/stdout" 2>"$work/stderr"; then
  [ -s "$work/out.pfm" ] && echo "ok: --opt=value form" || fail "--opt=value: no output"
  grep -q "^tristereo match: 450x375, N=64, density [0-9.]* %, [0-9.]* ms, wrote $work/out.pfm and $work/out.png$" "$work/stdout" \
    && echo "ok: summary line: $(cat "$work/stdout")" || fail "summary line: '$(cat "$work/stdout")'"
  [ "$(png_size "$work/out.png")" = "450 375" ] || fail "--color without --legend: PNG is $(png_size "$work/out.png")"
else
  fail "--opt=value: $(cat "$work/stderr")"
fi
rm -f "$work"/out.*
if "$tool" "${match[@]}" --legend --quiet >"$work/stdout" 2>"$work/stderr"; then
  [ -s "$work/stdout" ] && fail "--quiet: printed '$(cat "$work/stdout")'"
  [ "$(png_size "$work/out.png")" = "450 $((375 + legend_rows))" ] && echo "ok: --legend adds $legend_rows rows, --quiet is quiet" \
    || fail "--legend: PNG is $(png_size "$work/out.png"), want 450 $((375 + legend_rows))"
else
  fail "--legend: $(cat "$work/stderr")"
fi

# a range that starts below 0: every valid disparity inside it, most pixels valid
rm -f "$work"/out.*
if "$tool" match --left "$cones/left.png" --right "$cones/right.png" -d 80 --min-disparity -16 \
    --output "$work/out.pfm" --color "$work/out.png" --legend --quiet 2>"$work/stderr"; then
  python3 - "$work/out.pfm" <<'PY' && echo "ok: --min-disparity -16 -d 80" || fail "--min-disparity -16 -d 80"
import math, struct, sys
f = open(sys.argv[1], "rb")
assert f.readline().strip() == b"Pf"
w, h = map(int, f.readline().split())
scale = float(f.readline())
v = struct.unpack(("<" if scale < 0 else ">") + "%df" % (w * h), f.read(4 * w * h))
valid = [d for d in v if math.isfinite(d)]
assert len(valid) > 0.9 * w * h, len(valid)
assert min(valid) >= -16 and max(valid) <= 63, (min(valid), max(valid))
PY
else
  fail "--min-disparity -16: $(cat "$work/stderr")"
fi

# the confidence (PFM and PNG) and the right view beside the disparity, written together
rm -f "$work"/out.*
if "$tool" "${match[@]}" --lr-check 1 --confidence "$work/out.conf.pfm" --right-output "$work/out.right.pfm" \
    --quiet 2>"$work/stderr" &&
   "$tool" "${match[@]}" --confidence "$work/out.conf.png" --quiet 2>>"$work/stderr"; then
  python3 - "$work/out.pfm" "$work/out.conf.pfm" "$work/out.right.pfm" "$work/out.conf.png" <<'PY' \
    && echo "ok: --confidence and --right-output" || fail "--confidence and --right-output"
import math, struct, sys
def pfm(p):
    f = open(p, "rb")
    assert f.readline().strip() == b"Pf"
    w, h = map(int, f.readline().split())
    s = float(f.readline())
    return w, h, struct.unpack(("<" if s < 0 else ">") + "%df" % (w * h), f.read(4 * w * h))
w, h, d = pfm(sys.argv[1])
_, _, c = pfm(sys.argv[2])
_, _, r = pfm(sys.argv[3])
assert all(0 <= v <= 1 for v in c)
assert all(v == 0 for v, e in zip(c, d) if not math.isfinite(e))  # invalid: confidence 0
assert sum(math.isfinite(v) for v in r) > 0.7 * w * h
# the right view: right pixel xr sees base pixel xr + D_R, whose disparity mostly agrees
agree = total = 0
for y in range(h):
    for xr in range(w):
        dr = r[(h - 1 - y) * w + xr]
        if not math.isfinite(dr): continue
        x = xr + int(round(dr))
        if 0 <= x < w and math.isfinite(d[(h - 1 - y) * w + x]):
            total += 1
            agree += abs(d[(h - 1 - y) * w + x] - dr) <= 1.5
assert total > 0 and agree > 0.95 * total, (agree, total)
png = open(sys.argv[4], "rb").read(24)
assert png[:8] == b"\x89PNG\r\n\x1a\n" and struct.unpack(">II", png[16:24]) == (w, h)
PY
else
  fail "--confidence / --right-output: $(cat "$work/stderr")"
fi

# every --timing line is JSON (binocular with wires here, polarized below)
json_lines() {  # json_lines FILE COUNT NAME
  local n=0 line
  while read -r line; do
    printf '%s\n' "$line" >"$work/line.json"
    json_ok "$work/line.json" || fail "$3: --timing line is not JSON: $line"
    n=$((n + 1))
  done <"$1"
  [ $n -eq "$2" ] && echo "ok: $3: --timing lines are JSON" || fail "$3 --timing: $n lines, want $2"
}
"$tool" "${match[@]}" --wires --timing --repeat 2 >"$work/timing" 2>/dev/null
json_lines "$work/timing" 3 "match --wires"

# eval on one scene folder, with an empty mask (its metrics are null) and a name JSON must escape
scene_q=$work/'co"ne s'
mkdir -p "$scene_q" && cp "$cones"/* "$scene_q"/
printf '{"num_disparities": 64}\n' >"$scene_q/scene.json"
python3 -c '
import struct, sys, zlib
w, h = 450, 375
def chunk(t, d): return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
raw = b"".join(b"\0" + bytes(w) for _ in range(h))
open(sys.argv[1], "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)) +
                              chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))' "$scene_q/mask_empty.png"
if "$tool" eval --dataset "$scene_q" --json "$work/eval.json" >"$work/stdout" 2>"$work/stderr"; then
  python3 -c '
import json, sys
rows = json.load(open(sys.argv[1]))
assert len(rows) == 1 and rows[0]["scene"] == "co\"ne s", rows
assert rows[0]["empty"]["pixels"] == 0 and rows[0]["empty"]["bad2"] is None, rows[0]["empty"]
assert rows[0]["all"]["bad2"] < 20 and rows[0]["nonocc"]["pixels"] > 0, rows[0]' "$work/eval.json" \
    && echo "ok: eval --json on one scene folder parses, an empty mask gives null" || fail "eval --json: $(cat "$work/eval.json")"
else
  fail "eval on one scene folder: $(cat "$work/stderr")"
fi

# tristereo scene, then eval on its folder; scene.json parses
if "$tool" scene --list >/dev/null 2>&1; then
  if "$tool" scene --preset mixed --seed 1 --width 96 --height 64 --out "$work/synthetic" >/dev/null 2>"$work/stderr"; then
    json_ok "$work/synthetic/scene.json" && echo "ok: scene.json parses" || fail "scene.json is not JSON"
    syn=$work/synthetic
    "$tool" match --polar-raw "$syn/polar_raw.png" --right "$syn/right.png" --top "$syn/top.png" -d 16 --wires \
      --output "$work/out.pfm" --timing >"$work/timing" 2>/dev/null
    json_lines "$work/timing" 2 "match --polar-raw --wires"
    if "$tool" eval --dataset "$work/synthetic" --wires --json "$work/synthetic.json" >"$work/stdout" 2>"$work/stderr"; then
      json_ok "$work/synthetic.json" && grep -q "| synthetic |" "$work/stdout" && echo "ok: eval --dataset on a tristereo scene folder" \
        || fail "eval on a scene folder: $(cat "$work/stdout")"
    else
      fail "eval on a scene folder: $(cat "$work/stderr")"
    fi
  else
    fail "tristereo scene: $(cat "$work/stderr")"
  fi
fi

# A PNG decoder for the checks below (grey or RGB, 8 or 16 bit, every filter), in plain Python.
cat >"$work/png_rows.py" <<'PY'
import struct, zlib
def decode(path):
    """(width, height, bit depth, colour type, the unfiltered rows as bytes)"""
    data = open(path, "rb").read(); pos = 8; idat = b""
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        if kind == b"IHDR": w, h, bits, colour = struct.unpack(">IIBB", data[pos + 8:pos + 18])
        if kind == b"IDAT": idat += data[pos + 8:pos + 8 + n]
        pos += 12 + n
    bpp = {0: 1, 2: 3}[colour] * bits // 8; raw = zlib.decompress(idat); stride = bpp * w
    rows = []; prev = bytearray(stride)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0; b = prev[i]; c = prev[i - bpp] if i >= bpp else 0
            p = a + b - c; pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            line[i] = (line[i] + [0, a, b, (a + b) // 2, a if pa <= pb and pa <= pc else b if pb <= pc else c][f]) & 255
        rows.append(bytes(line)); prev = line
    return w, h, bits, colour, rows
PY

# metres: a rig in Middlebury 2014's calib.txt format (cam1's principal point 12.5 px right of
# cam0's: doffs 12.5; baseline 160 mm); depth and points against Z = baseline f / (d + doffs)
printf 'cam0=[400 0 224.5; 0 400 187; 0 0 1]\ncam1=[400 0 237; 0 400 187; 0 0 1]\ndoffs=12.5\nbaseline=160\nwidth=450\nheight=375\nndisp=64\nisint=0\nvmin=0\nvmax=63\ndyavg=0\ndymax=0\n' >"$work/calib.txt"
if "$tool" match --left "$cones/left.png" --right "$cones/right.png" -d 64 --output "$work/metres.pfm" --rig "$work/calib.txt" \
    --depth "$work/depth.pfm" --ply "$work/points.ply" --quiet 2>"$work/stderr" &&
   "$tool" match --left "$cones/left.png" --right "$cones/right.png" -d 64 --output "$work/metres.pfm" --rig "$work/calib.txt" \
    --depth "$work/depth.png" --quiet 2>>"$work/stderr"; then
  python3 - "$work" <<'PY' && echo "ok: --rig calib.txt: depth (PFM, PNG mm) and PLY follow Z = baseline f / (d + doffs)" || fail "--rig: depth or points wrong"
import struct, sys
work = sys.argv[1]
sys.path.insert(0, work)
from png_rows import decode
def pfm(path):
    data = open(path, "rb").read()
    head = data.split(b"\n", 3)
    w, h = map(int, head[1].split()); scale = float(head[2])
    v = struct.unpack(("<" if scale < 0 else ">") + "%df" % (w * h), head[3][:4 * w * h])
    return w, h, [v[(h - 1 - y) * w:(h - y) * w] for y in range(h)]  # top row first
f, cx, cy, baseline, doffs = 400.0, 224.5, 187.0, 0.160, 12.5
w, h, d = pfm(work + "/metres.pfm")
_, _, z = pfm(work + "/depth.pfm")
_, _, bits, colour, rows = decode(work + "/depth.png")
assert bits == 16 and colour == 0
mm = [struct.unpack(">%dH" % w, r) for r in rows]
points = []
for y in range(h):
    for x in range(w):
        if d[y][x] != float("inf") and d[y][x] + doffs > 0:
            want = 1000 * baseline * f / (d[y][x] + doffs)  # millimetres, the dataset's formula
            assert abs(1000 * z[y][x] - want) <= 1e-6 * want, (x, y, z[y][x], want)
            assert mm[y][x] == (round(want) if 1 <= round(want) <= 65535 else 0), (x, y, mm[y][x], want)
            points.append(((x - cx) * want / 1000 / f, (y - cy) * want / 1000 / f, want / 1000))
        else:
            assert z[y][x] == float("inf") and mm[y][x] == 0
ply = open(work + "/points.ply", "rb").read()
header, body = ply.split(b"end_header\n", 1)
assert b"format binary_little_endian 1.0" in header and b"property uchar intensity" in header
count = int(header.split(b"element vertex ")[1].split()[0])
assert count == len(points) and len(body) == 13 * count, (count, len(points), len(body))
for i in range(0, count, 997):
    got = struct.unpack("<fff", body[13 * i:13 * i + 12])
    assert all(abs(g - e) <= 1e-5 * max(1.0, abs(e)) for g, e in zip(got, points[i])), (i, got, points[i])
PY
else
  fail "--rig calib.txt: $(cat "$work/stderr")"
fi
expect_error "--depth without --rig" "--depth and --ply need --rig" "${match[@]}" --depth "$work/out.depth.pfm"
expect_error "--depth not PFM or PNG" "--depth must name a .pfm or .png" "${match[@]}" --rig "$work/calib.txt" --depth "$work/out.tif"
expect_error "--rig and --vertical-ratio" "drop --vertical-ratio" "${match[@]}" --rig "$work/calib.txt" --vertical-ratio 2
sed 's/width=450/width=640/' "$work/calib.txt" >"$work/calib_640.txt"
expect_error "--rig for other images" "--rig is for 640x375 images but the images are 450x375" "${match[@]}" --rig "$work/calib_640.txt" --depth "$work/out.depth.pfm"
sed 's/doffs=12.5/doffs=3/' "$work/calib.txt" >"$work/calib_doffs.txt"
expect_error "calib.txt whose doffs disagrees" "doffs disagrees" "${match[@]}" --rig "$work/calib_doffs.txt"
expect_error "a rig that is not a rig" "not a JSON object\|a line without" "${match[@]}" --rig "$cones/left.png"
printf '{"format": "tristereo-rig", "cameras": {"base": {"width": 450, "height": 375, "fx": 400, "fy": 400, "cx": 224.5, "cy": 187}, "right": {"width": 450, "height": 375, "fx": 0, "fy": 400, "cx": 224.5, "cy": 187, "t": [-0.1, 0, 0]}}}' >"$work/rig_zero_focal.json"
expect_error "rig JSON with a zero focal length" "the right camera's focal lengths must be positive" "${match[@]}" --rig "$work/rig_zero_focal.json"
printf '{"format": "tristereo-rig", "cameras": {"base": {"width": 450, "height": 375, "fx": 400, "fy": 400, "cx": 224.5, "cy": 187}, "right": {"width": 450, "height": 375, "fx": 400, "fy": 400, "cx": 224.5, "cy": 187, "R": [[1, 0, 0], [0, 1, 0.1], [0, 0, 1]], "t": [-0.1, 0, 0]}}}' >"$work/rig_skew.json"
expect_error "rig JSON with a non-orthonormal rotation" "rotation is not orthonormal" "${match[@]}" --rig "$work/rig_skew.json"

sed 's/cam1=\[400 0 237;/cam1=[400 0 224.5;/; s/doffs=12.5/doffs=0/' "$work/calib.txt" >"$work/calib_zero.txt"
# the same rectified rig in KITTI's calib_cam_to_cam.txt (camera 02 beside the base, as KITTI's:
# dropped without --top) and in OpenCV's YAML (two files, no image size): the same depth
"$tool" match "${match[@]:1}" --rig "$work/calib_zero.txt" --depth "$work/depth_calib.pfm" --quiet 2>/dev/null
cat >"$work/calib_cam_to_cam.txt" <<'KITTI'
calib_time: 09-Jan-2012 13:57:47
corner_dist: 9.950000e-02
S_00: 4.500000e+02 3.750000e+02
K_00: 4.000000e+02 0.000000e+00 2.245000e+02 0.000000e+00 4.000000e+02 1.870000e+02 0.000000e+00 0.000000e+00 1.000000e+00
D_00: 0.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00
R_00: 1.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00
T_00: 0.000000e+00 0.000000e+00 0.000000e+00
S_01: 4.500000e+02 3.750000e+02
K_01: 4.000000e+02 0.000000e+00 2.245000e+02 0.000000e+00 4.000000e+02 1.870000e+02 0.000000e+00 0.000000e+00 1.000000e+00
D_01: 0.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00
R_01: 1.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00
T_01: -1.600000e-01 0.000000e+00 0.000000e+00
S_02: 4.500000e+02 3.750000e+02
K_02: 4.000000e+02 0.000000e+00 2.245000e+02 0.000000e+00 4.000000e+02 1.870000e+02 0.000000e+00 0.000000e+00 1.000000e+00
D_02: 0.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00
R_02: 1.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00
T_02: 6.000000e-02 0.000000e+00 0.000000e+00
KITTI
if "$tool" match "${match[@]:1}" --rig "$work/calib_cam_to_cam.txt" --depth "$work/depth_kitti.pfm" --quiet 2>"$work/stderr" &&
   cmp -s "$work/depth_calib.pfm" "$work/depth_kitti.pfm"; then
  echo "ok: KITTI's calib_cam_to_cam.txt gives calib.txt's depth"
else
  fail "KITTI calib_cam_to_cam.txt: $(cat "$work/stderr")"
fi
expect_error "KITTI camera 02 as a top camera beside the base" "within 30 degrees" "${match[@]}" --top "$cones/left.png" --rig "$work/calib_cam_to_cam.txt"
opencv_matrix() {  # NAME ROWS COLS VALUES...
  local name=$1 rows=$2 cols=$3; shift 3
  printf '%s: !!opencv-matrix\n   rows: %s\n   cols: %s\n   dt: d\n   data: [ %s ]\n' "$name" "$rows" "$cols" "$(echo "$@" | sed 's/ /, /g')"
}
{ printf '%%YAML:1.0\n---\n'; opencv_matrix M1 3 3 400 0 224.5 0 400 187 0 0 1; opencv_matrix D1 1 5 0 0 0 0 0
  opencv_matrix M2 3 3 400 0 224.5 0 400 187 0 0 1; opencv_matrix D2 1 5 0 0 0 0 0; } >"$work/intrinsics.yml"
{ printf '%%YAML:1.0\n---\n'; opencv_matrix R 3 3 1 0 0 0 1 0 0 0 1; opencv_matrix T 3 1 -0.16 0 0; } >"$work/extrinsics.yml"
if "$tool" match "${match[@]:1}" --rig "$work/intrinsics.yml,$work/extrinsics.yml" --depth "$work/depth_opencv.pfm" --quiet 2>"$work/stderr"; then
  cmp -s "$work/depth_calib.pfm" "$work/depth_opencv.pfm" && echo "ok: OpenCV's intrinsics.yml,extrinsics.yml give calib.txt's depth" \
    || fail "OpenCV YAML rig: another depth"
elif grep -q "built without OpenCV" "$work/stderr"; then
  echo "ok: without OpenCV, an OpenCV YAML rig is refused: $(cat "$work/stderr")"
else
  fail "OpenCV YAML rig: $(cat "$work/stderr")"
fi

# rectify: a rectified rig's images come back unchanged; an unrectified one's, matched through
# `match --rig` on the raw images, give the disparities of matching `rectify`'s outputs
if "$tool" rectify --rig "$work/calib_zero.txt" --base "$cones/left.png" --right "$cones/right.png" --out "$work/rectified" >"$work/stdout" 2>"$work/stderr"; then
  python3 - "$work" "$cones" <<'PY' && echo "ok: rectify of a rectified rig returns its images" || fail "rectify of a rectified rig changed the images or its rig"
import json, sys
work, cones = sys.argv[1], sys.argv[2]
sys.path.insert(0, work)
from png_rows import decode
def pixels(path):  # the rows of an 8-bit grey or RGB PNG, as bytes
    _, _, bits, colour, rows = decode(path)
    assert bits == 8 and colour in (0, 2)
    return colour, rows
for name in ("left", "right"):
    colour, original = pixels(f"{cones}/{name}.png")
    _, rectified = pixels(f"{work}/rectified/{name}.png")
    if colour == 2:  # the tool's grey: (77 R + 150 G + 29 B + 128) >> 8, as image_io reads colour
        original = [bytes((77 * r[i] + 150 * r[i + 1] + 29 * r[i + 2] + 128) >> 8 for i in range(0, len(r), 3)) for r in original]
    assert original == rectified, name
rig = json.load(open(f"{work}/rectified/rig.json"))
assert rig["format"] == "tristereo-rig" and rig["cameras"]["right"]["t"][0] == -0.16, rig
PY
else
  fail "rectify: $(cat "$work/stderr")"
fi
printf '{"format": "tristereo-rig", "version": 1, "cameras": {"base": {"width": 450, "height": 375, "fx": 400, "fy": 402, "cx": 224.5, "cy": 187, "distortion": [-0.05, 0, 0, 0, 0]}, "right": {"width": 450, "height": 375, "fx": 398, "fy": 401, "cx": 226, "cy": 186, "distortion": [-0.04, 0.01, 0, 0, 0], "R": [[0.9999619231, 0, 0.0087265355], [0, 1, 0], [-0.0087265355, 0, 0.9999619231]], "t": [-0.16, 0.001, 0.0014]}}}\n' >"$work/raw_rig.json"
if "$tool" rectify --rig "$work/raw_rig.json" --base "$cones/left.png" --right "$cones/right.png" --out "$work/raw_rectified" >"$work/stdout" 2>"$work/stderr" &&
   "$tool" match --left "$work/raw_rectified/left.png" --right "$work/raw_rectified/right.png" -d 64 --output "$work/rectified_first.pfm" --quiet 2>>"$work/stderr" &&
   "$tool" match --rig "$work/raw_rig.json" --left "$cones/left.png" --right "$cones/right.png" -d 64 --output "$work/rectified_inside.pfm" \
     --ply "$work/raw.ply" --quiet 2>>"$work/stderr"; then
  cmp -s "$work/rectified_first.pfm" "$work/rectified_inside.pfm" && grep -q "residual\|baseline 0.16" "$work/stdout" &&
    echo "ok: match --rig on raw images equals matching rectify's outputs" || fail "match --rig on raw images differs from rectify + match: $(cat "$work/stdout")"
else
  fail "rectify / match --rig on an unrectified rig: $(cat "$work/stderr")"
fi
expect_error "rectify without --out" "missing --out" rectify --rig "$work/raw_rig.json" --base "$cones/left.png" --right "$cones/right.png"
expect_error "rectify --top without a top camera" "has none" rectify --rig "$work/raw_rig.json" --base "$cones/left.png" --right "$cones/right.png" --top "$cones/left.png" --out "$work/out.dir"

# demo: writes into --out (created), never into the scene folder; refuses --out = the scene
demo_scene=$work/demo_data/cones  # laid out as installed: scenes.tsv one folder up gives N
mkdir -p "$demo_scene" && cp "$cones"/* "$demo_scene"/ && cp "$data/middlebury/scenes.tsv" "$work/demo_data/"
expect_error "demo --out is the scene folder" "is the scene folder" demo --scene "$demo_scene" --out "$demo_scene/"
if "$tool" demo --scene "$demo_scene" --out "$work/demo/out" >"$work/stdout" 2>"$work/stderr"; then
  [ -s "$work/demo/out/tristereo_disparity.pfm" ] && [ -s "$work/demo/out/tristereo_disparity.png" ] || fail "demo: no outputs in --out"
  ls "$demo_scene"/tristereo_* >/dev/null 2>&1 && fail "demo wrote into its scene folder"
  grep -q "wrote $(cd "$work/demo/out" && pwd)/tristereo_disparity.png" "$work/stdout" || fail "demo: no full paths: $(cat "$work/stdout")"
  [ "$(png_size "$work/demo/out/tristereo_disparity.png")" = "450 $((375 + legend_rows))" ] || fail "demo: PNG without its legend"
  echo "ok: demo --out"
else
  fail "demo: $(cat "$work/stderr")"
fi

[ $failures -eq 0 ] && echo "all tool checks passed" || echo "$failures tool checks failed"
[ $failures -eq 0 ]
