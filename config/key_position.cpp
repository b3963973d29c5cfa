#include "config/key_position.hpp"

#include <fstream>
#include <sstream>

#include "config/config_error.hpp"
#include "config/yaml_tree.hpp"

namespace hesa::config {

KeyPosition key_position(const std::string& path, std::string_view dotted_key) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream text;
  text << in.rdbuf();
  detail::YamlNode root;
  try {
    root = detail::parse_yaml(text.str(), path);
  } catch (const ConfigError&) {
    return {};
  }
  const detail::YamlNode* node = &root;
  KeyPosition at;
  while (!dotted_key.empty()) {
    const std::size_t dot = dotted_key.find('.');
    const std::string_view part = dotted_key.substr(0, dot);
    dotted_key = dot == std::string_view::npos ? std::string_view{} : dotted_key.substr(dot + 1);
    if (node->kind != detail::YamlNode::Kind::kMap) return {};
    const detail::YamlNode* next = nullptr;
    for (std::size_t i = 0; i + 1 < node->children.size(); i += 2) {
      if (node->children[i].value == part) {
        at = {node->children[i].line, node->children[i].column};
        next = &node->children[i + 1];
        break;
      }
    }
    if (next == nullptr) return {};
    node = next;
  }
  return at;
}

}  // namespace hesa::config
