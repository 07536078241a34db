// libFuzzer target: the config loader (YAML parse, every section's fields and ranges, the model
// files it names) on arbitrary text. Bad input must end in ConfigError / IoError / YAML errors,
// never a crash, a hang or a sanitizer report. fuzz/README.md has the commands.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <fstream>
#include <string>

#include "wbmppi/config/run_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path =
      std::string(WBMPPI_FUZZ_DIR) + "/config_fuzz_" + std::to_string(getpid()) + ".yaml";
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    (void)wbmppi::LoadRunConfig(path);
  } catch (const std::exception&) {
    // Rejected with a message: what bad input must get.
  }
  return 0;
}
