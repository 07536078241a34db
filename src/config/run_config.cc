#include "wbmppi/config/run_config.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace wbmppi {

namespace {

namespace fs = std::filesystem;

// Splits "a.b[2].c" into {"a", "b", "2", "c"}.
std::vector<std::string> SplitKey(const std::string& key) {
  std::vector<std::string> parts;
  std::string cur;
  for (char ch : key) {
    if (ch == '.' || ch == '[' || ch == ']') {
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  return parts;
}

bool IsIndex(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}

void SetPath(YAML::Node node, const std::vector<std::string>& parts, std::size_t i,
             const YAML::Node& value, const std::string& text) {
  const std::string& part = parts[i];
  const bool last = i + 1 == parts.size();
  if (node.IsSequence()) {
    if (!IsIndex(part)) throw ConfigError("--set " + text + ": '" + part + "' is not a list index");
    const std::size_t idx = std::stoul(part);
    if (idx >= node.size())
      throw ConfigError("--set " + text + ": index " + part + " is outside the allowed range [0, " +
                        std::to_string(node.size()) + ")");
    if (last)
      node[idx] = value;
    else
      SetPath(node[idx], parts, i + 1, value, text);
    return;
  }
  if (node.IsScalar()) throw ConfigError("--set " + text + ": '" + part + "' is below a value");
  if (last) {
    node[part] = value;
    return;
  }
  YAML::Node child = node[part];
  if (!child.IsDefined() || child.IsNull()) {
    node[part] = YAML::Node(YAML::NodeType::Map);
    child = node[part];
  }
  SetPath(child, parts, i + 1, value, text);
}

void ApplyOverride(YAML::Node root, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set " + text + ": expected key.path=value");
  const auto parts = SplitKey(text.substr(0, eq));
  if (parts.empty()) throw ConfigError("--set " + text + ": empty key");
  YAML::Node value;
  try {
    value = YAML::Load(text.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + text + ": value is not valid YAML: " + e.msg);
  }
  SetPath(root, parts, 0, value, text);
}

std::string Resolve(const std::string& p, const fs::path& base) {
  if (p.empty()) return p;
  const fs::path path(p);
  return (path.is_absolute() ? path : fs::absolute(base / path)).lexically_normal().string();
}

}  // namespace

RunConfig LoadRunConfig(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root;
  {
    std::ifstream in(path);
    if (!in.good()) throw ConfigError(path + ": file not found or not readable");
    try {
      root = YAML::Load(in);
    } catch (const YAML::Exception& e) {
      throw ConfigError(path + ": malformed YAML at line " + std::to_string(e.mark.line + 1) +
                        ", column " + std::to_string(e.mark.column + 1) + ": " + e.msg);
    }
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError(path + ": the top level must be a mapping");
  for (const auto& o : overrides) ApplyOverride(root, o);

  RunConfig config;
  const std::string source = overrides.empty() ? path : path + " (with --set overrides)";
  FieldReader reader(root, "", source);
  Visit(reader, config);
  reader.Finish();

  const fs::path base = fs::path(path).parent_path();
  if (config.model.file.empty())
    for (const auto& [key, value] :
         {std::pair<const char*, const std::string*>{"planner", &config.model.planner},
          {"plant", &config.model.plant}})
      if (value->empty())
        throw ConfigError(source + ": field 'model." + key +
                          "' is required: give model.file (one MJCF for planner and plant), or "
                          "model.planner and model.plant (MJCF paths, relative to the config's "
                          "folder)");
  if (!config.model.file.empty()) {  // one MJCF for both
    config.model.file = Resolve(config.model.file, base);
    config.model.planner = config.model.plant = config.model.file;
  }
  config.model.planner = Resolve(config.model.planner, base);
  config.model.plant = Resolve(config.model.plant, base);
  return config;
}

std::string ToYaml(RunConfig config) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  FieldWriter writer(out);
  Visit(writer, config);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace wbmppi
