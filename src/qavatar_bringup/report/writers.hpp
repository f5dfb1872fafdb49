#pragma once

// The three outputs of `qavatar report`: a self-contained HTML page (inline SVG and CSS, no
// script, no external asset), report.csv (one number per row) and report.json.
#include <string>

#include "report/analysis.hpp"

namespace qavatar_bringup::report {

struct ReportContext {
  std::string command;    // the command line, shown on the page
  std::string baselines;  // the --baselines file, or empty
};

std::string render_html(const Analysis& analysis, const ReportContext& context);
// The pages' CSS (report.html, scaling.html).
extern const char* const kPageStyle;
std::string render_csv(const Analysis& analysis);
std::string render_json(const Analysis& analysis, const ReportContext& context);

// Shared wording of the tables: "20000", or "> 50000" for a run that never reached it.
std::string format_time(const ThresholdTime& t);
// "21000 (2/2 reached)", or "> 35000 (1/2 reached)" when the mean is a lower bound.
std::string format_summary(const ThresholdSummary& s);
std::string format_number(double v, int precision = 1);

}  // namespace qavatar_bringup::report
