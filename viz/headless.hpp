// An X display for VTK's render windows. Debian's VTK 9.1 renders through X
// only and aborts the process (it does not throw) when it has no display, so
// nothing in viz/ makes a render window without holding an XDisplay: it is
// the proof that one answers.
#pragma once
#include <stdexcept>
#include <string>
#include <sys/types.h>

namespace ava::viz {

/// No display could be had; what() is one line that says what to install or set.
class DisplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class XDisplay {
 public:
  /// The display in $DISPLAY when it answers; otherwise a private Xvfb
  /// (`Xvfb -displayfd`, which picks a free display number) that lives as long
  /// as this object, and $DISPLAY is set to it for VTK. Throws DisplayError
  /// when there is neither (Xvfb not installed, or it did not start within
  /// `start_timeout_s`).
  static XDisplay acquire(double start_timeout_s = 10.0);

  /// True when `name` (":0", ":99") names a display that accepts a connection.
  static bool answers(const std::string& name);

  XDisplay(XDisplay&& o) noexcept;
  XDisplay& operator=(XDisplay&&) = delete;
  XDisplay(const XDisplay&) = delete;
  XDisplay& operator=(const XDisplay&) = delete;
  /// Ends the private Xvfb, if one was started, and restores $DISPLAY.
  ~XDisplay();

  const std::string& name() const { return name_; }
  bool is_private() const { return xvfb_ > 0; }

 private:
  XDisplay(std::string name, pid_t xvfb, std::string previous, bool had_previous)
      : name_(std::move(name)), xvfb_(xvfb), previous_(std::move(previous)), had_previous_(had_previous) {}
  std::string name_;
  pid_t xvfb_ = -1;        ///< the private server, -1 when $DISPLAY was used
  std::string previous_;   ///< $DISPLAY before a private server replaced it
  bool had_previous_ = false;
};

}  // namespace ava::viz
