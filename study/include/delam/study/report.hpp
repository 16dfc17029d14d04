#pragma once
// `delam report DIR`: DIR/report/index.html, a static self-contained page (its images beside it
// in DIR/report/img, no network) of a study run: per case its height and stress maps, per
// comparison the maps on one colour scale, the difference map, profile overlays and the score
// table with PASS/FAIL, study-level figures where the axes allow, provenance, failures in red.
#include <filesystem>
#include <ostream>

namespace delam::study {

struct ReportOptions {
  std::filesystem::path junit;  ///< also write a JUnit XML file here (one test per comparison)
  bool plots = true;            ///< study-level figures (matplotlib via /usr/bin/python3)
};

struct ReportResult {
  std::filesystem::path index;
  int comparisons = 0, required_not_passed = 0;
};

/// Write DIR/report (replacing an earlier report of the same study directory; nothing else).
ReportResult write_report(const std::filesystem::path& dir, const ReportOptions& o,
                          std::ostream& log);

/// The JUnit XML text of a study manifest: a testsuite named after the study, one testcase per
/// comparison (failure: a required comparison that failed; error: one that could not run;
/// skipped: a comparison that is not required and did not pass, with the reason).
std::string junit_xml(const std::filesystem::path& dir);

}  // namespace delam::study
