#!/usr/bin/env python3
"""tristereo beside OpenCV's StereoSGBM on a scene folder, from Python (numpy, matplotlib).

    make python
    PYTHONPATH=build/python python3 examples/python/compare_opencv.py tests/data/middlebury/cones

A scene folder holds left.png and right.png, and optionally gt.pfm (the ground truth, +inf where
unknown) and scene.json (num_disparities). The figure shows the left image and both colourised
disparities (the tool's colour map: dark blue = 0 to dark red = N-1, black = invalid), with
their time and, given gt.pfm, their bad-2 (the share of pixels with known truth whose disparity
is more than 2 px off or missing). --out writes it to a file instead of opening a window.
OpenCV's Python package (Debian: python3-opencv) is optional: without it only tristereo is shown.
"""
import argparse
import json
import os
import time

import numpy as np

import tristereo


def number_of_disparities(folder, given):
    if given:
        return given
    scene = os.path.join(folder, "scene.json")
    if os.path.exists(scene):
        with open(scene) as f:
            return int(json.load(f)["num_disparities"])
    table = os.path.join(folder, os.pardir, "scenes.tsv")  # Middlebury: suggested_num_disparities
    if os.path.exists(table):
        with open(table) as f:
            rows = [line.rstrip("\n").split("\t") for line in f]
        column = rows[0].index("suggested_num_disparities")
        for row in rows[1:]:
            if row[0] == os.path.basename(os.path.normpath(folder)):
                return int(row[column])
    return 64


def bad2(disparity, truth):
    known = np.isfinite(truth)
    with np.errstate(invalid="ignore"):  # inf - inf where both are unknown
        wrong = ~np.isfinite(disparity) | (np.abs(disparity - truth) > 2)
    return 100.0 * np.count_nonzero(wrong & known) / max(1, np.count_nonzero(known))


def opencv_sgbm(left, right, n):
    """StereoSGBM as the tool's `eval --baseline opencv` runs it (7x7 blocks, P1 8*49, P2 32*49)."""
    try:
        import cv2
    except ImportError:
        return None
    cv2.setNumThreads(1)  # one thread, as tristereo's default
    sgbm = cv2.StereoSGBM_create(minDisparity=0, numDisparities=(n + 15) // 16 * 16, blockSize=7,
                                 P1=8 * 49, P2=32 * 49, mode=cv2.STEREO_SGBM_MODE_SGBM)
    fixed = sgbm.compute(left, right)
    return np.where(fixed < 0, np.inf, fixed / 16.0).astype(np.float32)


def timed(run):
    """The result and the milliseconds of the second of two runs (the first warms up)."""
    run()
    start = time.perf_counter()
    result = run()
    return result, 1000.0 * (time.perf_counter() - start)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("scene", help="folder with left.png, right.png (gt.pfm, scene.json)")
    parser.add_argument("-d", "--disparities", type=int, help="N (default: the scene's, else 64)")
    parser.add_argument("--out", help="write the figure to this file (PNG) instead of showing it")
    args = parser.parse_args()

    left = tristereo.read_image(os.path.join(args.scene, "left.png"))
    right = tristereo.read_image(os.path.join(args.scene, "right.png"))
    if left.dtype != np.uint8:  # OpenCV takes 8 bits: keep the top 8 of the largest sample
        shift = max(0, int(max(left.max(), right.max())).bit_length() - 8)
        left, right = (left >> shift).astype(np.uint8), (right >> shift).astype(np.uint8)
    n = number_of_disparities(args.scene, args.disparities)
    gt_path = os.path.join(args.scene, "gt.pfm")
    truth = tristereo.read_pfm(gt_path) if os.path.exists(gt_path) else None

    matcher = tristereo.Binocular(left.shape[1], left.shape[0], disparities=n)
    ours, ours_ms = timed(lambda: matcher.compute(left, right))
    panels = [("tristereo", ours, ours_ms)]
    theirs, theirs_ms = timed(lambda: opencv_sgbm(left, right, n))
    if theirs is not None:
        panels.append(("OpenCV StereoSGBM", theirs, theirs_ms))

    import matplotlib
    if args.out:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, axes = plt.subplots(1, 1 + len(panels), figsize=(4.5 * (1 + len(panels)), 4.2))
    axes[0].imshow(left, cmap="gray")
    axes[0].set_title(f"{os.path.basename(os.path.normpath(args.scene))}: left")
    for axis, (name, disparity, ms) in zip(axes[1:], panels):
        axis.imshow(tristereo.colourise(disparity, 0, n - 1))
        score = f", bad-2 {bad2(disparity, truth):.2f} %" if truth is not None else ""
        axis.set_title(f"{name}: {ms:.0f} ms{score}")
        print(f"{name}: {ms:.1f} ms{score}")
    for axis in axes:
        axis.axis("off")
    figure.tight_layout()
    if args.out:
        figure.savefig(args.out, dpi=80)
        print(f"wrote {args.out}")
    else:
        plt.show()


if __name__ == "__main__":
    main()
