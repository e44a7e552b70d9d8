#pragma once
// The report of an evaluation: summary.json, frames.csv, report.md and its plots.

#include <string>
#include <vector>

#include "omnipitch/field/field_spec.hpp"
#include "omnipitch/harness/evaluation.hpp"

namespace omnipitch {

/// Writes into `dir` (created): summary.json, frames.csv, report.md, paths.png,
/// center.png, errors.png, visibility.png. Each file is written whole or not at all.
void writeEvalReport(const EvalResult& result, const FieldSpec& field, const std::string& dir);

/// One table comparing scenes, each row linking to its report in `<stem>/report.md`.
std::string comparisonMarkdown(const std::vector<EvalResult>& results);

/// The figures a user reads first, as an aligned text table (one row per scene).
std::string summaryTable(const std::vector<EvalResult>& results);

}  // namespace omnipitch
