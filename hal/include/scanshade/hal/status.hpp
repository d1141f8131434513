// Error values for the HAL: device code never throws. A status carries what
// went wrong (errc, the errno it came from) and one line a person can act on.
#pragma once

#include <cstdint>
#include <string>
#include <utility>

namespace scanshade::hal {

enum class errc : std::uint8_t {
  ok,
  not_found,          // ENOENT / ENODEV: device, chip or line missing
  permission_denied,  // EACCES / EPERM
  busy,               // EBUSY: another consumer holds it
  invalid_argument,   // bad configuration value
  io_error,           // the transfer itself failed
  unsupported,        // this build or this device cannot do it
};

class [[nodiscard]] status {
 public:
  status() = default;
  static status failure(errc code, int sys_errno, std::string message) {
    status s;
    s.code_ = code;
    s.errno_ = sys_errno;
    s.message_ = std::move(message);
    return s;
  }
  bool ok() const { return code_ == errc::ok; }
  explicit operator bool() const { return ok(); }
  errc code() const { return code_; }
  int sys_errno() const { return errno_; }
  // "what failed: the fix", without the "error: " prefix
  const std::string& message() const { return message_; }

 private:
  errc code_ = errc::ok;
  int errno_ = 0;
  std::string message_;
};

// Maps an errno value to the HAL's categories.
errc errc_from_errno(int err);

}  // namespace scanshade::hal
