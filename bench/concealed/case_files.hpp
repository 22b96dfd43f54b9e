// A case's record on disk: case.tsv (read back by run-case) and truth.json (for people and tests).
#pragma once
#include "bench/concealed/concealed.hpp"

namespace lever::concealed {

void write_manifest(const CaseFiles& c);
void write_truth_json(const CaseFiles& c);

}  // namespace lever::concealed
