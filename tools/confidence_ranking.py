#!/usr/bin/env python3
"""How well tristereo's confidence ranks its errors (issue 26): for each scene folder, match with
--confidence, sort the pixels with ground truth by confidence (invalid pixels last), and give
bad-2 (invalid or more than 2 px off) of the most confident 50 / 80 / 95 / 100 % of them. A
random ranking has the 100 % figure at every share, so the gap to it is what the confidence buys.

    tools/confidence_ranking.py TOOL DATASET [DATASET ...] [-- MATCH OPTIONS]

DATASET: a scene folder (left.png, right.png, gt.pfm; N from scene.json or the folder's
scenes.tsv) or a folder of them. Binocular, as `tristereo eval`; `-- --top` is not needed for
trinocular matching: give --trinocular before the datasets to add each scene's top.png.
Prints a Markdown table.
"""
import json
import math
import os
import struct
import subprocess
import sys
import tempfile

SHARES = (0.5, 0.8, 0.95, 1.0)


def read_pfm(path):
    with open(path, "rb") as f:
        if f.readline().strip() != b"Pf":
            raise ValueError(path + ": not a grey PFM")
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        v = struct.unpack(("<" if scale < 0 else ">") + "%df" % (w * h), f.read(4 * w * h))
    return w, h, v


def disparities(folder):
    meta = os.path.join(folder, "scene.json")
    if os.path.exists(meta):
        with open(meta) as f:
            n = json.load(f).get("num_disparities", 0)
        if n:
            return n
    tsv = os.path.join(os.path.dirname(os.path.abspath(folder)), "scenes.tsv")
    with open(tsv) as f:
        header = f.readline().rstrip("\n").split("\t")
        for line in f:
            row = dict(zip(header, line.rstrip("\n").split("\t")))
            if row["scene"] == os.path.basename(os.path.abspath(folder)):
                return int(row["suggested_num_disparities"])
    raise ValueError(folder + ": no number of disparities")


def scenes(dataset):
    if os.path.exists(os.path.join(dataset, "left.png")):
        return [dataset]
    return sorted(os.path.join(dataset, s) for s in os.listdir(dataset)
                  if os.path.exists(os.path.join(dataset, s, "left.png")))


def ranking(tool, folder, options, work, trinocular):
    out, conf = os.path.join(work, "d.pfm"), os.path.join(work, "c.pfm")
    cmd = [tool, "match", "--left", os.path.join(folder, "left.png"),
           "--right", os.path.join(folder, "right.png"), "-d", str(disparities(folder)),
           "--output", out, "--confidence", conf, "--quiet"] + options
    if trinocular:
        cmd += ["--top", os.path.join(folder, "top.png")]
    subprocess.run(cmd, check=True)
    _, _, d = read_pfm(out)
    _, _, c = read_pfm(conf)
    _, _, gt = read_pfm(os.path.join(folder, "gt.pfm"))
    pixels = [(c[i], not (math.isfinite(d[i]) and abs(d[i] - gt[i]) <= 2.0))
              for i in range(len(gt)) if math.isfinite(gt[i])]
    pixels.sort(key=lambda p: -p[0])  # stable: ties keep image order
    row = []
    for share in SHARES:
        top = pixels[:max(1, int(round(share * len(pixels))))]
        row.append(100.0 * sum(bad for _, bad in top) / len(top))
    return row


def main(argv):
    if "--" in argv:
        i = argv.index("--")
        argv, options = argv[:i], argv[i + 1:]
    else:
        options = []
    if len(argv) < 3:
        sys.exit(__doc__)
    trinocular = "--trinocular" in argv
    argv = [a for a in argv if a != "--trinocular"]
    tool = argv[1]
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for dataset in argv[2:]:
            for folder in scenes(dataset):
                rows.append((os.path.basename(os.path.abspath(folder)), ranking(tool, folder, options, work, trinocular)))
    print("| scene | " + " | ".join("bad-2, most confident %d %%" % round(100 * s) for s in SHARES[:-1])
          + " | bad-2, all (random ranking) |")
    print("|---|" + "---:|" * len(SHARES))
    for name, row in rows:
        print("| %s | %s |" % (name, " | ".join("%.2f" % v for v in row)))
    mean = [sum(r[k] for _, r in rows) / len(rows) for k in range(len(SHARES))]
    print("| mean | %s |" % " | ".join("%.2f" % v for v in mean))


if __name__ == "__main__":
    main(sys.argv)
