#include "wbmppi/safety/watchdog.h"

#include <stdexcept>

#include "wbmppi/config/config_error.h"

namespace wbmppi {

Watchdog::Watchdog(double timeout_s) : timeout_(timeout_s) {
  if (!(timeout_s > 0)) throw ConfigError("watchdog timeout must be > 0 s");
}

}  // namespace wbmppi
