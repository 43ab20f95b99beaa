// `sarpd kinematics {list,fk,ik,ecm}`: forward and inverse kinematics of a PSM, and the
// endoscope arm's (ECM's) forward kinematics, from the command line.

#include <charconv>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/common/json_fields.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/dvrk_json.hpp>
#include <sarpd/kinematics/ecm.hpp>
#include <sarpd/kinematics/ik.hpp>
#include <sarpd/kinematics/psm.hpp>

#include "commands.hpp"

namespace sarpd::apps {

namespace {

namespace kin = sarpd::kinematics;
using nlohmann::json;

// Where the arm and the tool come from: built-in names or dVRK files.
struct PsmSource {
  std::string arm;
  std::string tool;
  std::string arm_file;
  std::string tool_file;
  std::string psm_file;
  bool json = false;
};

void addPsmOptions(CLI::App& sub, PsmSource& s) {
  sub.add_option("--arm", s.arm,
                 "built-in arm: PSM-Classic or PSM-Si (without it and --arm-file: PSM-Classic)");
  sub.add_option("--tool", s.tool, "built-in tool, e.g. LND400006 (default: the arm's usual tool)");
  sub.add_option("--arm-file", s.arm_file, "dVRK arm file (share/kinematic/*.json) instead");
  sub.add_option("--tool-file", s.tool_file, "dVRK tool file (share/tool/*.json) instead");
  sub.add_option("--psm-file", s.psm_file,
                 "older one-file-per-arm dVRK file (arm and tool) instead of both");
  sub.add_flag("--json", s.json, "print one JSON object");
}

kin::Psm loadPsm(const PsmSource& s) {
  if (!s.psm_file.empty()) {
    if (!s.arm.empty() || !s.arm_file.empty() || !s.tool.empty() || !s.tool_file.empty()) {
      throw Error(
          "--psm-file gives both the arm and the tool: drop --arm/--arm-file/--tool/"
          "--tool-file");
    }
    kin::DvrkPsmDefinition d = kin::readDvrkPsmJson(s.psm_file);
    return kin::Psm(std::move(d.arm), std::move(d.tool));
  }
  if (!s.arm.empty() && !s.arm_file.empty()) throw Error("give --arm or --arm-file, not both");
  if (!s.tool.empty() && !s.tool_file.empty()) throw Error("give --tool or --tool-file, not both");
  kin::ArmDefinition arm = s.arm_file.empty()
                               ? kin::builtinArm(s.arm.empty() ? "PSM-Classic" : s.arm)
                               : kin::readDvrkArmJson(s.arm_file);
  kin::ToolDefinition tool;
  if (!s.tool_file.empty()) {
    tool = kin::readDvrkToolJson(s.tool_file);
  } else if (!s.tool.empty()) {
    tool = kin::builtinTool(s.tool);
  } else if (s.arm_file.empty()) {
    tool = kin::builtinTool(kin::defaultToolFor(arm.name));
  } else {
    throw Error("--arm-file needs --tool or --tool-file");
  }
  return kin::Psm(std::move(arm), std::move(tool));
}

// "a,b,c" -> numbers; every value must be finite. `option` names the flag in messages.
std::vector<double> parseNumbers(const std::string& option, const std::string& text,
                                 std::size_t expected) {
  std::vector<double> out;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    std::size_t end = text.find(',', begin);
    if (end == std::string::npos) end = text.size();
    std::string item = text.substr(begin, end - begin);
    const auto first = item.find_first_not_of(" \t");
    const auto last = item.find_last_not_of(" \t");
    item = first == std::string::npos ? "" : item.substr(first, last - first + 1);
    double v = 0.0;
    const char* b = item.data();
    const char* e = item.data() + item.size();
    if (!item.empty() && *b == '+') ++b;
    const auto [ptr, ec] = std::from_chars(b, e, v);
    if (item.empty() || ec != std::errc() || ptr != e) {
      throw Error(
          fmt::format("{}: value {} (\"{}\") is not a number", option, out.size() + 1, item));
    }
    if (!std::isfinite(v)) {
      throw Error(fmt::format("{}: value {} (\"{}\") is not finite", option, out.size() + 1, item));
    }
    out.push_back(v);
    begin = end + 1;
  }
  if (out.size() != expected) {
    throw Error(fmt::format("{}: expected {} comma-separated numbers, got {}", option, expected,
                            out.size()));
  }
  return out;
}

json vectorJson(const kin::Vec3& v) {
  return json::array({v.x(), v.y(), v.z()});
}

// "+ 0.0" turns -0 into 0 so the summary never prints "-0.000000".
std::string vectorText(const kin::Vec3& v) {
  return fmt::format("{:10.6f} {:10.6f} {:10.6f}", v.x() + 0.0, v.y() + 0.0, v.z() + 0.0);
}

std::string jointsText(std::span<const double> q) {
  std::string out;
  for (const double v : q)
    out += fmt::format("{}{:.6f}", out.empty() ? "" : " ", v + 0.0);
  return out;
}

// Names of the joints (and the jaw) outside their limits: FK still runs, but says so.
std::vector<std::string> outsideLimits(const kin::Psm& psm, std::span<const double> q, double jaw) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < 6; ++i) {
    if (q[i] < psm.lowerLimits()[i] || q[i] > psm.upperLimits()[i]) {
      out.emplace_back(kin::psmLinkName(kin::psmLinkAt(i)));
    }
  }
  if (jaw < psm.tool().jaw_min || jaw > psm.tool().jaw_max) out.emplace_back("jaw");
  return out;
}

void printPoseText(const kin::Pose& T) {
  fmt::print("  position (m): {}\n", vectorText(T.translation()));
  for (int r = 0; r < 3; ++r) {
    fmt::print("  {}  {}\n", r == 0 ? "rotation:" : "         ",
               vectorText(T.linear().row(r).transpose()));
  }
}

void runList(bool as_json) {
  if (as_json) {
    json arms = json::array();
    for (const std::string& a : kin::builtinArmNames()) {
      arms.push_back({{"name", a}, {"default_tool", kin::defaultToolFor(a)}});
    }
    json tools = json::array();
    for (const std::string& t : kin::builtinToolNames()) {
      tools.push_back({{"name", t}, {"aliases", kin::builtinToolAliases(t)}});
    }
    std::cout << json{{"arms", arms}, {"tools", tools}, {"ecms", kin::builtinEcmNames()}}.dump(2)
              << "\n";
    return;
  }
  fmt::print("arms:\n");
  for (const std::string& a : kin::builtinArmNames()) {
    fmt::print("  {:<12} (default tool {})\n", a, kin::defaultToolFor(a));
  }
  fmt::print("tools:\n");
  for (const std::string& t : kin::builtinToolNames()) {
    const std::vector<std::string> aliases = kin::builtinToolAliases(t);
    fmt::print("  {:<12} (also {})\n", t, fmt::join(aliases, ", "));
  }
  fmt::print("endoscope arms (kinematics ecm):\n");
  for (const std::string& e : kin::builtinEcmNames())
    fmt::print("  {}\n", e);
}

struct FkArgs {
  PsmSource psm;
  std::string joints;
  double jaw = 0.0;
};

void runFk(const FkArgs& a) {
  const kin::Psm psm = loadPsm(a.psm);
  const std::vector<double> q = parseNumbers("--joints", a.joints, 6);
  if (!std::isfinite(a.jaw)) throw Error(fmt::format("--jaw: {} is not finite", a.jaw));
  const kin::PsmFk fk = psm.fk(q, a.jaw);
  const std::vector<kin::BaseKeypoint> keypoints = kin::keypointsInBase(psm.tool().geometry, fk);
  const std::vector<std::string> outside = outsideLimits(psm, q, a.jaw);
  if (a.psm.json) {
    json links = json::object();
    for (std::size_t i = 0; i < kin::kPsmLinkCount; ++i) {
      links[std::string(kin::psmLinkName(kin::psmLinkAt(i)))] =
          json_fields::fromPose(fk.T_base_link[i]);
    }
    json points = json::object();
    for (const kin::BaseKeypoint& k : keypoints)
      points[k.name] = vectorJson(k.p_base);
    const json out = {
        {"arm", psm.arm().name},
        {"tool", psm.tool().name},
        {"joints", q},
        {"jaw", a.jaw},
        {"outside_limits", outside},
        {"T_base_tip", json_fields::fromPose(fk.T_base_tip())},
        {"links", links},
        {"jaw_tips",
         {{"jaw_1", vectorJson(fk.p_jaw_1_tip_base)}, {"jaw_2", vectorJson(fk.p_jaw_2_tip_base)}}},
        {"keypoints", points}};
    std::cout << out.dump(2) << "\n";
    return;
  }
  fmt::print("{} with {}, joints {}, jaw {:.6f}\n", psm.arm().name, psm.tool().name, jointsText(q),
             a.jaw);
  if (!outside.empty()) fmt::print("note: outside the limits: {}\n", fmt::join(outside, ", "));
  fmt::print("T_base_tip:\n");
  printPoseText(fk.T_base_tip());
  fmt::print("link origins (m):\n");
  for (std::size_t i = 0; i < kin::kPsmLinkCount; ++i) {
    fmt::print("  {:<12} {}\n", kin::psmLinkName(kin::psmLinkAt(i)),
               vectorText(fk.T_base_link[i].translation()));
  }
  fmt::print("jaw tips (m):\n  {:<12} {}\n  {:<12} {}\n", "jaw_1", vectorText(fk.p_jaw_1_tip_base),
             "jaw_2", vectorText(fk.p_jaw_2_tip_base));
}

struct IkArgs {
  PsmSource psm;
  std::string pose;
  std::string seed;
};

void runIk(const IkArgs& a) {
  const kin::Psm psm = loadPsm(a.psm);
  const std::vector<double> p = parseNumbers("--pose", a.pose, 7);
  geometry::Quat quat(p[6], p[3], p[4], p[5]);  // Eigen's order: w, x, y, z
  const double norm = quat.norm();
  if (std::abs(norm - 1.0) > 1e-3) {
    throw Error(
        fmt::format("--pose: the quaternion (qx, qy, qz, qw) = ({}, {}, {}, {}) has norm "
                    "{:.6f}, expected 1",
                    p[3], p[4], p[5], p[6], norm));
  }
  quat.normalize();
  const kin::Pose target = geometry::makePose(quat, kin::Vec3(p[0], p[1], p[2]));
  std::vector<double> seed;
  if (!a.seed.empty()) seed = parseNumbers("--seed", a.seed, 6);
  const kin::IkResult r = kin::ik(psm, target, seed);
  if (a.psm.json) {
    const json out = {{"arm", psm.arm().name},
                      {"tool", psm.tool().name},
                      {"status", std::string(kin::ikStatusName(r.status))},
                      {"joints", r.q},
                      {"position_error_m", r.position_error_m},
                      {"rotation_error_rad", r.rotation_error_rad},
                      {"T_base_tip", json_fields::fromPose(psm.tipPose(r.q))}};
    std::cout << out.dump(2) << "\n";
    return;
  }
  fmt::print("{} with {}\nstatus: {}\njoints: {}\n", psm.arm().name, psm.tool().name,
             kin::ikStatusName(r.status), jointsText(r.q));
  fmt::print("position error: {:.3g} m, rotation error: {:.3g} rad\n", r.position_error_m,
             r.rotation_error_rad);
}

struct EcmArgs {
  std::string ecm = "ECM-Classic";
  bool ecm_given = false;  ///< --ecm was on the command line (it conflicts with --ecm-file)
  std::string ecm_file;
  std::string joints;
  bool json = false;
};

void runEcm(const EcmArgs& a) {
  if (a.ecm_given && !a.ecm_file.empty()) throw Error("give --ecm or --ecm-file, not both");
  const kin::Ecm ecm(a.ecm_file.empty() ? kin::builtinEcm(a.ecm)
                                        : kin::readDvrkEcmJson(a.ecm_file));
  const std::vector<double> q = parseNumbers("--joints", a.joints, 4);
  const kin::ChainFk fk = kin::forwardKinematics(ecm.chain(), q);
  std::vector<std::string> outside;
  for (std::size_t i = 0; i < 4; ++i)
    if (q[i] < ecm.lowerLimits()[i] || q[i] > ecm.upperLimits()[i])
      outside.push_back(ecm.chain().joints[i].name);
  const kin::Pose& T_base_tip = fk.T_base_tip;
  if (a.json) {
    json links = json::object();
    for (std::size_t i = 0; i < 4; ++i)
      links[ecm.chain().joints[i].name] = json_fields::fromPose(fk.T_base_link[i]);
    const json out = {{"ecm", ecm.definition().name},
                      {"joints", q},
                      {"outside_limits", outside},
                      {"tip_distance_m", ecm.tipDistance(q[2])},
                      {"T_base_tip", json_fields::fromPose(T_base_tip)},
                      {"links", links}};
    std::cout << out.dump(2) << "\n";
    return;
  }
  fmt::print("{}, joints {}\n", ecm.definition().name, jointsText(q));
  if (!outside.empty()) fmt::print("note: outside the limits: {}\n", fmt::join(outside, ", "));
  fmt::print("T_base_tip (the endoscope's tip in the RCM frame, {:.6f} m along the shaft):\n",
             ecm.tipDistance(q[2]));
  printPoseText(T_base_tip);
}

}  // namespace

void addKinematicsCommands(CLI::App& app) {
  CLI::App* kinematics = app.add_subcommand(
      "kinematics",
      "PSM forward and inverse kinematics (dVRK arms and tools), the ECM's forward kinematics");
  kinematics->require_subcommand(1);

  CLI::App* list = kinematics->add_subcommand("list", "print the built-in arms and tools");
  auto list_json = std::make_shared<bool>(false);  // CLI11 needs the storage beyond this function
  list->add_flag("--json", *list_json, "print one JSON object");
  list->callback([list_json] { runList(*list_json); });

  CLI::App* fk = kinematics->add_subcommand("fk", "every link frame and the tip for 6 joints");
  auto fk_args = std::make_shared<FkArgs>();
  addPsmOptions(*fk, fk_args->psm);
  fk->add_option("--joints", fk_args->joints, "q1,...,q6 (rad; q3 in m)")->required();
  fk->add_option("--jaw", fk_args->jaw, "jaw opening (rad)")->capture_default_str();
  fk->callback([fk_args] { runFk(*fk_args); });

  CLI::App* ik = kinematics->add_subcommand("ik", "joints for a tip pose (closed form)");
  auto ik_args = std::make_shared<IkArgs>();
  addPsmOptions(*ik, ik_args->psm);
  ik->add_option("--pose", ik_args->pose, "x,y,z,qx,qy,qz,qw: tip position (m) and quaternion")
      ->required();
  ik->add_option("--seed", ik_args->seed, "q1,...,q6: the solution closest to these joints wins")
      ->capture_default_str();
  ik->callback([ik_args] { runIk(*ik_args); });

  CLI::App* ecm =
      kinematics->add_subcommand("ecm", "the endoscope arm's (ECM's) tip pose for 4 joints");
  auto ecm_args = std::make_shared<EcmArgs>();
  CLI::Option* ecm_name =
      ecm->add_option("--ecm", ecm_args->ecm, "built-in ECM")->capture_default_str();
  ecm->add_option("--ecm-file", ecm_args->ecm_file, "dVRK ECM file (share/arm/ECM.json) instead");
  ecm->add_option("--joints", ecm_args->joints, "yaw,pitch,insertion,roll (rad; insertion in m)")
      ->required();
  ecm->add_flag("--json", ecm_args->json, "print one JSON object");
  ecm->callback([ecm_args, ecm_name] {
    ecm_args->ecm_given = ecm_name->count() > 0;
    runEcm(*ecm_args);
  });
}

}  // namespace sarpd::apps
