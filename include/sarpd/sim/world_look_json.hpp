#pragma once

// A realistic world's drawn look (world_look.hpp) in a dataset's ground_truth.json
// (docs/datasets.md), so that a replay reports the world.look its images were drawn with.

#include <nlohmann/json.hpp>

#include <sarpd/common/json_fields.hpp>
#include <sarpd/sim/world_look.hpp>

namespace sarpd::sim {

[[nodiscard]] nlohmann::json worldLookJson(const WorldLook& look);
/// Throws sarpd::Error "<file>: <field>: ..." for a missing, non-finite or unknown entry.
[[nodiscard]] WorldLook readWorldLook(const nlohmann::json& j, const json_fields::Place& at);

}  // namespace sarpd::sim
