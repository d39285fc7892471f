// e57RandomSpec: scans of random make-up for differential checks of
// readers (the library's in the tests, an independent one by hand).
#include <cmath>
#include <random>

#include "e57_writer.h"

namespace pbpr::test {
namespace {

constexpr double kPi = 3.14159265358979323846;

// std::mt19937_64's numbers are the same everywhere; the distributions of
// <random> are not, so the mapping to ranges is done here.
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : engine_(seed) {}
  double unit() { return static_cast<double>(engine_() >> 11) / 9007199254740992.0; }
  double between(double lo, double hi) { return lo + (hi - lo) * unit(); }
  std::int64_t integer(std::int64_t lo, std::int64_t hi) {  // hi - lo below 2^62
    return lo + static_cast<std::int64_t>(engine_() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  bool chance(double p) { return unit() < p; }

 private:
  std::mt19937_64 engine_;
};

// A coordinate field of a random kind holding values within about `span`
// of `centre`; ScaledInteger and Integer values are whole steps.
E57Field coordinate(Draw& d, const std::string& name, std::size_t n, double centre, double span) {
  const int kind = static_cast<int>(d.integer(0, 3));
  std::vector<double> v(n);
  if (kind <= 1) {
    for (double& x : v) x = centre + d.between(-span, span);
    return kind == 0 ? e57Double(name, v) : e57Single(name, v);
  }
  const double scale = kind == 2 ? std::pow(10.0, -static_cast<double>(d.integer(1, 5))) : 1.0;
  const auto halfSteps = static_cast<std::int64_t>(std::ceil(span / scale));
  const std::int64_t middle = kind == 3 ? std::llround(centre) : 0;
  std::vector<std::int64_t> raw(n);
  for (std::int64_t& r : raw) r = middle + d.integer(-halfSteps, halfSteps);
  if (kind == 3) return e57Integer(name, raw, middle - halfSteps, middle + halfSteps);
  E57Field f = e57Integer(name, raw, -halfSteps, halfSteps);
  f.kind = E57FieldKind::ScaledInteger;
  f.scale = scale;
  f.offset = centre;
  return f;
}

// An attribute field: an Integer of 1 to `maxBits` bits from a random
// minimum (0 unless `anyMinimum`), or (when `floats`) a Float in [0, 1]
// with that minimum and maximum.
E57Field attribute(Draw& d, const std::string& name, std::size_t n, int maxBits = 16,
                   bool anyMinimum = true, bool floats = true) {
  if (floats && d.chance(0.25)) {
    std::vector<double> v(n);
    for (double& x : v) x = d.unit();
    E57Field f = d.chance(0.5) ? e57Single(name, v) : e57Double(name, v);
    f.floatMinimum = 0.0;
    f.floatMaximum = 1.0;
    return f;
  }
  const std::int64_t lo = anyMinimum ? d.integer(-100, 100) : 0;
  const std::int64_t hi = lo + (std::int64_t{1} << d.integer(1, maxBits)) - 1;
  std::vector<std::int64_t> raw(n);
  for (std::int64_t& r : raw) r = d.integer(lo, hi);
  return e57Integer(name, raw, lo, hi);
}

void addCoordinates(Draw& d, E57Scan& s, std::size_t n) {
  const bool spherical = d.chance(0.4);
  if (spherical) {
    std::vector<double> azimuth(n), elevation(n);
    for (double& a : azimuth) a = d.between(-kPi, kPi);
    for (double& e : elevation) e = d.between(-1.2, 1.2);
    s.fields.push_back(coordinate(d, "sphericalRange", n, 30.0, 25.0));
    s.fields.push_back(d.chance(0.5) ? e57Single("sphericalAzimuth", azimuth)
                                     : e57Double("sphericalAzimuth", azimuth));
    s.fields.push_back(e57Double("sphericalElevation", elevation));
  } else {
    for (const char* axis : {"cartesianX", "cartesianY", "cartesianZ"}) {
      s.fields.push_back(coordinate(d, axis, n, d.between(-1000.0, 1000.0), d.between(0.5, 50.0)));
    }
  }
  if (d.chance(0.5)) {
    std::vector<std::int64_t> state(n);
    for (std::int64_t& v : state) v = d.chance(0.8) ? 0 : d.integer(1, 2);
    s.fields.push_back(
        e57Integer(spherical ? "sphericalInvalidState" : "cartesianInvalidState", state, 0, 2));
  }
}

}  // namespace

E57Spec e57RandomSpec(std::uint64_t seed) {
  Draw d(seed);
  E57Spec spec;
  spec.guid = "{pbpr-random-" + std::to_string(seed) + "}";
  const auto scans = static_cast<std::size_t>(d.integer(1, 3));
  for (std::size_t k = 0; k < scans; ++k) {
    E57Scan s;
    s.name = "random " + std::to_string(k);
    const auto n = static_cast<std::size_t>(d.chance(0.1) ? 0 : d.integer(1, 4000));
    addCoordinates(d, s, n);
    if (d.chance(0.6)) s.fields.push_back(attribute(d, "intensity", n));
    if (d.chance(0.6)) {
      for (const char* c : {"colorRed", "colorGreen", "colorBlue"})
        s.fields.push_back(attribute(d, c, n));
    }
    if (d.chance(0.4)) s.fields.push_back(attribute(d, "returnIndex", n, 3, false, false));
    if (d.chance(0.7)) {
      const glm::dvec3 axis(d.between(-1, 1), d.between(-1, 1), d.between(-1, 1) + 2.0);
      s.rotation = glm::angleAxis(d.between(-kPi, kPi), glm::normalize(axis));
      s.translation = glm::dvec3(d.between(-500, 500), d.between(-500, 500), d.between(-50, 50));
    }
    s.recordsPerPacket = d.chance(0.5) ? 0 : static_cast<std::size_t>(d.integer(1, 700));
    s.indexPacket = d.chance(0.7);
    spec.scans.push_back(std::move(s));
  }
  return spec;
}

}  // namespace pbpr::test
