// A private X server (Xvfb) for tests of windows, with real X tools around
// it: xdotool finds windows, reads their titles and types keys (XTEST, as a
// keyboard would), xwd takes a screenshot of one window, read here from its
// XWD file. Tests skip when a tool is missing (scripts/deps.sh installs them).
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "scanshade/sim/frame_image.hpp"

namespace scanshade::test {

// The path of a program on PATH, or empty.
inline std::string find_program(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::filesystem::path p = std::filesystem::path(dirs.substr(start, end - start)) / name;
    if (::access(p.c_str(), X_OK) == 0) return p.string();
    start = end + 1;
  }
  return {};
}

// The first of these programs that is missing, or empty when all are there.
inline std::string missing_program(std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (find_program(n).empty()) return n;
  return {};
}

struct command_result {
  int status = -1;
  std::string out, err;
};

// Runs a shell command line; stdout and stderr captured through files in `dir`.
inline command_result run_command(const std::string& cmd, const std::string& dir) {
  const std::string o = dir + "/cmd_out.txt", e = dir + "/cmd_err.txt";
  command_result r;
  const int rc = std::system((cmd + " >" + o + " 2>" + e).c_str());
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::ifstream fo(o), fe(e);
  r.out.assign(std::istreambuf_iterator<char>(fo), {});
  r.err.assign(std::istreambuf_iterator<char>(fe), {});
  return r;
}

// A child process, ended (SIGTERM, then SIGKILL) when this goes away.
class child_process {
 public:
  child_process() = default;
  // argv[0] is the program's path; `env` adds NAME=VALUE entries.
  child_process(const std::vector<std::string>& argv, const std::vector<std::string>& env, int keep_fd = -1,
                const std::string& log = "/dev/null") {
    pid_ = ::fork();
    if (pid_ == 0) {
      for (const std::string& e : env) ::putenv(const_cast<char*>(e.c_str()));
      const int nul = ::open("/dev/null", O_RDONLY);
      ::dup2(nul, 0);
      const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(out, 1);
      ::dup2(out, 2);
      for (int fd = 3; fd < 256; ++fd)
        if (fd != keep_fd) ::close(fd);
      std::vector<char*> args;
      for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
  }
  ~child_process() { stop(); }
  child_process(child_process&& o) noexcept : pid_(o.pid_) { o.pid_ = -1; }
  child_process& operator=(child_process&& o) noexcept {
    stop();
    pid_ = o.pid_;
    o.pid_ = -1;
    return *this;
  }
  pid_t pid() const { return pid_; }
  // The exit status once the process has ended by itself, else nothing.
  std::optional<int> exited() {
    if (pid_ <= 0) return exit_status_;
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      pid_ = -1;
      exit_status_ = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    }
    return exit_status_;
  }
  void stop() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    for (int i = 0; i < 100; ++i) {
      int st = 0;
      if (::waitpid(pid_, &st, WNOHANG) == pid_) {
        pid_ = -1;
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_status_;
};

// 24-bit TrueColor pixels of an XWD file (what `xwd` writes) as 8-bit RGB.
inline bool read_xwd(const std::string& path, sim::rgb_image& out, std::string& why) {
  std::ifstream f(path, std::ios::binary);
  const std::vector<std::uint8_t> b{std::istreambuf_iterator<char>(f), {}};
  auto be32 = [&](std::size_t field) {
    const std::size_t i = 4 * field;
    return std::uint32_t{b[i]} << 24 | std::uint32_t{b[i + 1]} << 16 | std::uint32_t{b[i + 2]} << 8 | b[i + 3];
  };
  if (b.size() < 100) return why = "short XWD file", false;
  const std::uint32_t header_size = be32(0), format = be32(2), width = be32(4), height = be32(5),
                      byte_order = be32(7), bits_per_pixel = be32(11), bytes_per_line = be32(12),
                      red_mask = be32(14), green_mask = be32(15), blue_mask = be32(16), ncolors = be32(19);
  if (format != 2 || (bits_per_pixel != 32 && bits_per_pixel != 24))
    return why = "XWD file is not a 24/32-bit ZPixmap", false;
  const std::size_t data = header_size + 12 * static_cast<std::size_t>(ncolors);
  if (b.size() < data + static_cast<std::size_t>(bytes_per_line) * height) return why = "truncated XWD file", false;
  auto channel = [](std::uint32_t px, std::uint32_t mask) {
    int shift = 0;
    while (mask && !(mask & 1u)) mask >>= 1, ++shift;
    return static_cast<std::uint8_t>(((px >> shift) & mask) * 255u / (mask ? mask : 1u));
  };
  out.width = static_cast<int>(width);
  out.height = static_cast<int>(height);
  out.rgb.assign(3 * static_cast<std::size_t>(width) * height, 0);
  const std::size_t bpp = bits_per_pixel / 8;
  for (std::uint32_t y = 0; y < height; ++y)
    for (std::uint32_t x = 0; x < width; ++x) {
      const std::uint8_t* p = b.data() + data + static_cast<std::size_t>(y) * bytes_per_line + x * bpp;
      std::uint32_t px = 0;
      for (std::size_t k = 0; k < bpp; ++k)
        px |= std::uint32_t{p[k]} << (8 * (byte_order == 0 ? k : bpp - 1 - k));
      std::uint8_t* d = out.rgb.data() + 3 * (static_cast<std::size_t>(y) * width + x);
      d[0] = channel(px, red_mask);
      d[1] = channel(px, green_mask);
      d[2] = channel(px, blue_mask);
    }
  return true;
}

inline sim::rgb_image scale_image(const sim::rgb_image& im, int s) {
  sim::rgb_image out;
  out.width = im.width * s;
  out.height = im.height * s;
  out.rgb.resize(3 * static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height));
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int k = 0; k < 3; ++k)
        out.rgb[3 * (static_cast<std::size_t>(y) * out.width + x) + k] =
            im.rgb[3 * (static_cast<std::size_t>(y / s) * im.width + x / s) + k];
  return out;
}

// Pixels that differ (or -1 when the sizes differ).
inline long differing_pixels(const sim::rgb_image& a, const sim::rgb_image& b) {
  if (a.width != b.width || a.height != b.height) return -1;
  long n = 0;
  for (std::size_t i = 0; i < a.rgb.size(); i += 3)
    if (a.rgb[i] != b.rgb[i] || a.rgb[i + 1] != b.rgb[i + 1] || a.rgb[i + 2] != b.rgb[i + 2]) ++n;
  return n;
}

// An Xvfb server on a display number it picks itself (-displayfd), so tests
// running at the same time never share one. -noreset: an X server resets
// when its last client leaves, and a client connecting during the reset is
// refused (the sanitize lap saw the viewer's XOpenDisplay fail right after
// the readiness probe below had disconnected).
class x11_session {
 public:
  explicit x11_session(std::string dir) : dir_(std::move(dir)) {
    int fds[2];
    if (::pipe(fds) != 0) return;
    server_ = child_process({find_program("Xvfb"), "-displayfd", std::to_string(fds[1]), "-screen", "0",
                             "1280x1024x24", "-nolisten", "tcp", "-noreset"},
                            {}, fds[1], dir_ + "/xvfb.log");
    ::close(fds[1]);
    std::string number;
    pollfd p{fds[0], POLLIN, 0};
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline && number.find('\n') == std::string::npos) {
      if (::poll(&p, 1, 200) <= 0) continue;
      char c[16];
      const ssize_t n = ::read(fds[0], c, sizeof c);
      if (n <= 0) break;
      number.append(c, static_cast<std::size_t>(n));
    }
    ::close(fds[0]);
    if (number.find('\n') == std::string::npos) {
      why_ = "Xvfb did not report a display number in 20 s; xvfb.log: " + server_log();
      return;
    }
    display_ = ":" + number.substr(0, number.find('\n'));
    // The number comes once the server listens; a client is still only
    // trusted with it once one has connected (CI saw a program started right
    // after it fail to open the display once).
    while (std::chrono::steady_clock::now() < deadline) {
      if (x("xdotool getdisplaygeometry").status == 0) return;
      if (server_.exited()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    why_ = "Xvfb " + display_ + " never answered a client; xvfb.log: " + server_log();
    display_.clear();
  }
  bool ok() const { return !display_.empty(); }
  // Why the server is not usable, when !ok().
  const std::string& why() const { return why_; }
  const std::string& display() const { return display_; }

  command_result x(const std::string& cmd) const { return run_command("DISPLAY=" + display_ + " " + cmd, dir_); }

  // The first window whose title contains `name`, waiting up to `seconds`.
  std::string wait_window(const std::string& name, double seconds = 20) const {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < deadline) {
      const command_result r = x("xdotool search --onlyvisible --name '" + name + "'");
      if (r.status == 0 && !r.out.empty()) return r.out.substr(0, r.out.find('\n'));
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return {};
  }
  std::string title(const std::string& window) const {
    std::string t = x("xdotool getwindowname " + window).out;
    while (!t.empty() && t.back() == '\n') t.pop_back();
    return t;
  }
  // Waits until the window's title contains `part`; returns the last title seen.
  // A program may map more than one window of its name (CI once saw the one
  // found first keep its first title for 20 s): when another visible window's
  // title has `part`, `window` becomes that one.
  std::string wait_title(std::string& window, const std::string& part, double seconds = 20) const {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    std::string t;
    while (std::chrono::steady_clock::now() < deadline) {
      t = title(window);
      if (t.find(part) != std::string::npos) break;
      const command_result r = x("xdotool search --onlyvisible --name '" + part + "'");
      if (r.status == 0 && !r.out.empty()) {
        window = r.out.substr(0, r.out.find('\n'));
        t = title(window);
        if (t.find(part) != std::string::npos) break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return t;
  }
  // Every visible window and its title, one a line (for failure messages).
  std::string windows() const {
    std::string all;
    const command_result r = x("xdotool search --onlyvisible --name '.'");
    std::size_t at = 0;
    while (at < r.out.size()) {
      const std::size_t end = std::min(r.out.find('\n', at), r.out.size());
      const std::string id = r.out.substr(at, end - at);
      if (!id.empty()) all += id + ": " + title(id) + "\n";
      at = end + 1;
    }
    return all;
  }
  // A key as a keyboard types it: focus on the window, then XTEST.
  bool key(const std::string& window, const std::string& keysym) const {
    return x("xdotool windowfocus --sync " + window + " key " + keysym).status == 0;
  }
  // The window's pixels now.
  bool screenshot(const std::string& window, sim::rgb_image& out, std::string& why) const {
    const std::string file = dir_ + "/shot.xwd";
    const command_result r = x("xwd -silent -id " + window + " -out " + file);
    if (r.status != 0) return why = "xwd failed: " + r.err, false;
    return read_xwd(file, out, why);
  }

 private:
  std::string server_log() const {
    std::ifstream f(dir_ + "/xvfb.log");
    return {std::istreambuf_iterator<char>(f), {}};
  }
  std::string dir_;
  child_process server_;
  std::string display_;
  std::string why_;
};

}  // namespace scanshade::test
