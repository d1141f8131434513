// How a test starts this build's programs (scanshade-sim, scanshade-fw). On a
// cross build they are the target's binaries, which this machine's kernel
// cannot exec (no binfmt_misc needed or assumed): they go through
// CMAKE_CROSSCOMPILING_EMULATOR (qemu-user, the toolchain files set it), which
// tests/CMakeLists.txt passes in as SCANSHADE_EMULATOR, its words separated by
// spaces; "" on a native build, where both functions return the program alone.
#pragma once

#include <sstream>
#include <string>
#include <vector>

#ifndef SCANSHADE_EMULATOR
#error "tests/CMakeLists.txt defines SCANSHADE_EMULATOR for the tests that start programs"
#endif

namespace scanshade::test {

// A shell command line's first words: the emulator (if any), then `program`
// as given (quoted or not: the caller's choice).
inline std::string target_command(const std::string& program) {
  const std::string emulator = SCANSHADE_EMULATOR;
  return emulator.empty() ? program : emulator + " " + program;
}

// The same as the start of an argv (for execv): the emulator's words, then `program`.
inline std::vector<std::string> target_argv(const std::string& program) {
  std::vector<std::string> argv;
  std::istringstream words(SCANSHADE_EMULATOR);
  for (std::string w; words >> w;) argv.push_back(w);
  argv.push_back(program);
  return argv;
}

}  // namespace scanshade::test
