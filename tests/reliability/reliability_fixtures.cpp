#include "reliability_fixtures.hpp"

#include <Eigen/Geometry>
#include <cstring>
#include <exception>

namespace mapstation::reliability {

session::Session largeSession(int scans, int version) {
  session::Session s;
  s.name = "large session v" + std::to_string(version);
  for (int i = 0; i < scans; ++i) {
    session::Scan scan;
    scan.id = i;
    scan.file = "scans/scan_" + std::to_string(i) + ".pcd";
    scan.t_begin = 0.1 * i;
    scan.t_end = 0.1 * i + 0.1;
    scan.sensor_id = "avia";
    geometry::Pose3 p = geometry::Pose3::Identity();
    p.rotate(Eigen::AngleAxisd(0.01 * i + 0.001 * version, Eigen::Vector3d::UnitZ()));
    p.translation() = Eigen::Vector3d(0.5 * i, 0.25 * version, 0.01 * i);
    scan.initial = p;
    scan.odometry = p;
    s.scans.push_back(scan);
    if (i > 0) s.edges.push_back({i - 1, i, geometry::Pose3::Identity(), geometry::Matrix6d::Identity() * (1.0 + version), "odometry"});
    if (i >= 10 && i % 10 == 0) {
      session::LoopClosure loop;
      loop.id = i / 10;
      loop.from = i - 10;
      loop.to = i;
      loop.fitness = 0.5;
      loop.method = "icp";
      s.loop_closures.push_back(loop);
    }
  }
  s.settings["odometry"] = {{"voxel_size", 0.5 + version}};
  return s;
}

ChildEnd runInChild(const std::function<int(std::string& message)>& body) {
  int fds[2];
  if (::pipe(fds) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    std::string message;
    int code = 100;
    try {
      code = body(message);
    } catch (const std::exception& e) {
      message = std::string("unexpected exception: ") + e.what();
      code = 101;
    } catch (...) {
      message = "unexpected non-standard exception";
      code = 102;
    }
    if (message.size() > 4096) message.resize(4096);
    if (!message.empty()) {
      const ssize_t ignored = ::write(fds[1], message.data(), message.size());
      (void)ignored;
    }
    ::close(fds[1]);
    ::_exit(code);
  }
  ::close(fds[1]);
  ChildEnd end;
  char buffer[4096];
  ssize_t n;
  while ((n = ::read(fds[0], buffer, sizeof buffer)) > 0) end.message.append(buffer, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status)) {
    end.exited = true;
    end.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    end.signal = WTERMSIG(status);
  }
  return end;
}

}  // namespace mapstation::reliability
