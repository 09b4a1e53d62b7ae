// A table-driven register file: the frame registers and LUTs a host writes as 32-bit words
// before a frame, described once as a table of named fields (offset, width, range) over the
// machine's frame struct. The host encodes a frame with it, the machine decodes the words at
// start with the same table, so the two cannot disagree on the layout; decode checks every
// field's range and names the field that is wrong. `describe()` prints the address map.
//
//   RegisterLayout<Frame> l("cube3 registers");
//   l.constant("magic", 0xC0BE3003u);
//   l.field("rpc.scheme", [](auto& f) -> auto& { return f.rpc.scheme; }, 0, 4);
//   l.array("seq.tu", n, [](auto& f) -> auto& { return f.seq.tu; });
//   auto words = l.encode(frame);   Frame g = l.decode(words);
//
// A field is 32 bits (int, uint32, bool, enum) or 64 bits (int64/uint64: two words, low first).
// An accessor is a generic lambda returning a reference into the frame; it is called on a
// mutable frame for decode and on a copy for encode.
#pragma once
#include <cstdint>
#include <functional>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "reference/error.h"

namespace vrw::rtl {

struct RegisterField {
  std::string name;
  size_t offset = 0;  // first word
  size_t words = 1;   // words in all (arrays: count * words per element)
  size_t count = 1;   // elements (1 for a scalar)
  int bits = 32;      // bits per element
};

// The register words a machine holds for the host: written between frames, range-checked, and
// decoded by the machine's RegisterLayout at start. `who` names them in errors
// ("Cube-3 registers: word 9 outside the register file (8 words)").
class RegisterWords {
 public:
  RegisterWords(std::string who, size_t words) : who_(std::move(who)), w_(words, 0) {}
  size_t size() const { return w_.size(); }
  const std::vector<uint32_t>& words() const { return w_; }
  // `busy`: a frame is running (the registers are static during a frame).
  void write(size_t i, uint32_t v, bool busy) {
    if (i >= w_.size())
      throw param_error(who_ + ": word " + std::to_string(i) + " outside the register file (" +
                        std::to_string(w_.size()) + " words)");
    if (busy) throw param_error(who_ + ": written while a frame is running");
    w_[i] = v;
  }
  uint32_t read(size_t i) const {
    if (i >= w_.size()) throw param_error(who_ + ": read outside the register file");
    return w_[i];
  }

 private:
  std::string who_;
  std::vector<uint32_t> w_;
};

template <typename Frame>
class RegisterLayout {
 public:
  explicit RegisterLayout(std::string who) : who_(std::move(who)) {}

  // A word that must hold `value` (a magic number, a size the frame was set up for).
  RegisterLayout& constant(const std::string& name, uint32_t value) {
    add(
        name, 1, 1, 32, [value](const Frame&, uint32_t* w) { w[0] = value; },
        [this, name, value](const uint32_t* w, Frame&) {
          if (w[0] != value) fail(name, int64_t(w[0]), "must be " + std::to_string(value));
        });
    return *this;
  }

  // A scalar field; decode requires lo <= value <= hi.
  template <typename Acc>
  RegisterLayout& field(const std::string& name, Acc acc, int64_t lo = INT64_MIN, int64_t hi = INT64_MAX) {
    using T = std::remove_reference_t<decltype(acc(std::declval<Frame&>()))>;
    constexpr size_t W = words_of<T>();
    add(
        name, W, 1, int(W * 32), [acc](const Frame& f, uint32_t* w) { put<T>(acc(const_cast<Frame&>(f)), w); },
        [this, name, acc, lo, hi](const uint32_t* w, Frame& f) {
          const int64_t v = get_raw<T>(w);
          if (v < lo || v > hi) fail(name, v, "is out of range " + std::to_string(lo) + ".." + std::to_string(hi));
          acc(f) = static_cast<T>(v);
        });
    return *this;
  }

  // `count` elements of a std::vector (or std::array) field; decode resizes a vector.
  template <typename Acc>
  RegisterLayout& array(const std::string& name, size_t count, Acc acc, int64_t lo = INT64_MIN,
                        int64_t hi = INT64_MAX) {
    using C = std::remove_reference_t<decltype(acc(std::declval<Frame&>()))>;
    using T = std::remove_cv_t<std::remove_reference_t<decltype(acc(std::declval<Frame&>())[0])>>;
    constexpr size_t W = words_of<T>();
    add(
        name, W * count, count, int(W * 32),
        [this, name, acc, count](const Frame& f, uint32_t* w) {
          const C& c = acc(const_cast<Frame&>(f));
          if (size_t(std::size(c)) != count)
            fail(name, int64_t(std::size(c)), "has the wrong length (" + std::to_string(count) + " expected)");
          for (size_t i = 0; i < count; ++i) put<T>(c[i], w + i * W);
        },
        [this, name, acc, count, lo, hi](const uint32_t* w, Frame& f) {
          C& c = acc(f);
          if constexpr (has_resize<C>::value) c.resize(count);
          for (size_t i = 0; i < count; ++i) {
            const int64_t v = get_raw<T>(w + i * W);
            if (v < lo || v > hi)
              fail(name + "[" + std::to_string(i) + "]", v,
                   "is out of range " + std::to_string(lo) + ".." + std::to_string(hi));
            c[i] = static_cast<T>(v);
          }
        });
    return *this;
  }

  // Words with an encoding of their own (packed bits); `decode` may throw param_error.
  RegisterLayout& custom(const std::string& name, size_t words, std::function<void(const Frame&, uint32_t*)> encode,
                         std::function<void(const uint32_t*, Frame&)> decode) {
    add(name, words, 1, 32, std::move(encode), std::move(decode));
    return *this;
  }

  size_t words() const { return size_; }
  const std::vector<RegisterField>& fields() const { return fields_; }

  std::vector<uint32_t> encode(const Frame& f) const {
    std::vector<uint32_t> w(size_, 0);
    for (size_t i = 0; i < fields_.size(); ++i) enc_[i](f, w.data() + fields_[i].offset);
    return w;
  }
  // Decodes into `f` (fields not in the layout keep their values).
  void decode(const std::vector<uint32_t>& w, Frame& f) const {
    if (w.size() != size_)
      throw param_error(who_ + ": " + std::to_string(w.size()) + " words written, the layout has " +
                        std::to_string(size_));
    for (size_t i = 0; i < fields_.size(); ++i) dec_[i](w.data() + fields_[i].offset, f);
  }
  // The address map: one line per field (word offset, byte offset, elements, bits, name).
  std::string describe(uint64_t base = 0) const {
    std::ostringstream os;
    os << who_ << ": " << size_ << " words\n";
    for (const auto& fd : fields_) {
      char line[200];
      std::snprintf(line, sizeof line, "  0x%08llx  word %6zu  %6zu x %2d bits  %s\n",
                    (unsigned long long)(base + 4 * fd.offset), fd.offset, fd.count, fd.bits, fd.name.c_str());
      os << line;
    }
    return os.str();
  }

 private:
  template <typename T>
  static constexpr size_t words_of() {
    static_assert(std::is_integral_v<T> || std::is_enum_v<T>, "register fields are integers, bools or enums");
    return sizeof(T) > 4 ? 2 : 1;
  }
  template <typename T>
  static void put(const T& v, uint32_t* w) {
    if constexpr (std::is_enum_v<T>) {
      w[0] = uint32_t(int64_t(v));
    } else if constexpr (sizeof(T) > 4) {
      const uint64_t u = uint64_t(v);
      w[0] = uint32_t(u), w[1] = uint32_t(u >> 32);
    } else {
      w[0] = uint32_t(v);
    }
  }
  // The value as the type's own signedness sees it, widened to int64 (range checks).
  template <typename T>
  static int64_t get_raw(const uint32_t* w) {
    if constexpr (std::is_enum_v<T>) {
      return int64_t(int32_t(w[0]));
    } else if constexpr (std::is_same_v<T, bool>) {
      return w[0];
    } else if constexpr (sizeof(T) > 4) {
      return int64_t(uint64_t(w[0]) | (uint64_t(w[1]) << 32));
    } else if constexpr (std::is_signed_v<T>) {
      return int64_t(int32_t(w[0]));
    } else {
      return int64_t(w[0]);
    }
  }
  template <typename C, typename = void>
  struct has_resize : std::false_type {};
  template <typename C>
  struct has_resize<C, std::void_t<decltype(std::declval<C&>().resize(size_t(1)))>> : std::true_type {};

  void add(const std::string& name, size_t words, size_t count, int bits,
           std::function<void(const Frame&, uint32_t*)> e, std::function<void(const uint32_t*, Frame&)> d) {
    fields_.push_back({name, size_, words, count, bits});
    enc_.push_back(std::move(e));
    dec_.push_back(std::move(d));
    size_ += words;
  }
  [[noreturn]] void fail(const std::string& field, int64_t v, const std::string& why) const {
    throw param_error(who_ + ": " + field + " = " + std::to_string(v) + " " + why);
  }

  std::string who_;
  std::vector<RegisterField> fields_;
  std::vector<std::function<void(const Frame&, uint32_t*)>> enc_;
  std::vector<std::function<void(const uint32_t*, Frame&)>> dec_;
  size_t size_ = 0;
};

}  // namespace vrw::rtl
