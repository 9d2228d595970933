#version 450
layout(location = 0) in vec3 vColor;
layout(location = 0) out vec4 outColor;

// Every vertex colour is ≥ 0, but rasteriser interpolation may undershoot 0 slightly where the
// colours of a triangle differ by orders of magnitude (found by tests/test_hard_cases.cpp's random
// scenes on lavapipe: −1e-4 of the triangle's range); the model is never negative.
void main() { outColor = vec4(max(vColor, vec3(0.0)), 1.0); }
