// Why a target refused a transaction, carried back to the initiator on the payload. A target
// that refuses a host access for a reason of the model's (a register value out of range, a
// start while busy) attaches the vrw::Error; the host driver rethrows it, so the user sees the
// model's one line ("passthrough registers: scaler.shift = 20 is out of range 0..16") and its
// exit code, not a bare TLM_GENERIC_ERROR_RESPONSE.
#pragma once
#include <string>
#include <tlm>

#include "reference/error.h"

namespace vrw::tlmc {

struct TargetError : tlm::tlm_extension<TargetError> {
  ExitCode code = kExitInternal;
  std::string message;
  tlm::tlm_extension_base* clone() const override { return new TargetError(*this); }
  void copy_from(const tlm::tlm_extension_base& e) override { *this = static_cast<const TargetError&>(e); }
};

// Attaches `e` to the payload (the payload owns it: set_auto_extension is only for memory
// managers, so the extension is released with the payload) and returns the generic error.
inline tlm::tlm_response_status refuse(tlm::tlm_generic_payload& tx, const Error& e) {
  TargetError* x = nullptr;
  tx.get_extension(x);
  if (!x) {
    x = new TargetError;
    tx.set_extension(x);
  }
  x->code = e.code();
  x->message = e.what();
  return tlm::TLM_GENERIC_ERROR_RESPONSE;
}

}  // namespace vrw::tlmc
