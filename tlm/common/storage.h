// Untimed storage: the functional core that a pin-level memory block and a TLM memory target
// both wrap (the Accellera TLM examples' split of an untimed core from timing and transport).
// `banks` independent banks of `words` elements each; every access is range-checked and names
// the memory. Timing, ports and statistics belong to the wrappers, not here.
#pragma once
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "reference/error.h"

namespace vrw::tlmc {

template <typename T>
class BankedStorage {
 public:
  BankedStorage() = default;
  BankedStorage(std::string who, size_t banks, size_t words) : who_(std::move(who)), banks_(banks), words_(words) {
    if (banks == 0 || words == 0) throw param_error(who_ + ": a memory needs at least one bank of one word");
    if (words > (size_t(1) << 34) / banks / sizeof(T))
      throw param_error(who_ + ": " + std::to_string(banks) + " banks of " + std::to_string(words) +
                        " words is more than 16 GiB");
    data_.assign(banks * words, T());
  }
  size_t banks() const { return banks_; }
  size_t words() const { return words_; }  // per bank
  size_t bytes() const { return data_.size() * sizeof(T); }
  const std::string& who() const { return who_; }

  T read(size_t bank, size_t word) const { return data_[index(bank, word)]; }
  void write(size_t bank, size_t word, T v) { data_[index(bank, word)] = v; }
  // Unchecked element access for a block's inner loop, after its own address checks.
  T& at(size_t bank, size_t word) { return data_[bank * words_ + word]; }
  const T& at(size_t bank, size_t word) const { return data_[bank * words_ + word]; }
  T* bank_data(size_t bank) { return &data_[index(bank, 0)]; }
  void fill(T v) { std::fill(data_.begin(), data_.end(), v); }

  // Bytes of bank 0 (a one-bank memory as a byte array): checked copies for transport.
  bool in_range(uint64_t byte_addr, uint64_t len) const { return byte_addr <= bytes() && len <= bytes() - byte_addr; }
  void copy_out(uint64_t byte_addr, void* dst, size_t len) const {
    check_bytes(byte_addr, len);
    std::memcpy(dst, reinterpret_cast<const uint8_t*>(data_.data()) + byte_addr, len);
  }
  void copy_in(uint64_t byte_addr, const void* src, size_t len) {
    check_bytes(byte_addr, len);
    std::memcpy(reinterpret_cast<uint8_t*>(data_.data()) + byte_addr, src, len);
  }
  uint8_t* raw() { return reinterpret_cast<uint8_t*>(data_.data()); }
  const uint8_t* raw() const { return reinterpret_cast<const uint8_t*>(data_.data()); }

 private:
  size_t index(size_t bank, size_t word) const {
    if (bank >= banks_ || word >= words_)
      throw Error(kExitInternal, who_ + ": access to bank " + std::to_string(bank) + " word " + std::to_string(word) +
                                     " outside " + std::to_string(banks_) + " x " + std::to_string(words_));
    return bank * words_ + word;
  }
  void check_bytes(uint64_t a, uint64_t len) const {
    if (!in_range(a, len))
      throw Error(kExitInternal, who_ + ": " + std::to_string(len) + " bytes at " + std::to_string(a) +
                                     " outside its " + std::to_string(bytes()) + " bytes");
  }
  std::string who_ = "memory";
  size_t banks_ = 0, words_ = 0;
  std::vector<T> data_;
};

}  // namespace vrw::tlmc
