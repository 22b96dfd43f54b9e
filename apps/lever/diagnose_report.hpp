// DIR/report.html of `lever diagnose` (docs/diagnose.md): the verdict and held-out figures, the
// residuals over time and over the operating region, the held-out recordings before and after,
// and every candidate with its gates. Self-contained: inline SVG and CSS, nothing fetched.
#pragma once
#include <string>

#include "diagnose/diagnosis.hpp"

namespace lever::cli {

// The whole HTML document; the caller writes it (atomically).
std::string diagnosis_report_html(const diagnose::Diagnosis& d, const std::string& model_path);

}  // namespace lever::cli
