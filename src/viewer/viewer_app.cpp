#include <epoxy/gl.h>
// epoxy's GL declarations first: GLFW then includes no GL header of its own.
#include <GLFW/glfw3.h>
#include <array>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <chrono>
#include <cmath>
#include <deque>
#include <fstream>
#include <imgui.h>
#include <imgui_stdlib.h>
#include <regex>
#include <thread>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/render/gl_context.hpp>
#include <sarpd/study/analysis.hpp>
#include <sarpd/viewer/viewer_app.hpp>

namespace sarpd::viewer {

namespace {

using json = nlohmann::json;

// The keyboard: held keys move the selected arm, pressed keys act once.
struct HeldKey {
  int key;
  HeldAction action;
};
constexpr std::array<HeldKey, 22> kHeldKeys{{
    {GLFW_KEY_A, HeldAction::kLeft},
    {GLFW_KEY_LEFT, HeldAction::kLeft},
    {GLFW_KEY_D, HeldAction::kRight},
    {GLFW_KEY_RIGHT, HeldAction::kRight},
    {GLFW_KEY_W, HeldAction::kUp},
    {GLFW_KEY_UP, HeldAction::kUp},
    {GLFW_KEY_S, HeldAction::kDown},
    {GLFW_KEY_DOWN, HeldAction::kDown},
    {GLFW_KEY_E, HeldAction::kIn},
    {GLFW_KEY_PAGE_UP, HeldAction::kIn},
    {GLFW_KEY_Q, HeldAction::kOut},
    {GLFW_KEY_PAGE_DOWN, HeldAction::kOut},
    {GLFW_KEY_I, HeldAction::kPitchUp},
    {GLFW_KEY_K, HeldAction::kPitchDown},
    {GLFW_KEY_J, HeldAction::kYawLeft},
    {GLFW_KEY_L, HeldAction::kYawRight},
    {GLFW_KEY_U, HeldAction::kRollLeft},
    {GLFW_KEY_O, HeldAction::kRollRight},
    {GLFW_KEY_C, HeldAction::kClutch},
    {GLFW_KEY_LEFT_SHIFT, HeldAction::kClutch},
    {GLFW_KEY_RIGHT_SHIFT, HeldAction::kClutch},
    {GLFW_KEY_LEFT_ALT, HeldAction::kClutch},
}};

constexpr std::array<const char*, static_cast<std::size_t>(HeldAction::kCount)> kHeldNames{
    "left",       "right",    "up",        "down",      "in",         "out",   "pitch_up",
    "pitch_down", "yaw_left", "yaw_right", "roll_left", "roll_right", "clutch"};

constexpr double kMouseMetresPerPixel = 0.0003;  ///< master m per pixel dragged (x0.2 at the tool)
constexpr double kWheelMetresPerNotch = 0.004;
constexpr double kRedrawPeriodS = 1.0 / 60.0;  ///< the panel's redraw without a new frame

/// ImGui's context and backends for one window, shut down in reverse order.
class ImGuiBackend {
 public:
  explicit ImGuiBackend(GLFWwindow* window) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini in the user's folder
    ImGui::StyleColorsDark();
    // install_callbacks: ImGui chains to the callbacks GlContext installed before it.
    if (!ImGui_ImplGlfw_InitForOpenGL(window, true) || !ImGui_ImplOpenGL3_Init("#version 330")) {
      ImGui::DestroyContext();
      throw Error("sarpd view: ImGui could not start on this OpenGL context");
    }
  }
  ~ImGuiBackend() {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  ImGuiBackend(const ImGuiBackend&) = delete;
  ImGuiBackend& operator=(const ImGuiBackend&) = delete;
};

json vec(const Vec3& v) {
  return json::array({v.x(), v.y(), v.z()});
}

/// The panel's state between frames.
struct Panel {
  bool shown = true;
  float delay_s = 1.0F;
  bool prediction = true;
  bool tracking = true;
  float l_thresh_mm = 5.3F;
  float alpha_max = 0.8F;
  float r_per_m = 100.0F;
  int layout = 0;  // 0 side by side, 1 anaglyph, 2 left only
  std::string participant;
  std::string condition;
  bool practice = false;
  std::string message;
  std::deque<std::string> events;  ///< the newest last
};

render::OutputLayout layoutOf(int i) {
  switch (i) {
    case 1:
      return render::OutputLayout::kAnaglyph;
    case 2:
      return render::OutputLayout::kLeftOnly;
    default:
      return render::OutputLayout::kSideBySide;
  }
}

int layoutIndex(render::OutputLayout l) {
  return l == render::OutputLayout::kAnaglyph ? 1 : l == render::OutputLayout::kLeftOnly ? 2 : 0;
}

void applyCondition(Panel& panel, ViewerSession& session) {
  const std::optional<ConditionSettings> c = conditionSettings(panel.condition);
  if (!c) return;
  panel.prediction = c->prediction;
  panel.delay_s = static_cast<float>(c->delay_s);
  session.setPrediction(c->prediction);
  session.setDelay(c->delay_s);
}

void drawPanel(Panel& panel, ViewerSession& session, double fps, TimeNs now) {
  if (!panel.shown) return;
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(340, 0), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowBgAlpha(0.8F);
  ImGui::Begin("sarpd view (F1 hides)");
  ImGui::Text("display %.1f Hz", fps);
  ImGui::RadioButton("side by side", &panel.layout, 0);
  ImGui::SameLine();
  ImGui::RadioButton("anaglyph", &panel.layout, 1);
  ImGui::SameLine();
  ImGui::RadioButton("left", &panel.layout, 2);

  if (ImGui::CollapsingHeader("Teleoperation", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (ImGui::SliderFloat("round trip d (s)", &panel.delay_s, 0.0F, 3.0F, "%.2f"))
      session.setDelay(static_cast<double>(panel.delay_s));
    if (ImGui::Checkbox("prediction (SARPD)", &panel.prediction))
      session.setPrediction(panel.prediction);
    ImGui::SameLine();
    if (ImGui::Checkbox("tracking", &panel.tracking)) session.setTracking(panel.tracking);
    bool opacity_changed = false;
    opacity_changed |= ImGui::SliderFloat("l_thresh (mm)", &panel.l_thresh_mm, 0.0F, 20.0F, "%.1f");
    opacity_changed |= ImGui::SliderFloat("alpha_max", &panel.alpha_max, 0.0F, 1.0F, "%.2f");
    opacity_changed |= ImGui::SliderFloat("r (1/m)", &panel.r_per_m, 1.0F, 1000.0F, "%.0f");
    if (opacity_changed) {
      teleop::OpacityOptions o;
      o.l_thresh_m = 1e-3 * static_cast<double>(panel.l_thresh_mm);
      o.alpha_max = static_cast<double>(panel.alpha_max);
      o.r_per_m = static_cast<double>(panel.r_per_m);
      try {
        session.setOpacity(o);
      } catch (const Error& e) {
        panel.message = e.what();
      }
    }
  }

  if (ImGui::CollapsingHeader("Master", ImGuiTreeNodeFlags_DefaultOpen)) {
    const std::vector<std::string> names = session.armNames();
    VirtualMaster& master = session.master();
    for (std::size_t a = 0; a < names.size(); ++a) {
      if (ImGui::RadioButton(names[a].c_str(), master.selectedArm() == a)) master.selectArm(a);
      ImGui::SameLine();
      ImGui::Text("%s", master.gripClosed(a) ? "(closed)" : "(open)");
      if (a + 1 < names.size()) ImGui::SameLine();
    }
  }
  if (ImGui::CollapsingHeader("Controls")) {
    ImGui::TextWrapped(
        "WASD/arrows move, Q/E depth, IJKL/UO turn, Space grip, Tab arm, C/Shift clutch; "
        "mouse: left-drag move, wheel depth, right-click grip; gamepad: sticks = arms, "
        "D-pad/AY depth, triggers grip, LB clutch.");
  }

  if (ImGui::CollapsingHeader("Trial", ImGuiTreeNodeFlags_DefaultOpen)) {
    TrialRecorder& trials = session.trials();
    const sim::PegTransferTask& task = session.task();
    std::size_t placed = 0;
    for (std::size_t r = 0; r < task.rings().size(); ++r)
      if (task.rings()[r].state == sim::RingState::kOnPeg &&
          task.rings()[r].peg == task.layout().ring_target_peg.at(r))
        ++placed;
    ImGui::Text("rings on their target peg %zu / %zu%s", placed, task.rings().size(),
                task.complete() ? "  (complete)" : "");
    if (!trials.recording()) {
      ImGui::InputText("participant", &panel.participant);
      const std::vector<std::string>& known = study::AnalysisOptions{}.conditions;
      if (ImGui::BeginCombo("condition", panel.condition.c_str())) {
        for (const std::string& c : known)
          if (ImGui::Selectable(c.c_str(), c == panel.condition)) {
            panel.condition = c;
            applyCondition(panel, session);
          }
        ImGui::EndCombo();
      }
      ImGui::Checkbox("practice", &panel.practice);
      if (ImGui::Button("reset board")) session.resetTask();
      ImGui::SameLine();
      if (ImGui::Button("start trial")) {
        try {
          session.resetTask();
          trials.start(now, panel.participant, panel.condition, panel.practice);
          panel.message.clear();
        } catch (const Error& e) {
          panel.message = e.what();
        }
      }
    } else {
      ImGui::Text("%s, %s%s: %.1f s", panel.participant.c_str(), panel.condition.c_str(),
                  panel.practice ? " (practice)" : "", trials.elapsedS(now));
      if (ImGui::Button("stop and save")) {
        try {
          trials.stop(now);
          panel.message = fmt::format("trial saved ({})", trials.csv().string());
        } catch (const Error& e) {
          panel.message = e.what();
        }
      }
      ImGui::SameLine();
      if (ImGui::Button("abort")) trials.abort();
    }
    const study::ErrorCounts& counts = trials.counts();
    for (study::ErrorKind kind : study::kAllErrorKinds) {
      ImGui::PushID(static_cast<int>(study::index(kind)));
      if (ImGui::SmallButton("-")) trials.adjust(kind, -1);
      ImGui::SameLine();
      if (ImGui::SmallButton("+")) trials.adjust(kind, 1);
      ImGui::SameLine();
      ImGui::Text("%2d x %2d  %s", counts[study::index(kind)], study::weight(kind),
                  std::string(study::description(kind)).c_str());
      ImGui::PopID();
    }
    ImGui::Text("weighted error %d, trials saved %zu", study::weightedError(counts),
                trials.recorded().size());
  }
  for (const std::string& e : panel.events)
    ImGui::TextUnformatted(e.c_str());
  if (!panel.message.empty()) ImGui::TextWrapped("%s", panel.message.c_str());
  ImGui::End();
}

}  // namespace

void ViewerAppOptions::validate() const {
  session.validate();
  if (!std::isfinite(window_scale) || window_scale <= 0.0 || window_scale > 8.0)
    throw Error::inOptions("ViewerAppOptions", "window_scale",
                           fmt::format("must be in (0, 8], got {}", window_scale));
  if (!std::isfinite(duration_s) || duration_s < 0.0)
    throw Error::inOptions("ViewerAppOptions", "duration_s",
                           fmt::format("must be finite and >= 0, got {}", duration_s));
  if (layout == render::OutputLayout::kRightOnly)
    throw Error::inOptions("ViewerAppOptions", "layout", "right-only is not offered");
}

std::optional<ConditionSettings> conditionSettings(const std::string& condition) {
  static const std::regex pattern(R"((no-)?sarpd-d([0-9]+(\.[0-9]+)?))");
  std::smatch m;
  if (!std::regex_match(condition, m, pattern)) return std::nullopt;
  return ConditionSettings{.prediction = !m[1].matched, .delay_s = std::stod(m[2].str())};
}

void runViewer(const ViewerAppOptions& options) {
  options.validate();
  std::ofstream log;
  if (!options.log.empty()) {
    log.open(options.log);
    if (!log) throw Error::inFile(options.log.string(), "", "cannot write the log");
  }
  // The window first: the session's GL objects live in its context.
  render::GlContextOptions window_options;
  window_options.kind = render::GlContextKind::kWindow;
  window_options.title = "sarpd view";
  window_options.width = 64;  // resized below, once the rig's size is known
  window_options.height = 64;
  render::GlContext window(window_options);
  auto* glfw = static_cast<GLFWwindow*>(window.nativeWindow());
  ViewerSession session(options.session);
  const int eye_w = session.world().rig.left.width;
  const int eye_h = session.world().rig.left.height;
  const int layout_w = options.layout == render::OutputLayout::kSideBySide ? 2 * eye_w : eye_w;
  glfwSetWindowSize(glfw, static_cast<int>(std::lround(options.window_scale * layout_w)),
                    static_cast<int>(std::lround(options.window_scale * eye_h)));
  ImGuiBackend gui(glfw);

  Panel panel;
  panel.shown = options.panel;
  panel.delay_s = static_cast<float>(options.session.delay_s);
  panel.prediction = options.session.prediction;
  panel.tracking = options.session.tracking;
  panel.l_thresh_mm = static_cast<float>(1e3 * options.session.opacity.l_thresh_m);
  panel.alpha_max = static_cast<float>(options.session.opacity.alpha_max);
  panel.r_per_m = static_cast<float>(options.session.opacity.r_per_m);
  panel.layout = layoutIndex(options.layout);
  panel.participant = options.participant;
  panel.condition = options.condition;
  if (!panel.condition.empty()) applyCondition(panel, session);

  const auto start = std::chrono::steady_clock::now();
  double last_cursor_x = 0.0;
  double last_cursor_y = 0.0;
  glfwGetCursorPos(glfw, &last_cursor_x, &last_cursor_y);
  double fps = 0.0;
  auto last_display = start;
  auto last_draw = start - std::chrono::seconds(1);
  std::bitset<static_cast<std::size_t>(HeldAction::kCount)> last_held;
  const auto framebufferSize = [&] {
    int w = 0;
    int h = 0;
    glfwGetFramebufferSize(glfw, &w, &h);
    return cv::Size(w, h);
  };
  // The displayed frame as the layout wants it, the panel over it.
  const auto draw = [&](TimeNs t) {
    const cv::Size size = framebufferSize();
    session.console().renderer().present(layoutOf(panel.layout), 0, size.width, size.height, true);
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    drawPanel(panel, session, fps, t);
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  };
  TimeNs last_t = 0;
  while (!window.shouldClose()) {
    window.pollEvents();
    const auto wall = std::chrono::steady_clock::now();
    const TimeNs t = std::chrono::duration_cast<std::chrono::nanoseconds>(wall - start).count();
    if (options.duration_s > 0.0 && teleop::nsToSeconds(t) >= options.duration_s) break;
    last_t = t;
    const ImGuiIO& io = ImGui::GetIO();

    DeviceInput input;
    for (int key : window.takeKeyPresses()) {
      if (io.WantCaptureKeyboard) continue;
      if (key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(glfw, GLFW_TRUE);
      if (key == GLFW_KEY_F1) panel.shown = !panel.shown;
      if (key == GLFW_KEY_SPACE) input.pressed.push_back(PressAction::kToggleGrip);
      if (key == GLFW_KEY_TAB) input.pressed.push_back(PressAction::kNextArm);
      if (key == GLFW_KEY_1) input.pressed.push_back(PressAction::kSelectArm1);
      if (key == GLFW_KEY_2) input.pressed.push_back(PressAction::kSelectArm2);
    }
    if (!io.WantCaptureKeyboard)
      for (const HeldKey& k : kHeldKeys)
        if (glfwGetKey(glfw, k.key) == GLFW_PRESS) input.hold(k.action);
    double cx = 0.0;
    double cy = 0.0;
    glfwGetCursorPos(glfw, &cx, &cy);
    if (!io.WantCaptureMouse) {
      if (glfwGetMouseButton(glfw, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS)
        input.mouse_drag_m +=
            kMouseMetresPerPixel * Vec3(cx - last_cursor_x, cy - last_cursor_y, 0.0);
      input.mouse_drag_m.z() -= kWheelMetresPerNotch * static_cast<double>(io.MouseWheel);
      if (ImGui::IsMouseClicked(ImGuiMouseButton_Right))
        input.pressed.push_back(PressAction::kToggleGrip);
    }
    last_cursor_x = cx;
    last_cursor_y = cy;
    for (int j = GLFW_JOYSTICK_1; j <= GLFW_JOYSTICK_LAST; ++j) {
      GLFWgamepadstate state;
      if (glfwJoystickIsGamepad(j) == GLFW_TRUE && glfwGetGamepadState(j, &state) == GLFW_TRUE) {
        GamepadInput g;
        for (std::size_t i = 0; i < g.axes.size(); ++i)
          g.axes[i] = state.axes[i];
        for (std::size_t i = 0; i < g.buttons.size(); ++i)
          g.buttons[i] = state.buttons[i] == GLFW_PRESS;
        input.gamepads.push_back(g);
        break;
      }
    }

    const ViewerStep step = session.step(t, input);
    if (log.is_open() && input.held != last_held) {
      json keys = json::array();
      for (std::size_t i = 0; i < kHeldNames.size(); ++i)
        if (input.held.test(i)) keys.push_back(kHeldNames[i]);
      log << json{{"t", teleop::nsToSeconds(t)}, {"held", keys}}.dump() << '\n';
    }
    last_held = input.held;
    for (const sim::TaskEvent& e : step.events) {
      const std::string text =
          fmt::format("{:.1f} s  {}", teleop::nsToSeconds(t), study::description(e.kind));
      panel.events.push_back(text);
      if (panel.events.size() > 4) panel.events.pop_front();
      if (log.is_open())
        log << json{{"t", teleop::nsToSeconds(t)}, {"event", study::name(e.kind)}}.dump() << '\n';
    }
    if (step.trial_finished)
      panel.message =
          fmt::format("task complete in {:.1f} s: trial saved", step.trial_finished->completion_s);
    if (step.displayed) {
      const double dt = std::chrono::duration<double>(wall - last_display).count();
      if (dt > 0.0) fps = fps == 0.0 ? 1.0 / dt : 0.9 * fps + 0.1 / dt;
      last_display = wall;
      if (log.is_open()) {
        json shown = json::array();
        json predicted = json::array();
        for (std::size_t a = 0; a < step.p_tip_base_shown.size(); ++a) {
          shown.push_back(vec(step.p_tip_base_shown[a]));
          predicted.push_back(vec(step.p_tip_base_predicted[a]));
        }
        log << json{{"t", teleop::nsToSeconds(t)},
                    {"frame", step.frame},
                    {"shown", shown},
                    {"predicted", predicted},
                    {"delay_s", session.delayS()},
                    {"selected", session.master().selectedArm()}}
                   .dump()
            << '\n';
        log.flush();
      }
    }
    if (!step.displayed &&
        std::chrono::duration<double>(wall - last_draw).count() < kRedrawPeriodS) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    last_draw = wall;
    draw(t);
    window.swapBuffers();
  }
  if (!options.screenshot.empty()) {
    // The back buffer after one more drawing: what the next swap would have shown.
    draw(last_t);
    const cv::Size size = framebufferSize();
    cv::Mat bottom_up(size, CV_8UC3);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, 0, size.width, size.height, GL_BGR, GL_UNSIGNED_BYTE, bottom_up.data);
    cv::Mat shot;
    cv::flip(bottom_up, shot, 0);
    if (!cv::imwrite(options.screenshot.string(), shot))
      throw Error::inFile(options.screenshot.string(), "", "cannot write the screenshot");
  }
  session.trials().abort();  // a trial not stopped is not a result
}

}  // namespace sarpd::viewer
