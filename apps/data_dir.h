#pragma once
// Where the command finds its models, configs, sweeps and scripts: beside an installed binary
// (<prefix>/bin/wbmppi -> <prefix>/share/wbmppi), else the source tree it was built from.

#include <string>

namespace wbmppi::app {

/// <exe>/../share/wbmppi if it exists (an installed wbmppi), else the source tree.
std::string DataDir();

/// A relative path that does not exist from the working folder but does under DataDir() (e.g.
/// "configs/walk.yaml" outside the source tree) is replaced by that file; anything else is kept.
void ResolveDataPath(std::string* path);

}  // namespace wbmppi::app
