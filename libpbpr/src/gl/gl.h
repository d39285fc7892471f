#pragma once
// The one include of the GL loader. Only files under libpbpr/src include it:
// no GL type or call crosses the public headers.
#include <glad/gl.h>
