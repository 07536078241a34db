#include "wbmppi/safety/watchdog.h"

#include <stdexcept>

namespace wbmppi {

Watchdog::Watchdog(double timeout_s) : timeout_(timeout_s) {
  if (!(timeout_s > 0)) throw std::invalid_argument("watchdog timeout must be > 0 s");
}

}  // namespace wbmppi
