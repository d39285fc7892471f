// openCopc until the COPC reader (io/formats/laz/copc_*) is part of the
// library: a COPC file is refused, naming it.

#include <pbpr/error.h>

#include "stream/node_source.h"

namespace pbpr::stream {

std::unique_ptr<NodeSource> openCopc(const std::string& path) {
  throw Error(path + ": COPC reading is not part of this build of libpbpr");
}

}  // namespace pbpr::stream
