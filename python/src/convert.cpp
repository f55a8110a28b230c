#include "convert.hpp"

namespace gnep_py {

nlohmann::json to_json(nb::handle obj) {
  const nb::object dumps = nb::module_::import_("json").attr("dumps");
  const std::string text = nb::cast<std::string>(dumps(obj));
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    raise_value_error(std::string("not a JSON document: ") + e.what());
  }
}

nb::object from_json(const nlohmann::json& j) {
  return nb::module_::import_("json").attr("loads")(j.dump());
}

void raise_value_error(const std::string& message) { throw nb::value_error(message.c_str()); }

}  // namespace gnep_py
