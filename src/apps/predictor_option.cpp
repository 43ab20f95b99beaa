// --predictor setpoint|dynamic, as `sarpd demo` and `sarpd replay` spell it (commands.hpp).

#include <fmt/format.h>

#include <sarpd/common/error.hpp>

#include "commands.hpp"

namespace sarpd::apps {

CLI::Option* addPredictorOption(CLI::App& command, std::string& predictor) {
  return command
      .add_option("--predictor", predictor,
                  "setpoint (the paper's: where the commands tell the slave to go) or dynamic "
                  "(where the slave will measure its joints, from a model of its response "
                  "learnt on-line; docs/prediction.md)")
      ->check(CLI::IsMember({"setpoint", "dynamic"}))
      ->capture_default_str();
}

teleop::PredictorModel parsePredictorModel(const std::string& name) {
  if (name == "setpoint") return teleop::PredictorModel::kSetpoint;
  if (name == "dynamic") return teleop::PredictorModel::kDynamic;
  throw Error(fmt::format("--predictor: setpoint or dynamic, got '{}'", name));
}

}  // namespace sarpd::apps
