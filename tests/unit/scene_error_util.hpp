#pragma once
// What the scene tests need to look at a scene that must fail to load: its problems (each
// "JSON path: message"), and an assertion that one of them contains a text.
#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <vector>

#include "sph/scene/scene_loader.hpp"

namespace sph::test {

/// The problems of the SceneError that load() throws; a test failure if it throws none.
template <class Load>
std::vector<std::string> sceneErrorProblems(Load&& load, std::string_view what) {
  try {
    load();
  } catch (const SceneError& e) {
    return e.problems.empty() ? std::vector<std::string>{e.what()} : e.problems;
  }
  ADD_FAILURE() << "scene was accepted: " << what;
  return {};
}

/// The problems of a scene text that must fail to parse.
inline std::vector<std::string> problemsOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return sceneErrorProblems([&] { parseScene(text, "test", overrides); }, text);
}

/// Success if some problem contains s; otherwise a failure that lists the problems.
inline ::testing::AssertionResult hasProblem(const std::vector<std::string>& v, const std::string& s) {
  for (const auto& x : v)
    if (x.find(s) != std::string::npos) return ::testing::AssertionSuccess();
  auto r = ::testing::AssertionFailure() << "no problem contains \"" << s << "\"; got:";
  for (const auto& x : v) r << "\n  " << x;
  return r;
}

}  // namespace sph::test
