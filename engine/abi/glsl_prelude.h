// The C++ side of the common GLSL/C++ subset that shaders/include/shadelab/*.h are written in:
// GLSL's type names as GLM types, the GLSL built-ins those headers call (by the names GLM gives
// them) and GLSL's two-argument atan. No include guard and no #include: it is included inside
// every namespace that compiles the shared headers (sl::gpu, sl::shading, sl::mapping and their
// double-precision twins), right after `using real = float;` or `using real = double;`, which
// sets the precision of every vector and matrix below. The includer includes <cmath>, <cstdint>
// and <glm/glm.hpp> first.
using uint = std::uint32_t;
using vec2 = glm::vec<2, real>;
using vec3 = glm::vec<3, real>;
using vec4 = glm::vec<4, real>;
using uvec4 = glm::uvec4;
using mat3 = glm::mat<3, 3, real>;
using mat4 = glm::mat<4, 4, real>;
using glm::clamp, glm::dot, glm::floor, glm::inversesqrt, glm::max, glm::min, glm::mix, glm::pow,
    glm::reflect, glm::refract, std::abs, std::sqrt;
inline real atan(real y, real x) { return std::atan2(y, x); } // GLSL's atan(y, x)
