// The scenario's identity as every delam JSON output records it.
#pragma once

#include <nlohmann/json.hpp>

#include "delam/scenario/scenario.hpp"

namespace delam::scenario {

/// {"name", "file", "fnv1a64"}: the scenario's name, the file it was read from and the FNV-1a
/// 64-bit hash of that file's text (16 hex digits), so that outputs name their input exactly.
nlohmann::json identity_json(const Scenario& s);

}  // namespace delam::scenario
