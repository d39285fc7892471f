#pragma once
// What pbpr-batch's man page says beyond its option tables (manual.cpp).

#include "common/help_export.h"

namespace pbpr::cli {

app::Manual batchManual();

}  // namespace pbpr::cli
