#include "sph/scene/builtin_scenes.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "sph/math/vec.hpp"

namespace sph {

std::string jsonReal(float v) {
  char b[64];
  const auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}

std::string benchDamBreakSceneJson(int dimension, std::size_t particles) {
  const int D = dimension == 2 ? 2 : 3;
  const double n = std::max<double>(1.0, static_cast<double>(particles));
  // the arithmetic of the peer comparison, in the particle data's float type
  const float dx = static_cast<float>(1.0 / std::round(std::pow(n, 1.0 / D)));
  const float h = 2 * dx;
  const float rho0 = 1000, k = 7 * 50000.0f / rho0;  // B = rho0 k / gamma = 50,000 Pa
  // The peer's fixed dt = 5e-4 s, shortened where the CFL bound 0.4 h / (c0 + sqrt(2 g H))
  // would be exceeded (fine resolutions): a fixed step above it is unstable.
  const float dt = std::min<float>(5e-4f, 0.4f * h / (std::sqrt(k) + std::sqrt(2 * 9.81f * 1.0f)));
  const bool two = D == 2;
  const std::string domain =
      two ? R"({"min": [-2, 0], "max": [2, 3]})" : R"({"min": [-2, 0, -0.75], "max": [2, 3, 0.75]})";
  const std::string block = two ? R"({"shape": "box", "min": [-1.95, 0.05], "max": [-0.95, 1.05]})"
                                : R"({"shape": "box", "min": [-1.95, 0.05, -0.5], "max": [-0.95, 1.05, 0.5]})";
  const std::string gravity = two ? "[0, -9.81]" : "[0, -9.81, 0]";
  return std::string("{\n") + R"(  "name": "bench_dam_break_)" + std::to_string(D) + "d\",\n" +
         "  \"description\": \"sphkit bench: the SPlisHSPlasH comparison dam break at about " +
         std::to_string(particles) + " particles\",\n" + "  \"dimension\": " + std::to_string(D) + ",\n" +
         "  \"domain\": " + domain + ",\n" + "  \"particle_spacing\": " + jsonReal(dx) + ",\n" +
         "  \"gravity\": " + gravity + ",\n" + "  \"fluids\": [" + block + "],\n" +
         "  \"kernel\": {\"type\": \"cubic_spline\", \"support_radius\": " + jsonReal(h) + "},\n" +
         "  \"wcsph\": {\"equation_of_state\": \"tait\", \"stiffness\": " + jsonReal(k) +
         ", \"tait_exponent\": 7, \"density\": \"summation\"},\n" +
         "  \"time\": {\"end\": 1000, \"fixed_dt\": " + jsonReal(dt) + "},\n" +
         "  \"output\": {\"fps\": 0, \"formats\": []}\n}\n";
}

}  // namespace sph
