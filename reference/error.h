// Errors and exit codes shared by the library and the command-line tool.
#pragma once
#include <stdexcept>
#include <string>

namespace vrw {

// Exit codes scripts can rely on (documented in README and `vrw --help`).
enum ExitCode : int {
  kExitOk = 0,
  kExitMismatch = 1,  // compare: images differ beyond the threshold
  kExitUsage = 2,     // bad command line or parameter
  kExitInput = 3,     // unreadable or malformed input file
  kExitOutput = 4,    // output could not be written
  kExitInternal = 5,  // a bug: please report
};

// Every user-facing failure is one of these: a single line naming the file
// (or parameter) and the problem. The CLI prints what() and exits with code().
class Error : public std::runtime_error {
 public:
  Error(ExitCode code, const std::string& msg) : std::runtime_error(msg), code_(code) {}
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

inline Error input_error(const std::string& file, const std::string& problem) {
  return Error(kExitInput, file + ": " + problem);
}
inline Error param_error(const std::string& what) { return Error(kExitUsage, what); }
inline Error output_error(const std::string& file, const std::string& problem) {
  return Error(kExitOutput, file + ": " + problem);
}

}  // namespace vrw
