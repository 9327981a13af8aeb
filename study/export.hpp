// A study's runs as JSON lines (every field, with the trace) or CSV (one flat row per run),
// for analysis outside omnitraj (pandas, R, a spreadsheet). Both carry the time to target
// derived with the study's target gap (study/analysis.hpp).
#pragma once

#include <string>

#include "study/results_db.hpp"

namespace omnitraj::study {

// Every run of `db`, by run index.
std::string export_jsonl(ResultsDb& db);
std::string export_csv(ResultsDb& db);

}  // namespace omnitraj::study
