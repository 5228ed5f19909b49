"""The Python module against the tristereo tool (the oracle: its PFM outputs, bit for bit, and
its --help), on a Middlebury scene and on a rendered scene; bad input; threads.

ctest runs this with TRISTEREO_TOOL (the tool), TRISTEREO_TEST_DATA (tests/data) and
TRISTEREO_WORK (a scratch folder) set, and the module's folder on PYTHONPATH.
"""
import os
import re
import subprocess
import threading
import time

import numpy as np
import pytest

import tristereo

TOOL = os.environ["TRISTEREO_TOOL"]
DATA = os.environ["TRISTEREO_TEST_DATA"]
WORK = os.environ["TRISTEREO_WORK"]
CONES = os.path.join(DATA, "middlebury", "cones")
TEDDY = os.path.join(DATA, "middlebury", "teddy")
TSUKUBA = os.path.join(DATA, "middlebury", "tsukuba")


def tool(*args):
    run = subprocess.run([TOOL, *map(str, args)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return run.stdout


def tool_match(name, *args):
    """The tool's disparity (and the extra outputs it was asked for) as arrays."""
    out = os.path.join(WORK, name + ".pfm")
    tool("match", "--quiet", "--output", out, *args)
    return tristereo.read_pfm(out)


def pair(folder):
    return (tristereo.read_image(os.path.join(folder, "left.png")),
            tristereo.read_image(os.path.join(folder, "right.png")))


def same(a, b):
    """Bit for bit, +inf included."""
    assert a.dtype == b.dtype and a.shape == b.shape
    assert np.array_equal(a.view(np.uint32), b.view(np.uint32)), \
        f"{np.count_nonzero(a.view(np.uint32) != b.view(np.uint32))} pixels differ"


@pytest.fixture(scope="module")
def scene():
    """A rendered window scene: base, right and top images and the polarization mosaic."""
    folder = os.path.join(WORK, "scene_facade_shop")
    tool("scene", "--preset", "facade_shop", "--seed", 3, "--width", 192, "--height", 128, "--out", folder)
    return folder


def test_version_and_module():
    assert re.fullmatch(r"\d+\.\d+\.\d+", tristereo.__version__)
    assert tristereo.__version__ in tool("--version")
    for name in ("Binocular", "Trinocular", "Polarized", "match", "defaults", "read_image",
                 "read_pfm", "write_pfm", "colourise"):
        assert hasattr(tristereo, name), name


def test_binocular_defaults_equal_the_tool():
    left, right = pair(CONES)
    assert left.dtype == np.uint8 and left.shape == (375, 450)
    matcher = tristereo.Binocular(450, 375, disparities=64)
    same(matcher.compute(left, right),
         tool_match("cones", "--left", f"{CONES}/left.png", "--right", f"{CONES}/right.png", "-d", 64))


@pytest.mark.parametrize("options,flags", [
    (dict(paths=4, p1=10, p2=120, uniqueness=0.05, lr_check=1, subpixel=False),
     ["--paths", 4, "--p1", 10, "--p2", 120, "--uniqueness", 0.05, "--lr-check", 1, "--no-subpixel"]),
    (dict(min_disparity=-16, scales=2, speckle_size=60, speckle_range=1.5, census="5x5"),
     ["--min-disparity", -16, "--scales", 2, "--speckle-size", 60, "--speckle-range", 1.5,
      "--census", "5x5"]),
    (dict(threads=2, scales=3, spatial="bilinear", level_weights=(2, 1, 1), upsample="paper"),
     ["--threads", 2, "--scales", 3, "--spatial", "bilinear", "--level-weights", "2,1,1",
      "--upsample", "paper"]),
])
def test_binocular_options_equal_the_tool(options, flags):
    left, right = pair(TEDDY)
    ours = tristereo.match(left, right, disparities=64, **options)
    same(ours, tool_match("teddy", "--left", f"{TEDDY}/left.png", "--right", f"{TEDDY}/right.png",
                          "-d", 64, *flags))


def test_optional_outputs_equal_the_tool():
    left, right = pair(CONES)
    matcher = tristereo.Binocular(450, 375, disparities=64, lr_check=1, right_view=True)
    disparity, confidence, right_disparity = matcher.compute(left, right, confidence=True,
                                                             right_disparity=True)
    conf_pfm, right_pfm = os.path.join(WORK, "conf.pfm"), os.path.join(WORK, "right.pfm")
    same(disparity, tool_match("cones_more", "--left", f"{CONES}/left.png", "--right",
                               f"{CONES}/right.png", "-d", 64, "--lr-check", 1, "--confidence",
                               conf_pfm, "--right-output", right_pfm))
    same(confidence, tristereo.read_pfm(conf_pfm))
    same(right_disparity, tristereo.read_pfm(right_pfm))
    assert confidence.min() >= 0 and confidence.max() <= 1
    assert np.all(confidence[~np.isfinite(disparity)] == 0)
    only_confidence = matcher.compute(left, right, confidence=True)
    assert isinstance(only_confidence, tuple) and len(only_confidence) == 2
    with pytest.raises(ValueError, match="right"):
        tristereo.Binocular(450, 375).compute(left, right, right_disparity=True)


def test_trinocular_equals_the_tool(scene):
    base, right = pair(scene)
    top = tristereo.read_image(os.path.join(scene, "top.png"))
    matcher = tristereo.Trinocular(192, 128, disparities=32, vertical_ratio=1.0)
    same(matcher.compute(base, right, top),
         tool_match("tri", "--left", f"{scene}/left.png", "--right", f"{scene}/right.png", "--top",
                    f"{scene}/top.png", "-d", 32, "--vertical-ratio", 1))
    same(tristereo.match(base, right, top=top, disparities=32, weighting="sum"),
         tool_match("tri_sum", "--left", f"{scene}/left.png", "--right", f"{scene}/right.png",
                    "--top", f"{scene}/top.png", "-d", 32, "--vertical-ratio", 1, "--weighting", "sum"))


@pytest.mark.parametrize("cameras", [2, 3])
def test_polarized_equals_the_tool(scene, cameras):
    raw = tristereo.read_image(os.path.join(scene, "polar_raw.png"))
    right = tristereo.read_image(os.path.join(scene, "right.png"))
    top = tristereo.read_image(os.path.join(scene, "top.png")) if cameras == 3 else None
    assert raw.dtype == np.uint16 and raw.shape == (128, 192)
    flags = ["--polar-raw", f"{scene}/polar_raw.png", "--right", f"{scene}/right.png", "-d", 32]
    if cameras == 3:
        flags += ["--top", f"{scene}/top.png", "--vertical-ratio", 1]
    expected = tool_match(f"polar{cameras}", *flags)
    matcher = tristereo.Polarized(192, 128, cameras=cameras, disparities=32)
    same(matcher.compute(raw, right, top), expected)
    same(tristereo.match(polar_raw=raw, right=right, top=top, disparities=32), expected)
    dolp = matcher.dolp
    assert dolp.dtype == np.float32 and dolp.shape == (128, 192) and 0 <= dolp.min() <= dolp.max() <= 1
    assert matcher.intensity.dtype == np.uint8 and matcher.filled.shape == (128, 192)
    assert 0 <= matcher.filled_regions <= matcher.regions
    assert matcher.timing["total"] > 0
    with pytest.raises(ValueError, match="polar_bits=8"):
        matcher.compute((raw >> 4).astype(np.uint8), right, top)
    with pytest.raises(ValueError, match="beyond polar_bits=12"):
        matcher.compute(raw | np.uint16(0x8000), right, top)


def help_defaults():
    """The defaults that `tristereo match --help` states, by option."""
    found = {}
    for line in tool("match", "--help").splitlines():
        if m := re.match(r"\s+(-d|--[a-z0-9-]+)\s.*; default ([^ ;]+)$", line):
            found[m.group(1)] = m.group(2)
    return found


KEYWORDS = {"min_disparity": "--min-disparity", "census": "--census", "paths": "--paths",
            "scales": "--scales", "p1": "--p1", "p2": "--p2", "adaptive_p2": "--adaptive-p2",
            "uniqueness": "--uniqueness", "lr_check": "--lr-check", "speckle_size": "--speckle-size",
            "speckle_range": "--speckle-range", "threads": "--threads", "upsample": "--upsample",
            "spatial": "--spatial", "level_weights": "--level-weights",
            "weight_regularization": "--weight-regularization", "dolp_threshold": "--dolp-threshold",
            "specular_cleanup": "--specular-cleanup", "span_gap": "--span-gap",
            "reflection_reach": "--reflection-reach", "polar_pattern": "--polar-pattern"}


def test_defaults_are_the_tools_and_the_libraries():
    stated = help_defaults()
    defaults = tristereo.defaults("polarized")
    for keyword, option in KEYWORDS.items():
        value = defaults[keyword]
        text = ",".join(map(str, value)) if isinstance(value, tuple) else str(value)
        if isinstance(value, float):  # the library's float32, printed with %g
            assert np.float32(value) == np.float32(stated[option]), (keyword, value, stated[option])
        else:
            assert text == stated[option], (keyword, value, stated.get(option))
    # the flags and the values the help words differently
    assert defaults["subpixel"] is True and defaults["exact_sums"] is False
    assert defaults["plane_fill"] is True and defaults["weighting"] == "structure"
    assert defaults["disparities"] == 64 and defaults["polar_bits"] == 12
    assert defaults["vertical_ratio"] == 1.0
    # every keyword is documented with the tool's help text
    for cls, name in ((tristereo.Binocular, "binocular"), (tristereo.Trinocular, "trinocular"),
                      (tristereo.Polarized, "polarized")):
        for keyword in tristereo.defaults(name):
            assert f"    {keyword} (" in cls.__doc__, (name, keyword)
    assert "SGM penalty for a disparity step of 1; integer in [0, 65535]; default 24" in \
        tristereo.Binocular.__doc__
    assert set(tristereo.Binocular(64, 32).settings) == set(tristereo.defaults()) | {"right_view"}
    assert tristereo.Binocular(64, 32, disparities=16).settings["disparities"] == 16


def test_one_matcher_over_frames():
    cones, teddy = pair(CONES), pair(TEDDY)
    matcher = tristereo.Binocular(450, 375, disparities=64)
    first = matcher.compute(*cones)
    second = matcher.compute(*teddy)
    same(second, tristereo.Binocular(450, 375, disparities=64).compute(*teddy))
    out = np.empty((375, 450), np.float32)
    assert matcher.compute(*cones, out=out) is out
    same(out, first)
    tsukuba = pair(TSUKUBA)
    with pytest.raises(ValueError, match="differ from the size the matcher was built for"):
        matcher.compute(*tsukuba)
    same(matcher.compute(*cones), first)  # the matcher still works


def test_strided_and_16_bit_images():
    left, right = pair(CONES)
    expected = tristereo.match(np.ascontiguousarray(left[10:300, 20:400]),
                               np.ascontiguousarray(right[10:300, 20:400]), disparities=48)
    same(tristereo.match(left[10:300, 20:400], right[10:300, 20:400], disparities=48), expected)
    # 12-bit samples: shifted down by 4, as the tool reads a 16-bit PNG
    left16, right16 = left.astype(np.uint16) << 4, right.astype(np.uint16) << 4
    same(tristereo.match(left16, right16, disparities=48), tristereo.match(left, right, disparities=48))


def test_bad_input():
    left, right = pair(CONES)
    matcher = tristereo.Binocular(450, 375, disparities=64)
    cases = [
        ((left.astype(np.float32), right), "must be uint8 or uint16"),
        ((left.astype(np.int16), right), "must be uint8 or uint16"),
        ((np.dstack([left] * 3), right), "2-D array"),
        ((left[:, ::2], right[:, ::2]), "contiguous rows"),
        ((left.T, right.T), "contiguous rows"),
        ((left, right[:, :-1]), "images differ from the size the matcher was built for"),
        ((left, right[:-1]), "images differ from the size the matcher was built for"),
        ((left[:0], right[:0]), "empty"),
    ]
    for args, message in cases:
        with pytest.raises(ValueError, match=message):
            matcher.compute(*args)
    with pytest.raises(ValueError, match="out must be float32"):
        matcher.compute(left, right, out=np.empty((375, 450), np.float64))
    with pytest.raises(ValueError, match=r"out has shape \(375, 449\)"):
        matcher.compute(left, right, out=np.empty((375, 449), np.float32))
    with pytest.raises(TypeError, match="numpy array"):
        matcher.compute(left.tolist(), right)
    with pytest.raises(TypeError, match=r"unexpected keyword 'p3' \(did you mean p1\?\)"):
        tristereo.Binocular(450, 375, p3=10)
    with pytest.raises(TypeError, match="vertical_ratio"):
        tristereo.Binocular(450, 375, vertical_ratio=0.5)
    with pytest.raises(ValueError, match=r"option p1 must be in \[0, 65535\], got -1"):
        tristereo.Binocular(450, 375, p1=-1)
    with pytest.raises(ValueError, match="disparities 500 exceeds the image width 450"):
        tristereo.Binocular(450, 375, disparities=500)
    with pytest.raises(ValueError, match="p2 300 needs exact_sums=True"):
        tristereo.Binocular(450, 375, p2=300)
    with pytest.raises(ValueError, match="census must be 5x5, 7x7 or 9x7"):
        tristereo.Binocular(450, 375, census="3x3")
    with pytest.raises(ValueError, match="multiple of"):
        tristereo.Binocular(450, 375, scales=3, min_disparity=-6)
    with pytest.raises(TypeError, match="True or False"):
        tristereo.Binocular(450, 375, subpixel=0)
    with pytest.raises(ValueError, match="width and height must be positive, got 0x375"):
        tristereo.Binocular(0, 375)
    with pytest.raises(TypeError, match="right_view takes True or False"):
        tristereo.Binocular(450, 375, right_view="yes")
    with pytest.raises(OSError):
        tristereo.read_image(os.path.join(WORK, "no such file.png"))


def test_gil_released_during_compute():
    """Two threads, two matchers: their compute() calls overlap in time."""
    left, right = pair(CONES)
    matchers = [tristereo.Binocular(450, 375, disparities=128, paths=8) for _ in range(2)]
    spans = [[], []]
    start = threading.Barrier(2)

    def work(k):
        start.wait()
        for _ in range(4):
            t0 = time.perf_counter()
            matchers[k].compute(left, right)
            spans[k].append((t0, time.perf_counter()))

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    overlap = sum(max(0.0, min(a1, b1) - max(a0, b0)) for a0, a1 in spans[0] for b0, b1 in spans[1])
    busy = sum(t1 - t0 for t0, t1 in spans[0])
    assert overlap > 0.25 * busy, (overlap, busy)


def test_files_and_colours():
    left, right = pair(CONES)
    disparity = tristereo.match(left, right, disparities=64)
    path = os.path.join(WORK, "written.pfm")
    tristereo.write_pfm(path, disparity)
    same(tristereo.read_pfm(path), disparity)
    rgb = tristereo.colourise(disparity, 0, 63)
    assert rgb.dtype == np.uint8 and rgb.shape == (375, 450, 3)
    invalid = ~np.isfinite(disparity)
    assert np.all(rgb[invalid] == 0) and np.all(rgb[~invalid].max(axis=1) > 0)
