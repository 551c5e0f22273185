// The analysis as files: one tidy CSV with a column per quantity (SI units,
// named with frame and unit) and a JSON summary of the walk.
#pragma once

#include <string>
#include <vector>

#include <bipedgen/runtime/analysis.h>

namespace bipedgen::runtime {

// Column names: <frame>_<quantity>_<component>_<unit>, e.g. R_ZMP5_y_m, O_R_x_m,
// reaction_L_z_N; frame-free quantities carry only their unit.
std::string AnalysisCsv(const GaitPlan& plan, const Workspace& ws);

// The same columns as numbers: their names in order, and the samples into out
// (ws.samples.size() rows of AnalysisColumnNames().size(), row-major).
std::vector<std::string> AnalysisColumnNames();
void AnalysisTable(const Workspace& ws, double* out);

struct SummaryInputs {
  const GaitPlan& plan;
  const Workspace& ws;
  const SwayParameters& sway;
  ZmpForm form;
};
// JSON text: time scale, phases and steps, step lengths, foot clearance, body
// height range, max joint speeds, ZMP margins (min and where), peak forces,
// max friction coefficient, kernel status counts.
std::string AnalysisSummaryJson(const SummaryInputs& in);

}  // namespace bipedgen::runtime
