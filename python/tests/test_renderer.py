"""shadelab.Renderer: frames equal to one-off renders, camera and light changes without an upload,
timings, the GIL released while rendering, and the device freed by close."""
import resource
import threading
import time

import numpy as np
import pytest

import shadelab
from conftest import DEFAULT_SCENE, SMALL


def bits(image):
    return image.view(np.uint32)


def test_a_light_sweep_reuses_the_upload_and_equals_one_off_renders():
    positions = [[3, 2.5, 2.5], [-3, 2.5, 2.5], [0, 4, 1]]
    with shadelab.Renderer(DEFAULT_SCENE, size=SMALL, validation=True) as r:
        frames = [r.render(overrides={"lights[2].position": p}) for p in positions]
        moved = r.render(overrides={"camera.position": [0, 3, 6]})
        timings = r.timings
        assert r.validation_messages == 0
    assert timings["scene_uploads"] == 1 and timings["scene_reuses"] == len(positions)
    for p, frame in zip(positions, frames):
        alone = shadelab.render(DEFAULT_SCENE, size=SMALL, validation=True,
                                overrides={"lights[2].position": p})
        assert np.array_equal(bits(frame), bits(alone))
    assert not np.array_equal(frames[0], frames[1])  # the light did move
    alone = shadelab.render(DEFAULT_SCENE, size=SMALL, validation=True,
                            overrides={"camera.position": [0, 3, 6]})
    assert np.array_equal(bits(moved), bits(alone))


def test_geometry_changes_upload_again():
    with shadelab.Renderer(DEFAULT_SCENE, size=SMALL, validation=True) as r:
        r.render()
        coarse = r.render(overrides={"objects[2].mesh.segments": 6})
        assert r.timings["scene_uploads"] == 2
        assert np.array_equal(bits(r.render()), bits(shadelab.render(DEFAULT_SCENE, size=SMALL)))
        assert r.timings["scene_uploads"] == 3
    alone = shadelab.render(DEFAULT_SCENE, size=SMALL, overrides={"objects[2].mesh.segments": 6})
    assert np.array_equal(bits(coarse), bits(alone))


def test_timings_describe_the_last_frame():
    with shadelab.Renderer(DEFAULT_SCENE, size=SMALL, validation=True) as r:
        image = r.render()
        t = r.timings
    assert 0 < t["gpu_ms"] and 0 < t["cpu_ms"] <= t["call_ms"]
    if "fragment_invocations" in t:  # pipeline statistics, where the device has them
        # Without MSAA every covered pixel ran the fragment shader at least once.
        assert t["fragment_invocations"] >= int((image[..., 3] > 0.5).sum())


def test_rendering_releases_the_gil():
    """A Python thread runs while another renders: with the GIL held it could not."""
    with shadelab.Renderer(DEFAULT_SCENE, validation=True) as r:  # full size: a long frame
        r.render()
        spans, ticks = [], []

        def render():
            for _ in range(3):
                start = time.perf_counter()
                r.render()
                spans.append((start, time.perf_counter()))

        worker = threading.Thread(target=render)
        worker.start()
        while worker.is_alive():
            ticks.append(time.perf_counter())
            time.sleep(0.001)
        worker.join()
    inside = [t for t in ticks for a, b in spans if a + 0.005 < t < b - 0.005]
    longest = max(b - a for a, b in spans)
    assert longest > 0.02, "frames too short to tell"
    assert len(inside) >= 3, (len(inside), spans)


def rss_mib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * resource.getpagesize() / 2**20


def test_create_and_destroy_frees_the_device():
    sizes = []
    for i in range(20):
        with shadelab.Renderer(DEFAULT_SCENE, size=(32, 16), validation=True) as r:
            r.render()
        assert r.validation_messages == 0
        with pytest.raises(RuntimeError, match="closed"):
            r.render()
        sizes.append(rss_mib())
    # After the first few (the driver's and the layer's one-time state) memory stays flat: a
    # leaked device would grow it by several MiB per cycle.
    assert sizes[-1] - sizes[4] < 8, sizes
