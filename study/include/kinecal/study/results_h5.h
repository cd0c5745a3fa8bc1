// results.h5: the trial table as HDF5 (the C library; pandas, h5py and MATLAB read it directly).
// Layout: group /trials with one 1-D dataset per column of trials.csv, all of the same length,
// in (point, trial) order: point, trial, seed as int64/uint64; status, message as UTF-8 strings;
// each swept key as float64 when all its values are numbers, else as strings (dataset name: the
// key); the numeric and wall-time columns as float64 (NaN where the CSV is empty). Attributes of
// /trials: the given name -> text pairs (kinecal version, scenario text, sweep spec).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "kinecal/study/trial_table.h"

namespace kinecal::study {

/// Writes the rows to `path` (through a temporary name in the same directory, then rename, so a
/// reader never sees a half-written file). Object time stamps are off, so the same rows give the
/// same bytes. Throws std::runtime_error naming the path when HDF5 fails.
void WriteResultsH5(const std::string& path, const std::vector<TrialRow>& rows,
                    const std::vector<std::string>& sweep_keys,
                    const std::map<std::string, std::string>& attributes);

}  // namespace kinecal::study
