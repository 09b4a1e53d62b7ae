#include "testbench/common/child_process.h"

#include <sys/wait.h>
#include <unistd.h>

#include "reference/error.h"

namespace vrw::bench {

nlohmann::json run_in_child(const std::string& who, const std::function<nlohmann::json()>& fn) {
  int fd[2];
  if (pipe(fd) != 0) throw Error(kExitInternal, who + ": pipe failed");
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) throw Error(kExitInternal, who + ": fork failed");
  if (pid == 0) {
    close(fd[0]);
    std::string s;
    try {
      s = fn().dump();
    } catch (const Error& e) {
      s = nlohmann::json{{"error", e.what()}, {"code", e.code()}}.dump();
    } catch (const std::exception& e) {
      s = nlohmann::json{{"error", e.what()}, {"code", int(kExitInternal)}}.dump();
    }
    const char* p = s.c_str();
    size_t left = s.size();
    while (left > 0) {
      const ssize_t w = write(fd[1], p, left);
      if (w <= 0) break;
      p += w, left -= size_t(w);
    }
    close(fd[1]);
    _exit(0);  // no static destructors, no SystemC teardown in the child
  }
  close(fd[1]);
  std::string s;
  char buf[4096];
  for (ssize_t r; (r = read(fd[0], buf, sizeof buf)) > 0;) s.append(buf, size_t(r));
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (s.empty())
    throw Error(kExitInternal, who + ": the child run " +
                                   (WIFSIGNALED(status) ? "was killed by signal " + std::to_string(WTERMSIG(status))
                                                        : std::string("returned nothing")));
  auto j = nlohmann::json::parse(s);
  if (j.is_object() && j.contains("error"))
    throw Error(ExitCode(j.value("code", int(kExitInternal))), who + ": " + j["error"].get<std::string>());
  return j;
}

}  // namespace vrw::bench
