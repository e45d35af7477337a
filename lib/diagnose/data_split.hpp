// The estimation and validation parts of a dataset: the camera frames split at a time, so that the
// validation part is a contiguous stretch of motion the fit never saw. Both parts keep every IMU
// sample (the estimator integrates only those around its frames).
#pragma once

#include "models/dataset.hpp"

namespace vic {

struct DatasetSplit {
  Dataset estimation;
  Dataset validation;
  int64_t split_ns = 0;  // camera stamp: estimation frames before it, validation frames from it on
};

// estimation_fraction in (0, 1): the share of the first camera's frame span (by time) that goes to
// the estimation part. Throws vic::Error(VIC_ERROR_BAD_INPUT) when the dataset has no camera or
// fewer than 20 frames.
DatasetSplit split_dataset(const Dataset& dataset, double estimation_fraction);

}  // namespace vic
