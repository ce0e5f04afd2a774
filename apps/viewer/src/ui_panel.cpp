// The ImGui panel and the colour legend.
#include <algorithm>
#include <cstdio>

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include "viewer_app.hpp"

namespace sph::viewer {

namespace {
const char* unitOf(ColorField f) {
  switch (f) {
    case ColorField::Speed:
      return "m/s";
    case ColorField::Density:
      return "kg/m^3";
    case ColorField::Pressure:
      return "Pa";
    case ColorField::Id:
      return "";
  }
  return "";
}

ImU32 toImU32(const glm::vec3& c) {
  return ImGui::ColorConvertFloat4ToU32(ImVec4(c.x, c.y, c.z, 1.0f));
}

void drawLegend(const ViewState& s, float displayWidth, float displayHeight) {
  const float barW = std::clamp(0.3f * displayWidth, 100.0f, 240.0f), barH = 14;
  ImGui::SetNextWindowPos(ImVec2(10, displayHeight - 10), ImGuiCond_Always, ImVec2(0, 1));
  ImGui::SetNextWindowBgAlpha(0.55f);
  ImGui::Begin("legend", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoInputs |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav);
  const char* unit = unitOf(s.colorBy);
  ImGui::Text("%s%s%s%s", colorFieldName(s.colorBy), *unit ? " (" : "", unit, *unit ? ")" : "");
  const ImVec2 p = ImGui::GetCursorScreenPos();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  constexpr int kSegments = 32;
  for (int i = 0; i < kSegments; ++i) {
    const float a = static_cast<float>(i) / kSegments, b = static_cast<float>(i + 1) / kSegments;
    const ImU32 ca = toImU32(colorMap(s.colorMap, a)), cb = toImU32(colorMap(s.colorMap, b));
    dl->AddRectFilledMultiColor(ImVec2(p.x + a * barW, p.y), ImVec2(p.x + b * barW, p.y + barH), ca, cb, cb, ca);
  }
  ImGui::Dummy(ImVec2(barW, barH));
  ImGui::Text("%-10.4g", static_cast<double>(s.rangeLo));
  ImGui::SameLine(barW - ImGui::CalcTextSize("0000000000").x + 8);
  char hi[32];
  std::snprintf(hi, sizeof hi, "%10.4g", static_cast<double>(s.rangeHi));
  ImGui::TextUnformatted(hi);
  ImGui::End();
}
}  // namespace

void ViewerApp::drawUi() {
  // ImGui sizes auto-resizing windows (legend, status) on their first frame and shows them from
  // the second: lay the first frame out once unseen, so even frame 0 of `sphkit render` has them.
  if (!uiWarm_) {
    buildUi();
    uiWarm_ = true;
  }
  buildUi();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

void ViewerApp::buildUi() {
  ImGui_ImplOpenGL3_NewFrame();
  if (window_) ImGui_ImplGlfw_NewFrame();
  ImGuiIO& io = ImGui::GetIO();
  if (fbo_) {  // offscreen: the image is the display
    io.DisplaySize = ImVec2(static_cast<float>(fbWidth_), static_cast<float>(fbHeight_));
    io.DisplayFramebufferScale = ImVec2(1, 1);
    if (!window_) io.DeltaTime = 1.0f / 30.0f;
  }
  ImGui::NewFrame();
  drawLegend(state_, io.DisplaySize.x, io.DisplaySize.y);

  if (!fbo_) {
    // Time and particle count, always visible.
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 10, 10), ImGuiCond_Always, ImVec2(1, 0));
    ImGui::SetNextWindowBgAlpha(0.4f);
    ImGui::Begin("status", nullptr,
                 ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoInputs |
                     ImGuiWindowFlags_NoNav);
    ImGui::Text("t = %.4f s   %zu particles   %.1f fps%s", sim_->time(), sim_->particleCount(), stats_.fps,
                state_.paused ? "   [paused]" : "");
    ImGui::End();
  } else {
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 10, 10), ImGuiCond_Always, ImVec2(1, 0));
    ImGui::SetNextWindowBgAlpha(0.4f);
    ImGui::Begin("status", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize);
    ImGui::Text("t = %.3f s   %zu particles", sim_->time(), sim_->particleCount());
    ImGui::End();
  }

  if (state_.showPanel && !fbo_) {
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(420, 0), ImGuiCond_FirstUseEver);
    ImGui::Begin("sphkit");
    ImGui::PushItemWidth(ImGui::GetWindowWidth() * 0.45f);
    ImGui::Text("%s (%dD)", sim_->name().c_str(), sim_->dimension());
    ImGui::Text("t = %.5f s, step %llu, %zu particles", sim_->time(),
                static_cast<unsigned long long>(sim_->stepCount()), sim_->particleCount());
    ImGui::Text("%.1f fps: sim %.1f ms (%d steps), draw %.1f ms", stats_.fps, 1e3 * stats_.simSeconds,
                stats_.stepsLastFrame, 1e3 * stats_.drawSeconds);
    if (ImGui::Button(state_.paused ? "Resume" : "Pause")) state_.paused = !state_.paused;
    ImGui::SameLine();
    if (ImGui::Button("Step")) {
      state_.paused = true;
      singleStep();
    }
    ImGui::SameLine();
    if (ImGui::Button("Reset")) resetSimulation();
    ImGui::SameLine();
    if (ImGui::Button("View")) resetCamera();
    ImGui::SliderInt("steps/frame", &state_.stepsPerFrame, 1, 50);

    if (ImGui::CollapsingHeader("Solver parameters", ImGuiTreeNodeFlags_DefaultOpen)) {
      // every live parameter the solver's visitor lists, with its unit and doc as tooltip
      for (const ParamRef& p : sim_->liveParams()) {
        const std::string key(p.info.key);
        const std::string label = key + (p.info.unit.empty() ? "" : " (" + std::string(p.info.unit) + ")");
        std::string problem;
        if (p.kind == ParamRef::Kind::Number) {
          float v = static_cast<float>(p.number());
          if (ImGui::InputFloat(label.c_str(), &v, 0, 0, "%.4g", ImGuiInputTextFlags_EnterReturnsTrue))
            problem = sim_->setParam(key, v);
        } else if (p.kind == ParamRef::Kind::Vector) {
          float v[3] = {0, 0, 0};
          for (int c = 0; c < p.components; ++c) v[c] = static_cast<float>(p.number(c));
          const bool changed = p.components == 2 ? ImGui::DragFloat2(label.c_str(), v, 0.05f, -50.0f, 50.0f, "%.2f")
                                                 : ImGui::DragFloat3(label.c_str(), v, 0.05f, -50.0f, 50.0f, "%.2f");
          if (changed)
            for (int c = 0; c < p.components && problem.empty(); ++c)
              if (v[c] != static_cast<float>(p.number(c))) problem = sim_->setParam(key, v[c], c);
        }
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", std::string(p.info.doc).c_str());
        if (!problem.empty()) state_.message = key + ": " + problem;
      }
      for (const auto& d : sim_->diagnostics()) ImGui::Text("%s = %.4g %s", d.key.c_str(), d.value, d.unit.c_str());
    }
    if (ImGui::CollapsingHeader("Colour")) {
      int field = static_cast<int>(state_.colorBy);
      if (ImGui::Combo("field", &field, "speed\0density\0pressure\0id\0"))
        state_.colorBy = static_cast<ColorField>(field);
      int map = static_cast<int>(state_.colorMap);
      if (ImGui::Combo("map", &map, "viridis\0turbo\0coolwarm\0")) state_.colorMap = static_cast<ColorMapKind>(map);
      ImGui::Checkbox("auto range", &state_.autoRange);
      ImGui::Checkbox("solids (B)", &state_.showSolids);
      if (!state_.autoRange) {
        ImGui::InputFloat("min", &state_.rangeLo, 0, 0, "%.4g");
        ImGui::InputFloat("max", &state_.rangeHi, 0, 0, "%.4g");
      }
      int style = static_cast<int>(renderer_->style());
      if (ImGui::Combo("draw as", &style, "sphere mesh (instanced)\0point sprites\0"))
        renderer_->setStyle(static_cast<ParticleStyle>(style));
      int sectors = renderer_->sectors(), stacks = renderer_->stacks();
      bool detail = ImGui::SliderInt("sphere sectors", &sectors, 4, 32);
      detail |= ImGui::SliderInt("sphere stacks", &stacks, 2, 24);
      if (detail) renderer_->setSphereDetail(sectors, stacks);
    }
    if (ImGui::CollapsingHeader("Edit")) {
      ImGui::SliderInt("block size", &state_.addPerSide, 2, 20);
      ImGui::DragFloat("remove radius (m)", &state_.removeRadius, 0.001f, 0.001f, 10.0f, "%.3f");
      ImGui::TextWrapped("Click: add a block of fluid at the cursor. X: remove the particles within the radius.");
    }
    if (ImGui::CollapsingHeader("Stage timings")) {
      const auto& t = sim_->timings();
      const double total = std::max(t.total(), 1e-12);
      for (const auto& e : t.entries()) {
        const double per = e.calls ? 1e3 * e.seconds / static_cast<double>(e.calls) : 0.0;
        ImGui::Text("%-22s %7.3f ms  %5.1f %%", e.name.c_str(), per, 100 * e.seconds / total);
      }
    }
    if (!state_.message.empty()) ImGui::TextWrapped("%s", state_.message.c_str());
    ImGui::TextWrapped(
        "WASD/QE move (Shift: faster), drag look, scroll zoom, click add fluid, X remove, Space pause, "
        "N step, R reset, C colour, F reframe, H panel, B solids, P screenshot");
    ImGui::PopItemWidth();
    ImGui::End();
  }

  ImGui::Render();
}

}  // namespace sph::viewer
