#pragma once
// One GL context per test process, made from PBPR_BACKEND (or auto), with GL
// error checks on. gl_test_main.cpp prints its GL_RENDERER and GL_VERSION
// when the suite starts.

#include <pbpr/context.h>

namespace pbpr::test {

/// The process's shared context (created on first use; current on return).
Context& glContext();

}  // namespace pbpr::test
