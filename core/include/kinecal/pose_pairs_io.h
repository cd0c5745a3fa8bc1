// Reading pose-pair CSV files for `kinecal solve`.
//
// A header row names the columns; they are found by name:
//   x1,y1,z1,qx1,qy1,qz1,qw1  = T_M1_E1 (flange 1 in base 1) [m], unit quaternion (x, y, z, w)
//   x2,y2,z2,qx2,qy2,qz2,qw2  = T_M2_E2 (flange 2 in base 2)
// or, alternatively, 4x4 row-major matrices A_00..A_33 (= T_M1_E1) and B_00..B_33 (= T_M2_E2)
// [m], the form of the datasets in ../shared/datasets.
// Lines starting with '#' and blank lines are skipped; other columns are ignored.
#pragma once

#include <string>
#include <vector>

#include "kinecal/solver.h"

namespace kinecal {

/// Parses CSV text. Throws InputError with file:line and field on a missing column, a short row,
/// a non-number, NaN/inf, or a quaternion whose norm is not 1 (within 1e-3).
std::vector<PosePair> ParsePosePairsCsv(const std::string& text, const std::string& source_name);
std::vector<PosePair> ReadPosePairsCsv(const std::string& path);

/// Writes pairs in the same format (17 significant digits).
std::string FormatPosePairsCsv(const std::vector<PosePair>& pairs);

}  // namespace kinecal
