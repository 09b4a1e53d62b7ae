#include "testbench/common/vcd_check.h"

#include <fstream>
#include <sstream>

#include "reference/error.h"

namespace vrw::bench {

VcdContents read_vcd(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw input_error(path, "cannot read the VCD");
  VcdContents c;
  std::vector<std::string> scope;
  for (std::string line; std::getline(f, line);) {
    if (!line.empty() && line[0] == '#') {
      ++c.time_steps;
      continue;
    }
    std::istringstream ls(line);
    std::string tok;
    ls >> tok;
    if (tok == "$scope") {
      std::string kind, name;
      ls >> kind >> name;
      scope.push_back(name);
    } else if (tok == "$upscope") {
      if (!scope.empty()) scope.pop_back();
    } else if (tok == "$var") {
      std::string kind, width, id, name, range;
      ls >> kind >> width >> id >> name >> range;
      std::string full;
      for (const auto& s : scope) full += s + ".";
      c.bare.insert(full + name);
      c.variables.insert(full + name + (!range.empty() && range[0] == '[' ? range : ""));
    }
  }
  return c;
}

std::vector<std::string> gtkw_signals(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw input_error(path, "cannot read the save file");
  std::vector<std::string> s;
  for (std::string line; std::getline(f, line);)
    if (line.rfind("SystemC.", 0) == 0) s.push_back(line);
  return s;
}

}  // namespace vrw::bench
