#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz harnesses (tests/fuzz/corpus/<harness>/), deterministically.

    python3 tests/fuzz/make_corpus.py        # (re)writes the hand-made seeds below

The corpus folders also hold inputs the fuzzer found (named by their SHA-1), added with
    build-fuzz/<harness> -merge=1 tests/fuzz/corpus/<harness> build-fuzz/corpus/<harness>
which keeps only those that reach code the folder's inputs do not.

Pipeline harnesses read their bytes as a stream of choices (fuzz_common.hpp): the first byte picks
the template instantiation, the rest sizes, strides, parameters and pixels, so the seeds are one
pseudo-random stream per instantiation. The file readers get small valid files of each kind
(PNG of every colour type and depth, interlaced and paletted; PGM, PPM; BMP, GIF and TGA, which
stb also reads; PFM grey and colour, both byte orders, with NaN and infinities) and a few broken ones.
"""
import os
import random
import struct
import zlib

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")


def write(harness, name, data):
    folder = os.path.join(ROOT, harness)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data)


def stream(seed, first, length):
    r = random.Random(seed)
    return bytes([first]) + bytes(r.randrange(256) for _ in range(length))


def pipelines():
    for i in range(18):
        write("fuzz_binocular", "seed_%02d" % i, stream(1000 + i, i, 600))
        write("fuzz_trinocular", "seed_%02d" % i, stream(2000 + i, i, 600))
    for i in range(8):
        for k in range(2):
            write("fuzz_polarized", "seed_%02d_%d" % (i, k), stream(3000 + 10 * i + k, i, 700))


def png(width, height, colour, depth, rows, palette=None, interlace=0):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    out = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, depth, colour, 0, 0, interlace))
    if palette is not None:
        out += chunk(b"PLTE", palette)
    out += chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b"")
    return out


def raw_rows(width, height, channels, depth, seed):
    r = random.Random(seed)
    bytes_per_row = (width * channels * depth + 7) // 8
    return b"".join(b"\x00" + bytes(r.randrange(256) for _ in range(bytes_per_row)) for _ in range(height))


def images():
    h = "fuzz_image"
    write(h, "grey8.png", png(7, 5, 0, 8, raw_rows(7, 5, 1, 8, 1)))
    write(h, "grey16.png", png(6, 4, 0, 16, raw_rows(6, 4, 1, 16, 2)))
    write(h, "grey1.png", png(9, 3, 0, 1, raw_rows(9, 3, 1, 1, 3)))
    write(h, "rgb8.png", png(5, 4, 2, 8, raw_rows(5, 4, 3, 8, 4)))
    write(h, "rgb16.png", png(3, 3, 2, 16, raw_rows(3, 3, 3, 16, 5)))
    write(h, "grey_alpha8.png", png(4, 4, 4, 8, raw_rows(4, 4, 2, 8, 6)))
    write(h, "rgba8.png", png(4, 3, 6, 8, raw_rows(4, 3, 4, 8, 7)))
    write(h, "rgba16.png", png(2, 2, 6, 16, raw_rows(2, 2, 4, 16, 8)))
    write(h, "palette.png", png(6, 2, 3, 4, raw_rows(6, 2, 1, 4, 9), palette=bytes(range(48))))
    # Adam7: seven passes of filter byte + rows; here all-zero filters over random bytes of the right size
    r = random.Random(10)
    passes = [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2), (0, 1, 1, 2)]
    w, hh, data = 10, 9, b""
    for x0, y0, dx, dy in passes:
        pw, ph = (w - x0 + dx - 1) // dx, (hh - y0 + dy - 1) // dy
        if pw > 0 and ph > 0:
            data += b"".join(b"\x00" + bytes(r.randrange(256) for _ in range(pw)) for _ in range(ph))
    write(h, "interlaced.png", png(w, hh, 0, 8, data, interlace=1))
    write(h, "grey8.pgm", b"P5\n# a comment\n5 3\n255\n" + bytes(range(15)))
    write(h, "grey16.pgm", b"P5 4 2 65535\n" + bytes(range(16)))
    write(h, "rgb.ppm", b"P6\n3 2\n255\n" + bytes(range(18)))
    # BMP, 24-bit, 2x2 (rows padded to 4 bytes)
    pixels = b"\x00\x00\xff\xff\xff\xff\x00\x00" + b"\xff\x00\x00\x00\xff\x00\x00\x00"
    header = b"BM" + struct.pack("<IHHI", 54 + len(pixels), 0, 0, 54)
    info = struct.pack("<IiiHHIIiiII", 40, 2, 2, 1, 24, 0, len(pixels), 2835, 2835, 0, 0)
    write(h, "rgb.bmp", header + info + pixels)
    # GIF 1x1
    write(h, "one.gif", bytes.fromhex("47494638396101000100800000000000ffffff21f90401000000002c00000000010001000002024401003b"))
    # TGA, uncompressed grey 2x2
    write(h, "grey.tga", bytes([0, 0, 3, 0, 0, 0, 0, 0, 0, 0, 0, 0]) + struct.pack("<HHBB", 2, 2, 8, 0) + bytes([1, 2, 3, 4]))
    # broken: truncated PNG, a header claiming a huge image, text
    good = png(16, 16, 0, 8, raw_rows(16, 16, 1, 8, 11))
    write(h, "truncated.png", good[: len(good) // 2])
    write(h, "huge_header.png", png(100000, 100000, 0, 8, b"\x00" * 16))
    write(h, "text.txt", b"not an image\n")


def pfm(width, height, values, scale=-1.0, colour=False):
    kind = b"PF" if colour else b"Pf"
    endian = "<" if scale < 0 else ">"
    return kind + b"\n%d %d\n%g\n" % (width, height, scale) + struct.pack(endian + "%df" % len(values), *values)


def pfms():
    h = "fuzz_pfm"
    inf, nan = float("inf"), float("nan")
    write(h, "grey_le.pfm", pfm(3, 2, [0.5, 1.5, inf, 2.0, -1.0, 3.25]))
    write(h, "grey_be.pfm", pfm(2, 2, [1.0, 2.0, 3.0, 4.0], scale=1.0))
    write(h, "colour.pfm", pfm(2, 1, [1.0, 0.0, 0.0, 2.0, 0.0, 0.0], colour=True))
    write(h, "nan.pfm", pfm(2, 2, [nan, inf, -inf, 0.0]))
    write(h, "truncated.pfm", pfm(4, 4, [1.0] * 16)[:40])
    write(h, "huge.pfm", b"Pf\n1048576 1048576\n-1\n" + b"\x00" * 16)
    write(h, "zero_scale.pfm", b"Pf\n1 1\n0\n" + b"\x00" * 4)
    write(h, "no_scale.pfm", b"Pf\n1 1\n")
    write(h, "text.pfm", b"P5 hello")


def pgms():
    h = "fuzz_pgm"
    write(h, "grey8.pgm", b"P5\n5 3\n255\n" + bytes(range(15)))
    write(h, "grey16.pgm", b"P5\n# comment\n4 2\n65535\n" + bytes(range(16)))
    write(h, "maxval_low.pgm", b"P5 3 1 7\n\x01\x02\x09")
    write(h, "truncated.pgm", b"P5\n10 10\n255\n" + bytes(20))
    write(h, "no_space.pgm", b"P5\n2 2\n255")
    write(h, "maxval_0.pgm", b"P5 1 1 0\n\x00")
    write(h, "huge.pgm", b"P5 1048576 1048576 255\n\x00\x00")
    write(h, "ascii.pgm", b"P2\n2 2\n255\n1 2 3 4\n")


if __name__ == "__main__":
    pipelines()
    images()
    pfms()
    pgms()
