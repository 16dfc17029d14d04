#include "delam/scenario/identity.hpp"

#include <fmt/format.h>

namespace delam::scenario {

nlohmann::json identity_json(const Scenario& s) {
  return {{"name", s.name},
          {"file", s.source.string()},
          {"fnv1a64", fmt::format("{:016x}", s.source_hash)}};
}

}  // namespace delam::scenario
