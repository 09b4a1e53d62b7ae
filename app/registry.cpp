#include "app/registry.h"

#include <algorithm>
#include <string>

namespace vrw::cli {
namespace {
struct Entry {
  int order;
  std::string name;
  Registrar fn;
};
// A function-local static: registrars run during static initialisation of other files.
std::vector<Entry>& entries() {
  static std::vector<Entry> e;
  return e;
}
}  // namespace

bool register_commands(int order, const char* name, Registrar r) {
  entries().push_back({order, name, r});
  return true;
}

void add_registered_commands(CLI::App& root, std::vector<Command>& out) {
  auto e = entries();
  std::stable_sort(e.begin(), e.end(), [](const Entry& a, const Entry& b) {
    return a.order != b.order ? a.order < b.order : a.name < b.name;
  });
  for (const auto& x : e) x.fn(root, out);
}

}  // namespace vrw::cli
