#include "reference/histogram.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "reference/volume.h"

namespace vrw {

ValueHistogram::ValueHistogram(const Volume& v) : vol_(&v), counts_(65536, 0) {
  for (uint16_t d : v.data) ++counts_[d];
  total_ = v.data.size();
  if (total_ == 0) return;
  min_ = 65535;
  for (int i = 0; i < 65536; ++i)
    if (counts_[size_t(i)]) {
      min_ = uint16_t(i);
      break;
    }
  for (int i = 65535; i >= 0; --i)
    if (counts_[size_t(i)]) {
      max_ = uint16_t(i);
      break;
    }
}

uint16_t ValueHistogram::percentile(double q) const {
  const double need = std::clamp(q, 0.0, 1.0) * double(total_);
  uint64_t seen = 0;
  for (int i = min_; i <= max_; ++i) {
    seen += counts_[size_t(i)];
    if (double(seen) >= need && seen > 0) return uint16_t(i);
  }
  return max_;
}

uint16_t ValueHistogram::otsu() const {
  // Between-class variance w0 w1 (mu0 - mu1)^2 for the split "<= t | > t",
  // maximised over t; sums in double are exact enough for 2^32 voxels.
  double sum_all = 0;
  for (int i = min_; i <= max_; ++i) sum_all += double(i) * double(counts_[size_t(i)]);
  double w0 = 0, sum0 = 0, best = -1;
  uint16_t best_t = min_;
  for (int t = min_; t < max_; ++t) {
    w0 += double(counts_[size_t(t)]);
    sum0 += double(t) * double(counts_[size_t(t)]);
    const double w1 = double(total_) - w0;
    if (w0 == 0 || w1 == 0) continue;
    const double d = sum0 / w0 - (sum_all - sum0) / w1;
    const double var = w0 * w1 * d * d;
    if (var > best) best = var, best_t = uint16_t(t);
  }
  return best_t;
}

std::vector<uint64_t> ValueHistogram::binned(int bins) const {
  std::vector<uint64_t> out(size_t(std::max(bins, 1)), 0);
  const double span = double(max_) - double(min_) + 1;
  for (int i = min_; i <= max_; ++i) {
    const size_t b = std::min(out.size() - 1, size_t(double(i - min_) / span * double(out.size())));
    out[b] += counts_[size_t(i)];
  }
  return out;
}

double ValueHistogram::fraction_at_or_below(uint16_t v) const {
  uint64_t n = 0;
  for (int i = min_; i <= std::min<int>(v, max_); ++i) n += counts_[size_t(i)];
  return total_ ? double(n) / double(total_) : 0.0;
}

double ValueHistogram::native(double datapath) const {
  return vol_->window_lo + datapath / 65535.0 * (vol_->window_hi - vol_->window_lo);
}

nlohmann::json ValueHistogram::to_json(int bins) const {
  nlohmann::json pct = nlohmann::json::object();
  for (int p : {1, 5, 25, 50, 75, 95, 99}) pct[std::to_string(p)] = native(percentile(p / 100.0));
  const auto counts = binned(bins);
  nlohmann::json edges = nlohmann::json::array();
  const double span = double(max_) - double(min_) + 1;
  for (size_t b = 0; b <= counts.size(); ++b) edges.push_back(native(min_ + span * double(b) / double(counts.size())));
  return {{"min", native(min_)},  {"max", native(max_)}, {"datapath_min", min_},
          {"datapath_max", max_}, {"percentiles", pct},  {"otsu_threshold", native(otsu())},
          {"bin_edges", edges},   {"bin_counts", counts}};
}

TransferFunction derive_transfer_function(const ValueHistogram& h) {
  const double t = h.otsu() / 65535.0;
  // The material's top: a high percentile of the voxels above the threshold,
  // so a few hot voxels (metal, reconstruction spikes) do not stretch the ramp.
  const double below = h.fraction_at_or_below(h.otsu());
  const double top = h.percentile(below + 0.995 * (1 - below)) / 65535.0;
  constexpr double kMinSpan = 16.0 / 65535.0;  // below this the data is effectively constant
  if (!(top - t > kMinSpan)) return TransferFunction::preset("ramp");
  const double mid = t + 0.5 * (top - t);
  TransferFunction tf;
  tf.opacity = PiecewiseLinear({{t, 0.0}, {top, 0.6}}, "derived opacity");
  tf.color = {PiecewiseLinear({{t, 0.85}, {mid, 0.95}, {top, 1.0}}, "derived red"),
              PiecewiseLinear({{t, 0.55}, {mid, 0.85}, {top, 1.0}}, "derived green"),
              PiecewiseLinear({{t, 0.35}, {mid, 0.70}, {top, 0.95}}, "derived blue")};
  return tf;
}

}  // namespace vrw
