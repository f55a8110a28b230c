// The one strict JSON reader of the apps' input files (scenario files, gnep-sim's scenarios,
// gnep-lcmd's --map): reads the fields of one object, refuses unknown keys and wrong types, and
// names the field in every message ("agents[1].vehicle.width: expected a number, got string").
// The first error wins and later reads do nothing; the caller prefixes the file name.
// Units are the documented ones of docs/scenario-schema.md (angles in degrees, "*_deg" keys).
#pragma once

#include <gnep/common.hpp>

#include <nlohmann/json.hpp>

#include <set>
#include <string>
#include <vector>

namespace gnep::io {

class JsonReader {
 public:
  // `path` is the object's place in the document ("" for the root, "agents[1]", ...).
  JsonReader(const nlohmann::json& obj, std::string path, Error* err);

  bool ok() const { return err_->code == Errc::kOk; }
  // "path.key" (or "key" at the root).
  std::string at(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  // The value of `key` (marked as known) or nullptr when absent or after an error.
  const nlohmann::json* get(const std::string& key);
  // Each reads `key` into *out when present; absent keys leave *out unchanged (defaults).
  void number(const std::string& key, double* out);    // finite
  void integer(const std::string& key, int* out);      // in [-1e6, 1e6]
  void boolean(const std::string& key, bool* out);
  void text(const std::string& key, std::string* out);
  void numbers(const std::string& key, std::vector<double>* out);  // at most 1024 finite numbers
  // The object under `key`, or nullptr when absent (an error when present but not an object).
  const nlohmann::json* object(const std::string& key);
  // Refuses every key that no read above asked for. Call once, after the reads.
  void finish();
  void fail(const std::string& where, const std::string& what);

 private:
  bool expect(const nlohmann::json& v, bool ok, const std::string& key, const char* kind);
  const nlohmann::json& obj_;
  std::string path_;
  Error* err_;
  std::set<std::string> used_;
};

}  // namespace gnep::io
