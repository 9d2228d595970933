"""shadelab: renders, exact references and image metrics as numpy arrays.

The functions are the CLI's commands over the same engine (docs/python.md):
render, Renderer, reference, compare, check, load_scene and read_image.
"""
from ._shadelab import (Renderer, check, compare, load_scene, read_image, reference,
                        render)

__all__ = ["Renderer", "check", "compare", "load_scene", "read_image", "reference", "render"]
