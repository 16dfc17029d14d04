#pragma once
// `delam report DIR`: DIR/report/index.html, a static self-contained page (its images beside it
// in DIR/report/img, no network) of a study run: per case its height and stress maps, per
// comparison the maps on one colour scale, the difference map, profile overlays and the score
// table with PASS/FAIL, study-level figures where the axes allow, provenance, failures in red.
#include <filesystem>
#include <ostream>
#include <string_view>
#include <vector>

#include "delam/common/output_path.hpp"

namespace delam::study {

struct ReportOptions {
  std::filesystem::path junit;  ///< also write a JUnit XML file here (one test per comparison)
  bool plots = true;            ///< study-level figures (matplotlib via /usr/bin/python3)
};

struct ReportResult {
  std::filesystem::path index;
  int comparisons = 0, required_not_passed = 0;
};

/// Write DIR/report. An existing DIR/report is replaced only when delam wrote it (its
/// .delam-report marker, nothing but index.html and img/ in it), and only after the new report is
/// complete; anything else there is refused before the work, as is a --junit path that
/// check_junit_path refuses.
ReportResult write_report(const std::filesystem::path& dir, const ReportOptions& o,
                          std::ostream& log);

/// The JUnit XML text of a study manifest: a testsuite named after the study, one testcase per
/// comparison (failure: a required comparison that failed; error: one that could not run;
/// skipped: a comparison that is not required and did not pass, with the reason).
std::string junit_xml(const std::filesystem::path& dir);

/// The --junit path `raw`, checked before any work (normalize_output_path, OutputKind::file): not
/// a directory, its folder exists, not one of `inputs`, and not inside `study_dir` (which need
/// not exist yet): a JUnit file never lands on the manifest, a case file or the study file.
/// Throws delam::Error "--junit = \"RAW\": why".
std::filesystem::path check_junit_path(std::string_view raw, const std::filesystem::path& study_dir,
                                       const std::vector<NamedInput>& inputs = {});

/// Throws delam::Error unless DIR/report is absent or a report delam wrote (see write_report),
/// and no DIR/report.new(.partial) is left over.
void check_report_replaceable(const std::filesystem::path& dir);

}  // namespace delam::study
