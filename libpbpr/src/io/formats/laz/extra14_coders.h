#pragma once
// The items that follow point14 in a layered chunk (version 3): rgb14 and
// rgbnir14 (colour, and near infrared as a layer of its own), wavepacket14
// (formats 9 and 10's wave packet descriptor) and byte14 (the extra bytes,
// one layer per byte). Each keeps per context its models and last item; the
// context is the point14 item's itemContext() (the scanner channel at a
// channel switch, else 0: LASzip's rule, which its files follow). A context
// that begins starts from the previous context's last item; which last item
// a point is coded against on a switch depends on the items' version
// (SwitchRule).

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "io/formats/laz/arithmetic_decoder.h"
#include "io/formats/laz/arithmetic_encoder.h"
#include "io/formats/laz/point14_coder.h"

namespace pbpr::io::laz::point14 {

/// Version 3 items code the point after a switch to a context that has
/// begun against the previous context's last item (and that item is what
/// the point then overwrites); version 4 items, LASzip's correction of
/// that, against the new context's. Nothing else differs between the two.
enum class SwitchRule { Version3, Version4 };

struct ColorState;
struct WavepacketState;
struct BytesState;

/// rgb14 (6 bytes: red, green, blue) or rgbnir14 (8: and NIR).
class ColorDecoder {
 public:
  /// `layers[0]` RGB, `layers[1]` NIR (rgbnir14 only). A skipped part is
  /// not read and stays zero in the records.
  ColorDecoder(const std::uint8_t* first, std::uint32_t context, bool nir,
               const std::array<LayerBytes, 2>& layers, bool skipRgb, bool skipNir,
               SwitchRule rule);
  ~ColorDecoder();
  void decode(std::uint8_t* item, std::uint32_t context);

 private:
  std::array<ArithmeticDecoder, 2> layers_;
  bool nir_;
  bool keepRgb_, keepNir_;      ///< written to the records (not skipped)
  bool decodeRgb_, decodeNir_;  ///< read from a layer (not skipped, not empty)
  std::array<std::unique_ptr<ColorState>, 4> contexts_;
  std::uint32_t current_;
  SwitchRule rule_;
};

class ColorEncoder {
 public:
  ColorEncoder(const std::uint8_t* first, std::uint32_t context, bool nir, SwitchRule rule);
  ~ColorEncoder();
  void encode(const std::uint8_t* item, std::uint32_t context);
  void finish();
  void appendSizes(std::vector<std::uint8_t>& out) const;
  void appendBytes(std::vector<std::uint8_t>& out) const;

 private:
  std::array<EncodedLayer, 2> layers_;
  bool nir_;
  std::array<std::unique_ptr<ColorState>, 4> contexts_;
  std::uint32_t current_;
  SwitchRule rule_;
};

/// wavepacket14 (29 bytes: descriptor index, offset, size, return point, x, y, z).
class WavepacketDecoder {
 public:
  WavepacketDecoder(const std::uint8_t* first, std::uint32_t context, LayerBytes layer,
                    SwitchRule rule);
  ~WavepacketDecoder();
  void decode(std::uint8_t* item, std::uint32_t context);

 private:
  ArithmeticDecoder layer_;
  bool decoded_;
  std::array<std::unique_ptr<WavepacketState>, 4> contexts_;
  std::uint32_t current_;
  SwitchRule rule_;
};

class WavepacketEncoder {
 public:
  WavepacketEncoder(const std::uint8_t* first, std::uint32_t context, SwitchRule rule);
  ~WavepacketEncoder();
  void encode(const std::uint8_t* item, std::uint32_t context);
  void finish() { layer_.finish(); }
  void appendSizes(std::vector<std::uint8_t>& out) const { layer_.appendSize(out); }
  void appendBytes(std::vector<std::uint8_t>& out) const { layer_.appendBytes(out); }

 private:
  EncodedLayer layer_;
  std::array<std::unique_ptr<WavepacketState>, 4> contexts_;
  std::uint32_t current_;
  SwitchRule rule_;
};

/// byte14: `count` extra bytes, each byte a layer.
class BytesDecoder {
 public:
  BytesDecoder(const std::uint8_t* first, std::uint32_t context,
               const std::vector<LayerBytes>& layers, SwitchRule rule);
  ~BytesDecoder();
  void decode(std::uint8_t* item, std::uint32_t context);

 private:
  std::vector<ArithmeticDecoder> layers_;
  std::vector<bool> decoded_;
  std::array<std::unique_ptr<BytesState>, 4> contexts_;
  std::uint32_t current_;
  SwitchRule rule_;
};

class BytesEncoder {
 public:
  BytesEncoder(const std::uint8_t* first, std::uint32_t context, std::uint16_t count,
               SwitchRule rule);
  ~BytesEncoder();
  void encode(const std::uint8_t* item, std::uint32_t context);
  void finish();
  void appendSizes(std::vector<std::uint8_t>& out) const;
  void appendBytes(std::vector<std::uint8_t>& out) const;

 private:
  std::vector<std::unique_ptr<EncodedLayer>> layers_;  ///< EncodedLayer does not move
  std::array<std::unique_ptr<BytesState>, 4> contexts_;
  std::uint32_t current_;
  SwitchRule rule_;
};

}  // namespace pbpr::io::laz::point14
