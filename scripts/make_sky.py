#!/usr/bin/env python3
"""Bakes an analytic daylight sky with a sun disc into an equirectangular EXR for shadelab.

The sky is the luminance and chromaticity model of A. J. Preetham, P. Shirley and B. Smits,
"A Practical Analytic Model for Daylight", SIGGRAPH 1999: the Perez et al. (1993) distribution

    F(theta, gamma) = (1 + A exp(B / cos theta)) (1 + C exp(D gamma) + E cos^2 gamma)

(theta the angle from the zenith, gamma the angle from the sun) scaled so that the zenith takes the
paper's zenith value, Y(theta, gamma) = Y_z F(theta, gamma) / F(0, theta_s), with the coefficients
A..E of Y, x and y linear in the turbidity T (the paper's appendix A.2) and the zenith luminance
and chromaticity of its equations in A.2. The xyY colour is converted to linear Rec. 709 / sRGB
RGB (IEC 61966-2-1 matrix). The file stores luminance relative to the zenith (Y = 1 straight up):
a scene's environment `intensity` sets how bright that is.

Below the horizon the model is undefined (1/cos theta); the lower hemisphere is a flat ground of
`--ground` (an RGB albedo) times the horizon's mean radiance, blended into the sky over the first
`GROUND_BLEND_DEG` below the horizon so that mirrors show no hard seam.

The sun is a disc of `--sun-radius` degrees (the real sun is 0.27 degrees; the default is larger so
that a 1024-wide map, 0.35 degrees per texel, draws it as a disc and not a single texel), of
constant radiance `--sun-radiance` times the zenith's, in the colour of the sky at the sun, with a
smoothstep edge one texel wide so that bilinear filtering does not alias it.

Layout (docs/scene-format.md, environment "image"): u = 0.5 + atan2(d.x, -d.z) / 2 pi (the centre
column looks down -z), v = theta / pi (the top row is straight up), y up. The sun's direction is
given as an elevation above the horizon and an azimuth in degrees, 0 towards -z, 90 towards +x.

Writes the image as a temporary PFM and converts it with oiiotool (openimageio-tools) to a
half-float EXR with ZIP compression, with the parameters as string attributes.

Needs python3-numpy and oiiotool. Run from the repository root:
    python3 scripts/make_sky.py data/scenes/showcase/sky.exr
The shipped file was made with the defaults; tests/test_showcase_sky.cpp checks it against the
closed form, and the CTest ShowcaseSky.ScriptRemakesTheShippedFile that this script still makes
it (run where CMake's Python has numpy).
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

GROUND_BLEND_DEG = 3.0
# Below this cos(theta) the Perez term exp(B / cos theta) is evaluated at this value: the horizon
# row itself (theta = 90 degrees) would divide by zero.
MIN_COS_THETA = 0.01

# Preetham et al. 1999, appendix A.2: Perez coefficients (A, B, C, D, E) = slope * T + intercept.
PEREZ_Y = [(0.1787, -1.4630), (-0.3554, 0.4275), (-0.0227, 5.3251), (0.1206, -2.5771),
           (-0.0670, 0.3703)]
PEREZ_X = [(-0.0193, -0.2592), (-0.0665, 0.0008), (-0.0004, 0.2125), (-0.0641, -0.8989),
           (-0.0033, 0.0452)]
PEREZ_YC = [(-0.0167, -0.2608), (-0.0950, 0.0092), (-0.0079, 0.2102), (-0.0441, -1.6537),
            (-0.0109, 0.0529)]
# Zenith chromaticity: [T^2, T, 1] rows times [theta_s^3, theta_s^2, theta_s, 1].
ZENITH_X = [[0.00166, -0.00375, 0.00209, 0.0], [-0.02903, 0.06377, -0.03202, 0.00394],
            [0.11693, -0.21196, 0.06052, 0.25886]]
ZENITH_YC = [[0.00275, -0.00610, 0.00317, 0.0], [-0.04214, 0.08970, -0.04153, 0.00516],
             [0.15346, -0.26756, 0.06670, 0.26688]]
# CIE XYZ to linear sRGB (IEC 61966-2-1).
XYZ_TO_RGB = np.array([[3.2406, -1.5372, -0.4986], [-0.9689, 1.8758, 0.0415],
                       [0.0557, -0.2040, 1.0570]])


def perez_coefficients(table, turbidity):
    return [slope * turbidity + intercept for slope, intercept in table]


def perez(coeffs, cos_theta, gamma):
    a, b, c, d, e = coeffs
    return (1 + a * np.exp(b / cos_theta)) * (1 + c * np.exp(d * gamma) + e * np.cos(gamma) ** 2)


def zenith_chromaticity(table, turbidity, theta_s):
    t = np.array([turbidity ** 2, turbidity, 1.0])
    s = np.array([theta_s ** 3, theta_s ** 2, theta_s, 1.0])
    return float(t @ np.array(table) @ s)


def sun_direction(elevation_deg, azimuth_deg):
    el, az = math.radians(elevation_deg), math.radians(azimuth_deg)
    return np.array([math.cos(el) * math.sin(az), math.sin(el), -math.cos(el) * math.cos(az)])


def texel_directions(width, height):
    """Unit world directions through the texel centres, shape (height, width, 3)."""
    u = (np.arange(width) + 0.5) / width
    v = (np.arange(height) + 0.5) / height
    phi = (u - 0.5) * 2 * math.pi  # atan2(d.x, -d.z)
    theta = v * math.pi
    phi, theta = np.meshgrid(phi, theta)
    return np.stack([np.sin(theta) * np.sin(phi), np.cos(theta), -np.sin(theta) * np.cos(phi)], -1)


def sky_xyY(dirs, sun, turbidity):
    """Preetham's sky in directions `dirs` (cos theta clamped at the horizon): Y relative to the
    zenith, and the chromaticity x, y."""
    theta_s = math.acos(sun[1])
    cos_theta = np.maximum(dirs[..., 1], MIN_COS_THETA)
    gamma = np.arccos(np.clip(dirs @ sun, -1.0, 1.0))
    out = []
    for table, zenith in ((PEREZ_Y, 1.0),
                          (PEREZ_X, zenith_chromaticity(ZENITH_X, turbidity, theta_s)),
                          (PEREZ_YC, zenith_chromaticity(ZENITH_YC, turbidity, theta_s))):
        coeffs = perez_coefficients(table, turbidity)
        out.append(zenith * perez(coeffs, cos_theta, gamma) / perez(coeffs, 1.0, theta_s))
    return out


def xyY_to_rgb(x, y, Y):
    X = x / y * Y
    Z = (1 - x - y) / y * Y
    return np.maximum(np.stack([X, Y, Z], -1) @ XYZ_TO_RGB.T, 0.0)


def bake(width, height, elevation, azimuth, turbidity, sun_radius, sun_radiance, ground_albedo):
    """The sky as float32 RGB (height, width, 3), and the unit direction towards the sun."""
    dirs = texel_directions(width, height)
    sun = sun_direction(elevation, azimuth)
    Y, x, y = sky_xyY(dirs, sun, turbidity)
    rgb = xyY_to_rgb(x, y, Y)

    # Ground: the horizon's mean radiance times an albedo, blended in below the horizon.
    horizon_row = height // 2
    ground = np.array(ground_albedo) * rgb[horizon_row].mean(axis=0)
    below = np.clip(-dirs[..., 1] / math.sin(math.radians(GROUND_BLEND_DEG)), 0.0, 1.0)
    blend = (below * below * (3 - 2 * below))[..., None]
    rgb = rgb * (1 - blend) + ground * blend

    # Sun disc in the sky's own colour at the sun, brightened.
    sun_Y, sun_x, sun_y = sky_xyY(sun[None, :], sun, turbidity)
    sun_rgb = xyY_to_rgb(sun_x, sun_y, np.full_like(sun_Y, sun_radiance))[0]
    angle = np.degrees(np.arccos(np.clip(dirs @ sun, -1.0, 1.0)))
    edge = 180.0 / height  # one texel
    t = np.clip((sun_radius + edge / 2 - angle) / edge, 0.0, 1.0)
    disc = (t * t * (3 - 2 * t))[..., None]
    return (rgb * (1 - disc) + sun_rgb * disc).astype(np.float32), sun


def write_exr(path, rgb, attributes):
    height, width, _ = rgb.shape
    with tempfile.TemporaryDirectory() as tmp:
        pfm = os.path.join(tmp, "sky.pfm")
        with open(pfm, "wb") as f:
            # PFM: little-endian (negative scale), rows stored bottom to top.
            f.write(b"PF\n%d %d\n-1.0\n" % (width, height))
            f.write(np.ascontiguousarray(rgb[::-1], dtype="<f4").tobytes())
        # No Software attribute (it would name the temporary file): the same arguments make the
        # same pixels and attributes; only the DateTime oiiotool stamps on every output differs.
        cmd = ["oiiotool", "--nosoftwareattrib", pfm, "-d", "half", "--compression", "zip"]
        for key, value in attributes.items():
            cmd += ["--sattrib", key, value]
        tmp_out = path + ".tmp.exr"
        subprocess.run(cmd + ["-o", tmp_out], check=True)
        os.replace(tmp_out, path)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("output", help="the EXR file to write")
    p.add_argument("--size", default="1024x512", help="WxH, W = 2H (default 1024x512)")
    p.add_argument("--elevation", type=float, default=32.0, help="sun above the horizon, degrees")
    p.add_argument("--azimuth", type=float, default=-145.0,
                   help="sun azimuth, degrees: 0 towards -z, 90 towards +x (default -145)")
    p.add_argument("--turbidity", type=float, default=3.0, help="Preetham's T, in [2, 10]")
    p.add_argument("--sun-radius", type=float, default=1.2, help="disc radius, degrees")
    p.add_argument("--sun-radiance", type=float, default=40.0,
                   help="disc luminance, times the zenith's")
    p.add_argument("--ground", default="0.3,0.28,0.25", help="ground albedo R,G,B")
    a = p.parse_args()
    width, height = (int(s) for s in a.size.lower().split("x"))
    if width != 2 * height or height < 8:
        sys.exit(f"make_sky.py: --size {a.size}: must be 2H x H with H >= 8")
    if not 2.0 <= a.turbidity <= 10.0:
        sys.exit(f"make_sky.py: --turbidity {a.turbidity}: the model holds for T in [2, 10]")
    if not 0.0 < a.elevation < 90.0:
        sys.exit(f"make_sky.py: --elevation {a.elevation}: must be in (0, 90)")
    ground = [float(c) for c in a.ground.split(",")]
    if len(ground) != 3 or min(ground) < 0:
        sys.exit(f"make_sky.py: --ground {a.ground}: must be three numbers >= 0, R,G,B")
    rgb, sun = bake(width, height, a.elevation, a.azimuth, a.turbidity, a.sun_radius,
                    a.sun_radiance, ground)
    attributes = {
        "shadelab:sky": "Preetham 1999, turbidity %g, zenith luminance 1" % a.turbidity,
        "shadelab:sun_direction": "%.6f %.6f %.6f" % tuple(sun),
        "shadelab:command": "scripts/make_sky.py " + " ".join(sys.argv[2:]) if len(sys.argv) > 2
        else "scripts/make_sky.py (defaults)",
    }
    write_exr(a.output, rgb, attributes)
    print(f"{a.output}: {width}x{height}, sun at {sun.round(4).tolist()}, "
          f"max {rgb.max():.3g}, zenith {rgb[0].mean(axis=0).round(3).tolist()}")


if __name__ == "__main__":
    main()
