#pragma once
// The E57 row of the format table: the scans of an E57 file (e57_file.h
// reads the pages, the XML and the compressed vectors) turned into points.
// Each data3D entry becomes one scan of the cloud, placed by its pose;
// spherical coordinates are converted, records marked invalid are left
// out, intensity and colour are mapped through the scan's limits, and
// rowIndex / columnIndex become the scan's grid.

#include <pbpr/point_cloud.h>

#include <cstddef>
#include <string>

#include "io/raw_scan.h"
#include "io/read_context.h"

namespace pbpr::io {

/// Every scan of the file, registered, into one cloud (a scan each,
/// `file.e57#K` for data3D K; a file of one scan is just `file.e57`).
/// Throws pbpr::Error naming the file (and the scan) for a bad one.
bool readE57IntoCloud(const std::string& path, ReadContext& context, PointCloud& cloud,
                      std::size_t& dropped);

/// The file's one scan, registered by its pose, in double (a .conf's
/// scan). A file of several scans is refused: it registers them itself.
bool readE57IntoScan(const std::string& path, ReadContext& context, RawScan& scan);

}  // namespace pbpr::io
