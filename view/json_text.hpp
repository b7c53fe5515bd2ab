// Every JSON text isopart writes (the CLI's --json, the pages' data): each string and each
// key in the escaped form of engine/text_escape.hpp, so that the text is valid UTF-8 and
// dumping cannot fail, whatever bytes a name, label or path holds.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace isopart {

// `value` with every string and key escaped (escaped_text, TextTarget::data).
nlohmann::json escaped_json(const nlohmann::json& value);

// escaped_json(value).dump(indent).
std::string json_text(const nlohmann::json& value, int indent = -1);

}  // namespace isopart
