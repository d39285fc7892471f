// Moving a Renderer: its implementation changes hands; what the target held
// is freed by a Renderer's destructor, with its own context current.
#include <pbpr/error.h>
#include <pbpr/renderer.h>

#include <utility>

#include "renderer_impl.h"

namespace pbpr {

void detail::throwMovedFromRenderer() {
  throw Error(
      "this Renderer was moved from and holds nothing: use the Renderer it was moved into, "
      "or move a Renderer into this one");
}

Renderer::Renderer(Renderer&& other) noexcept = default;

Renderer& Renderer::operator=(Renderer&& other) noexcept {
  if (this != &other) {
    const Renderer previous(std::move(*this));
    impl_ = std::move(other.impl_);
  }
  return *this;
}

}  // namespace pbpr
