#include "json_reader.hpp"

#include <cmath>

namespace gnep::io {

using nlohmann::json;

JsonReader::JsonReader(const json& obj, std::string path, Error* err) : obj_(obj), path_(std::move(path)), err_(err) {
  if (!obj_.is_object()) fail(path_.empty() ? "document" : path_, std::string("expected an object, got ") + obj_.type_name());
}

const json* JsonReader::get(const std::string& key) {
  if (!ok() || !obj_.is_object()) return nullptr;
  used_.insert(key);
  auto it = obj_.find(key);
  return it == obj_.end() ? nullptr : &*it;
}

bool JsonReader::expect(const json& v, bool good, const std::string& key, const char* kind) {
  if (!good) fail(at(key), std::string("expected ") + kind + ", got " + v.type_name());
  return good;
}

void JsonReader::number(const std::string& key, double* out) {
  const json* v = get(key);
  if (v == nullptr || !expect(*v, v->is_number(), key, "a number")) return;
  const double x = v->get<double>();
  if (!std::isfinite(x)) return fail(at(key), "must be finite");
  *out = x;
}

void JsonReader::integer(const std::string& key, int* out) {
  const json* v = get(key);
  if (v == nullptr || !expect(*v, v->is_number_integer(), key, "an integer")) return;
  const long long x = v->get<long long>();
  if (x < -1000000 || x > 1000000) return fail(at(key), "out of range");
  *out = static_cast<int>(x);
}

void JsonReader::boolean(const std::string& key, bool* out) {
  const json* v = get(key);
  if (v == nullptr || !expect(*v, v->is_boolean(), key, "true or false")) return;
  *out = v->get<bool>();
}

void JsonReader::text(const std::string& key, std::string* out) {
  const json* v = get(key);
  if (v == nullptr || !expect(*v, v->is_string(), key, "a string")) return;
  *out = v->get<std::string>();
}

void JsonReader::numbers(const std::string& key, std::vector<double>* out) {
  const json* v = get(key);
  if (v == nullptr || !expect(*v, v->is_array(), key, "an array of numbers")) return;
  if (v->size() > 1024) return fail(at(key), "at most 1024 numbers");
  std::vector<double> xs;
  for (std::size_t i = 0; i < v->size(); ++i) {
    const std::string where = key + "[" + std::to_string(i) + "]";
    if (!expect((*v)[i], (*v)[i].is_number(), where, "a number")) return;
    const double x = (*v)[i].get<double>();
    if (!std::isfinite(x)) return fail(at(where), "must be finite");
    xs.push_back(x);
  }
  *out = std::move(xs);
}

const json* JsonReader::object(const std::string& key) {
  const json* v = get(key);
  if (v == nullptr || !expect(*v, v->is_object(), key, "an object")) return nullptr;
  return v;
}

void JsonReader::finish() {
  if (!ok() || !obj_.is_object()) return;
  for (auto it = obj_.begin(); it != obj_.end(); ++it)
    if (!used_.count(it.key())) return fail(at(it.key()), "unknown key");
}

void JsonReader::fail(const std::string& where, const std::string& what) {
  if (ok()) *err_ = make_error(Errc::kInvalidArgument, where + ": " + what);
}

}  // namespace gnep::io
