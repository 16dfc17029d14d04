#include "delam/compare/metric_table.hpp"

#include <fmt/format.h>

namespace delam::compare {

std::vector<std::string> case_table_keys() {
  std::vector<std::string> keys;
  for (const MetricInfo& m : kMetrics)
    if (!m.case_table_key.empty()) keys.emplace_back(m.case_table_key);
  return keys;
}

std::string tolerance_table_markdown() {
  std::string s = "| key | unit | default | check | score |\n|---|---|---:|---|---|\n";
  for (const MetricInfo& m : kMetrics)
    s += fmt::format("| {} | {} | {} | {} | {} |\n", m.key, m.unit, m.default_tolerance,
                     m.kind == ScoreKind::min ? ">=" : "<=", m.definition);
  return s;
}

}  // namespace delam::compare
