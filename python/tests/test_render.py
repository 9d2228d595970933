"""shadelab.render and load_scene against the CLI: the same pixels bit for bit (read back by
OpenImageIO, not by the module), the same one-line errors."""
import json

import numpy as np
import pytest

import shadelab
from conftest import DEFAULT_SCENE, SMALL, cli_error, read_exr, run_cli


def cli_render(out, *args):
    path = out / "cli.exr"
    status, _, err = run_cli("render", DEFAULT_SCENE, "-o", path, "--validation", *args)
    assert status == 0, err
    return read_exr(path)


@pytest.mark.parametrize("kwargs, args", [
    (dict(), []),
    (dict(shading="flat"), ["--shading", "flat"]),
    (dict(samples=4, overrides={"lights[1].diffuse": [1, 0, 0], "output.background": [0, 0, 1]}),
     ["--samples", "4", "-D", "lights[1].diffuse=[1,0,0]", "-D", "output.background=[0,0,1]"]),
])
def test_render_is_the_cli_exr_bit_for_bit(out, kwargs, args):
    image = shadelab.render(DEFAULT_SCENE, size=SMALL, validation=True, **kwargs)
    assert image.dtype == np.float32 and image.shape == (SMALL[1], SMALL[0], 4)
    expected = cli_render(out, "--size", f"{SMALL[0]}x{SMALL[1]}", *args)
    assert np.array_equal(image.view(np.uint32), expected.view(np.uint32))
    # Alpha is coverage: the background's corner is uncovered, the middle sphere covered.
    assert image[0, 0, 3] == 0 and image[SMALL[1] // 2, SMALL[0] // 2, 3] == 1


def test_a_dict_scene_renders_as_its_file(out):
    scene = shadelab.load_scene(DEFAULT_SCENE)
    assert [l["name"] for l in scene["lights"]] == ["fill", "sun", "lamp", "spot"]
    from_dict = shadelab.render(scene, size=SMALL, validation=True)
    from_file = shadelab.render(DEFAULT_SCENE, size=SMALL, validation=True)
    assert np.array_equal(from_dict.view(np.uint32), from_file.view(np.uint32))


BAD_SCENES = [
    {"lights": [{"type": "point", "position": [0, 1, 0], "attenuation": [0, 0, 0]}]},
    {"camera": {"fov_y": 40, "positon": [0, 0, 5]}},
    {"objects": [{"mesh": {"type": "sphere", "radius": -1}}]},
]


@pytest.mark.parametrize("scene", BAD_SCENES)
def test_a_bad_scene_raises_the_clis_message(out, scene):
    path = out / "bad.json"
    path.write_text(json.dumps(scene))
    message = cli_error("render", path, "-o", out / "x.exr")
    with pytest.raises(ValueError) as from_file:
        shadelab.render(str(path))
    assert str(from_file.value) == message
    with pytest.raises(ValueError) as from_dict:
        shadelab.render(scene)
    assert str(from_dict.value) == message.replace(str(path), "<dict>", 1)
    with pytest.raises(ValueError) as loaded:
        shadelab.load_scene(path)
    assert str(loaded.value) == message


def test_bad_overrides_and_files_raise_the_clis_message(out):
    message = cli_error("render", DEFAULT_SCENE, "-o", out / "x.exr", "-D", "lights[9].diffuse=[1,0,0]")
    with pytest.raises(ValueError) as e:
        shadelab.render(DEFAULT_SCENE, overrides={"lights[9].diffuse": [1, 0, 0]})
    assert str(e.value) == message
    missing = out / "missing.json"
    message = cli_error("render", missing, "-o", out / "x.exr")
    with pytest.raises(ValueError) as e:
        shadelab.render(missing)
    assert str(e.value) == message
    with pytest.raises(ValueError, match="shading: unknown method 'phon'"):
        shadelab.render(DEFAULT_SCENE, shading="phon")
    with pytest.raises(TypeError):
        shadelab.render(42)
    # The interpreter is still there, and so is the module.
    assert shadelab.render(DEFAULT_SCENE, size=(8, 4), validation=True).shape == (4, 8, 4)
