#pragma once
// What the tests see of the front door (render.h) beyond its public calls.

namespace pbpr::detail {

/// How many contexts the front door has made in this process: 1 after any
/// number of render() calls, one more after each releaseSharedRenderer()
/// that a later render() follows.
int sharedContextsMade();

}  // namespace pbpr::detail
