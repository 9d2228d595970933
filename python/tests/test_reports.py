"""shadelab.reference, compare and check against `shadelab reference`, `compare --json` and
`check --json`, and compare's metrics against numpy's."""
import json

import numpy as np
import pytest

import shadelab
from conftest import DEFAULT_SCENE, SMALL, read_exr, run_cli

SIZE = f"{SMALL[0]}x{SMALL[1]}"


@pytest.mark.parametrize("spp", [1, 4])
def test_reference_is_the_cli_exr_bit_for_bit(out, spp):
    path = out / "ref.exr"
    status, _, err = run_cli("reference", DEFAULT_SCENE, "-o", path, "--size", SIZE, "--spp", spp)
    assert status == 0, err
    image = shadelab.reference(DEFAULT_SCENE, spp=spp, size=SMALL)
    assert np.array_equal(image.view(np.uint32), read_exr(path).view(np.uint32))
    # The module's reader (the engine's) reads what OpenImageIO's bindings read.
    assert np.array_equal(shadelab.read_image(path).view(np.uint32), read_exr(path).view(np.uint32))


def test_reference_rejects_what_the_cli_rejects():
    with pytest.raises(ValueError, match="spp: 3 is not a perfect square"):
        shadelab.reference(DEFAULT_SCENE, spp=3)


def cli_compare(*args):
    status, stdout, err = run_cli("compare", *args, "--json")
    assert status in (0, 3), err
    return json.loads(stdout)


@pytest.mark.parametrize("mask", ["all", "both", "a"])
def test_compare_is_compare_json(out, mask):
    render = shadelab.render(DEFAULT_SCENE, size=SMALL, shading="gouraud", validation=True)
    ref = shadelab.reference(DEFAULT_SCENE, size=SMALL)
    a, b = out / "a.exr", out / "b.exr"
    for path, args in ((a, ["render", DEFAULT_SCENE, "--shading", "gouraud", "--validation"]),
                       (b, ["reference", DEFAULT_SCENE])):
        status, _, err = run_cli(*args, "-o", path, "--size", SIZE)
        assert status == 0, err
    expected = cli_compare(a, b, "--mask", mask)
    assert shadelab.compare(str(a), str(b), mask=mask) == expected
    from_arrays = shadelab.compare(render, ref, mask=mask)
    assert from_arrays == dict(expected, a=None, b=None)
    # The metrics are what they say: numpy over the same pixels.
    if mask == "all":
        d = (render[..., :3].astype(np.float64) - ref[..., :3])
        assert from_arrays["rmse"] == pytest.approx(np.sqrt(np.mean(d * d)), rel=1e-9)
        assert from_arrays["max_abs"] == pytest.approx(np.abs(d).max(axis=2).max(), rel=1e-6)
        covered = (render[..., 3] > 0.5) != (ref[..., 3] > 0.5)
        assert from_arrays["coverage_mismatch"] == int(covered.sum())


def test_compare_gives_an_rgb_array_the_other_coverage(out):
    ref = shadelab.reference(DEFAULT_SCENE, size=SMALL)
    result = shadelab.compare(ref, ref[..., :3] + 0.25, mask="both", max_error=0.3)
    assert result["coverage_from"] == "a" and result["coverage_mismatch"] is None
    assert result["compared"] == int((ref[..., 3] > 0.5).sum())
    assert result["max_abs"] == pytest.approx(0.25, abs=1e-6)
    assert result["within_max_error"] is True
    with pytest.raises(ValueError, match="images differ in size"):
        shadelab.compare(ref, ref[:10])


def test_check_is_check_json():
    status, stdout, err = run_cli("check", DEFAULT_SCENE, "--json", "--validation")
    assert status == 0, err
    expected = json.loads(stdout)["scenes"][0]
    assert shadelab.check(DEFAULT_SCENE, validation=True) == expected
