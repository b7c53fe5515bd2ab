#include "json_text.hpp"

#include "text_escape.hpp"

namespace isopart {

nlohmann::json escaped_json(const nlohmann::json& value) {
  if (value.is_string()) return escaped_text(value.get_ref<const std::string&>());
  if (value.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const nlohmann::json& item : value) out.push_back(escaped_json(item));
    return out;
  }
  if (value.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [key, item] : value.items()) out[escaped_text(key)] = escaped_json(item);
    return out;
  }
  return value;
}

std::string json_text(const nlohmann::json& value, int indent) {
  return escaped_json(value).dump(indent);
}

}  // namespace isopart
