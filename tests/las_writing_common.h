#pragma once
// What the LAS and LAZ writing tests share: the shared LAS files, a quiet
// load, and the comparison of a cloud with what came back from a file.

#include <pbpr/io.h>

#include <string>

namespace pbpr::test::las_writing {

/// PBPR_DATA_DIR/las/NAME, or "" when the shared data is absent.
std::string realLas(const char* name);

/// One file, no sampling interval, warnings as errors.
PointCloud loadQuiet(const std::string& path);

/// The spacing of floats at the cloud's largest origin-relative coordinate.
double floatResolution(const PointCloud& cloud);

/// `back` holds `original`'s points in order: world positions within
/// `tolerance` in each axis; intensities, classes, return numbers and GPS
/// times equal (0, 0, 1 and 0 where the original had none); colours equal
/// (black where the original had none) when `colour` (the format has
/// them), absent otherwise.
void expectSameCloud(const PointCloud& original, const PointCloud& back, double tolerance,
                     bool colour);

}  // namespace pbpr::test::las_writing
