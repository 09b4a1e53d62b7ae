// Runs a function in a forked child process and returns the JSON it produced. SystemC
// elaborates once per process, so a table of several simulated frames (speed tables, --repeat)
// runs each frame in a child. An exception in the child comes back as an Error naming `who`.
#pragma once
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

namespace vrw::bench {

nlohmann::json run_in_child(const std::string& who, const std::function<nlohmann::json()>& fn);

}  // namespace vrw::bench
