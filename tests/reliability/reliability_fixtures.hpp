#pragma once
// Shared by the reliability tests: a large session whose two versions are easy to tell apart, and
// a forked child that runs a function and reports how it ended.
#include <sys/wait.h>
#include <unistd.h>

#include <functional>
#include <string>

#include "mapstation/session/session.hpp"

namespace mapstation::reliability {

// `scans` scans with initial and odometry poses, consecutive odometry edges and a loop every 10
// scans; `version` goes into the name and the poses so two versions differ everywhere.
session::Session largeSession(int scans, int version);

// What a child ended with: exited with `exit_code`, or was killed by `signal`.
struct ChildEnd {
  bool exited = false;
  int exit_code = -1;
  int signal = 0;
  std::string message;  // what the child wrote to its message pipe (at most 4 KiB)
};

// Runs `body` in a forked child; `body` returns the exit code and may fill `message`, which the
// parent receives. The child never returns into GoogleTest (it _exit()s), so a failure in it
// cannot run the parent's remaining tests twice.
ChildEnd runInChild(const std::function<int(std::string& message)>& body);

}  // namespace mapstation::reliability
