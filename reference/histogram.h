// What a volume's values look like: range, percentiles, a histogram, and the
// transfer function derived from them when the user gives none.
//
// Everything works on the 16-bit datapath values (volume.h), so it is exact
// and the same for every source type; `native()` turns a value back into the
// file's units for printing.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "reference/transfer_function.h"

namespace vrw {

struct Volume;

class ValueHistogram {
 public:
  explicit ValueHistogram(const Volume& v);

  uint16_t min() const { return min_; }
  uint16_t max() const { return max_; }
  uint64_t total() const { return total_; }
  // The smallest value v such that at least fraction q of the voxels are <= v.
  uint16_t percentile(double q) const;
  double fraction_at_or_below(uint16_t v) const;
  // Otsu's threshold: the value that best splits the voxels into two classes
  // (largest between-class variance); voxels above it are "material".
  uint16_t otsu() const;
  // `bins` equal-width bins over [min, max]: counts per bin.
  std::vector<uint64_t> binned(int bins) const;
  // Datapath value -> native units of the volume.
  double native(double datapath) const;

  nlohmann::json to_json(int bins = 16) const;

 private:
  const Volume* vol_;
  std::vector<uint64_t> counts_;  // one per datapath value
  uint16_t min_ = 0, max_ = 0;
  uint64_t total_ = 0;
};

// The default transfer function of a file volume: transparent up to the Otsu
// threshold (the background, scanner noise included), then an opacity ramp and
// a warm colour map over the material's range, from the threshold to the 99.5th
// percentile of the material. A constant volume gets the "ramp" preset.
TransferFunction derive_transfer_function(const ValueHistogram& h);

}  // namespace vrw
