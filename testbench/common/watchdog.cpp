#include "testbench/common/watchdog.h"

#include <functional>
#include <map>
#include <sstream>

#include "reference/error.h"

namespace vrw::sc {

namespace {
void walk(const std::vector<sc_core::sc_object*>& objs, const std::function<void(sc_core::sc_object*)>& fn) {
  for (auto* o : objs) {
    fn(o);
    walk(o->get_child_objects(), fn);
  }
}
bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}
}  // namespace

StallWatchdog::StallWatchdog(uint64_t stall_cycles) : stall_cycles_(stall_cycles) {
  walk(sc_core::sc_get_top_level_objects(), [&](sc_core::sc_object* o) {
    const std::string kind = o->kind();
    if (auto* clk = dynamic_cast<sc_core::sc_clock*>(o)) {
      if (period_ == sc_core::SC_ZERO_TIME || clk->period() < period_) period_ = clk->period();
    } else if (kind == "sc_signal" || kind == "sc_buffer") {
      signals_.push_back(o);
    }
  });
}

sc_core::sc_time StallWatchdog::check_interval() const {
  return armed() ? period_ * double(std::max<uint64_t>(1, stall_cycles_ / 8)) : sc_core::sc_max_time();
}

std::string StallWatchdog::snapshot() const {
  std::ostringstream os;
  for (auto* s : signals_) {
    s->print(os);
    os << '\n';
  }
  return os.str();
}

std::string StallWatchdog::waiting_pairs() const {
  std::map<std::string, std::string> value;  // name -> printed value, bool signals only
  for (auto* s : signals_) {
    if (!dynamic_cast<sc_core::sc_signal_in_if<bool>*>(s)) continue;
    std::ostringstream os;
    s->print(os);
    value[s->name()] = os.str();
  }
  std::string out;
  int n = 0;
  for (const auto& [name, v] : value) {
    if (!ends_with(name, "valid") || v != "1") continue;
    const std::string ready = name.substr(0, name.size() - 5) + "ready";
    const auto it = value.find(ready);
    if (it == value.end() || it->second != "0") continue;
    if (n++ < 4) out += (out.empty() ? "" : "; ") + name + " high, " + ready + " low";
  }
  if (n > 4) out += "; and " + std::to_string(n - 4) + " more";
  return out.empty() ? "no valid/ready pair is waiting" : out;
}

void StallWatchdog::check(const std::string& who) {
  if (!armed()) return;
  std::string now = snapshot();
  if (now != last_) {
    last_ = std::move(now);
    last_change_ = sc_core::sc_time_stamp();
    return;
  }
  const double idle = (sc_core::sc_time_stamp() - last_change_) / period_;
  if (idle >= double(stall_cycles_))
    throw Error(kExitInternal, who + ": deadlock: no signal changed for " + std::to_string(uint64_t(idle)) +
                                   " clock cycles (from " + last_change_.to_string() +
                                   "); waiting: " + waiting_pairs());
}

}  // namespace vrw::sc
