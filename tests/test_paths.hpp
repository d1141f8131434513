#pragma once
// The checkout's paths, for the tests: SCANSHADE_SOURCE_DIR (the source
// root) and SCANSHADE_TEST_DATA (tests/data) expand to these calls
// (tests/CMakeLists.txt, included into every test's sources). Defined in one
// file generated per build, so the tests' own objects do not depend on where
// the checkout is.
namespace scanshade_test {
const char* source_dir() noexcept;
const char* test_data_dir() noexcept;
}  // namespace scanshade_test
