// e57ExpectedPoints: what a reader should make of a spec, computed from
// the spec's values (not from the file's bytes).
#include <cmath>

#include "e57_writer.h"

namespace pbpr::test {
namespace {

const E57Field* find(const E57Scan& s, const std::string& name) {
  for (const E57Field& f : s.fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

// The field's own range, as the reader falls back to.
E57Limits rangeOf(const E57Field& f) {
  if (f.kind == E57FieldKind::Integer) {
    return {static_cast<double>(f.minimum), static_cast<double>(f.maximum), true};
  }
  if (f.kind == E57FieldKind::ScaledInteger) {
    return {static_cast<double>(f.minimum) * f.scale + f.offset,
            static_cast<double>(f.maximum) * f.scale + f.offset, false};
  }
  return {f.floatMinimum.value_or(0.0), f.floatMaximum.value_or(1.0), false};
}

double normalised(double v, const E57Limits& l) {
  return l.maximum > l.minimum ? (v - l.minimum) / (l.maximum - l.minimum) : 0.0;
}

bool valid(const E57Field* state, std::size_t i) {
  return state == nullptr || state->value(i) == 0.0;
}

// The record's position in the scan's own frame, when its coordinates are valid.
std::optional<glm::dvec3> localPosition(const E57Scan& s, std::size_t i) {
  const E57Field *x = find(s, "cartesianX"), *y = find(s, "cartesianY"), *z = find(s, "cartesianZ");
  if (x && y && z) {
    if (!valid(find(s, "cartesianInvalidState"), i)) return std::nullopt;
    return glm::dvec3(x->value(i), y->value(i), z->value(i));
  }
  const E57Field *r = find(s, "sphericalRange"), *a = find(s, "sphericalAzimuth"),
                 *e = find(s, "sphericalElevation");
  if (!r || !a || !e || !valid(find(s, "sphericalInvalidState"), i)) return std::nullopt;
  const double range = r->value(i), azimuth = a->value(i), elevation = e->value(i);
  return glm::dvec3(range * std::cos(elevation) * std::cos(azimuth),
                    range * std::cos(elevation) * std::sin(azimuth), range * std::sin(elevation));
}

void attributes(const E57Scan& s, std::size_t i, E57ExpectedPoint& p) {
  const E57Field *red = find(s, "colorRed"), *green = find(s, "colorGreen"),
                 *blue = find(s, "colorBlue");
  if (red && green && blue) {
    const auto channel = [&](const E57Field* f) {
      return normalised(f->value(i), s.colorLimits.value_or(rangeOf(*f)));
    };
    p.colour = glm::dvec3(channel(red), channel(green), channel(blue));
  }
  if (const E57Field* f = find(s, "intensity")) {
    p.intensity = normalised(f->value(i), s.intensityLimits.value_or(rangeOf(*f)));
  }
  const auto integer = [&](const char* name) -> std::optional<std::int64_t> {
    const E57Field* f = find(s, name);
    if (f == nullptr) return std::nullopt;
    return static_cast<std::int64_t>(f->value(i));
  };
  p.returnIndex = integer("returnIndex");
  p.row = integer("rowIndex");
  p.column = integer("columnIndex");
}

}  // namespace

std::vector<E57ExpectedPoint> e57ExpectedPoints(const E57Spec& spec) {
  std::vector<E57ExpectedPoint> points;
  for (std::size_t k = 0; k < spec.scans.size(); ++k) {
    const E57Scan& s = spec.scans[k];
    const glm::dquat rotation = s.rotation.value_or(glm::dquat(1.0, 0.0, 0.0, 0.0));
    const glm::dvec3 translation = s.translation.value_or(glm::dvec3(0.0));
    for (std::size_t i = 0; i < s.recordCount(); ++i) {
      const std::optional<glm::dvec3> local = localPosition(s, i);
      if (!local) continue;
      E57ExpectedPoint p;
      p.scan = k;
      p.record = i;
      p.position = rotation * *local + translation;
      attributes(s, i, p);
      points.push_back(p);
    }
  }
  return points;
}

}  // namespace pbpr::test
